#include "compare/image_compare.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <vector>

#include "brume/error.h"
#include "io/atomic_file.h"
#include "io/image_io.h"

namespace brume::compare {
namespace {

namespace fs = std::filesystem;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The auto exposure puts B's mean luminance at middle grey, as a light meter would.
constexpr double kMiddleGrey = 0.18;
// eps = kEpsFraction * mean luminance of B (see CompareResult::mean_rel_error).
constexpr double kEpsFraction = 1e-3;
// A difference beyond 3 standard errors happens by chance in ~0.27% of pixels (Gaussian).
constexpr double kNoiseSigmas = 3.0;

// Rec. 709 / sRGB luminance: renders and references are in linear sRGB primaries.
double luminance(const float* p) {
    return 0.2126 * double{p[0]} + 0.7152 * double{p[1]} + 0.0722 * double{p[2]};
}

bool finite_rgba(const float* p) {
    return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && std::isfinite(p[3]);
}

// Alpha of a standard-error image means nothing (files without A read as 1), so only R, G
// and B need to be finite.
bool finite_rgb(const float* p) {
    return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

std::string size_text(std::uint32_t w, std::uint32_t h) {
    return fmt::format("{} x {}", w, h);
}

void check_image(const io::ImageRGBA32F& image, const char* which) {
    if (!image.consistent()) {
        throw Error(fmt::format("compare: image {} holds {} values, but {} RGBA needs {}", which,
                                image.pixels.size(), size_text(image.width, image.height),
                                image.pixel_count() * 4));
    }
    if (image.pixel_count() == 0) {
        throw Error(fmt::format("compare: image {} is empty ({})", which,
                                size_text(image.width, image.height)));
    }
}

float choose_exposure(const CompareOptions& options, double mean_lum_b, bool* automatic) {
    *automatic = std::isnan(options.exposure_ev100);
    if (*automatic) {
        // A black (or all non-finite) reference has no exposure to meter; 1 shows it as is.
        if (!(mean_lum_b > 0.0)) return 1.0f;
        const auto scale = static_cast<float>(kMiddleGrey / mean_lum_b);
        return std::isfinite(scale) && scale > 0.0f ? scale : 1.0f;
    }
    if (!std::isfinite(options.exposure_ev100)) {
        throw Error(
            fmt::format("compare: exposure EV100 must be finite, got {}", options.exposure_ev100));
    }
    const float scale = io::exposure_scale_from_ev100(options.exposure_ev100);
    if (!std::isfinite(scale) || !(scale > 0.0f)) {
        throw Error(fmt::format("compare: exposure EV100 {} is out of range (scale {})",
                                options.exposure_ev100, scale));
    }
    return scale;
}

// See CompareResult::psnr_db. Quantising to 8 bits first makes this the PSNR of the PNGs
// the report shows, so it agrees with image tools run on those files.
double tonemapped_psnr(const io::ImageRGBA32F& a, const io::ImageRGBA32F& b, float scale) {
    const io::ImageRGBA8 ta = io::tonemap_to_srgb8(a, scale).image;
    const io::ImageRGBA8 tb = io::tonemap_to_srgb8(b, scale).image;
    double sum = 0.0;
    std::size_t pixels = 0;
    for (std::size_t i = 0; i < a.pixel_count(); ++i) {
        // Non-finite pixels are counted (and fail) separately; their magenta stand-ins
        // would otherwise turn the PSNR into a count of them.
        if (!finite_rgba(a.pixels.data() + 4 * i) || !finite_rgba(b.pixels.data() + 4 * i)) {
            continue;
        }
        for (std::size_t c = 0; c < 3; ++c) {
            const int bytes = int{ta.pixels[4 * i + c]} - int{tb.pixels[4 * i + c]};
            const double d = static_cast<double>(bytes) / 255.0;
            sum += d * d;
        }
        ++pixels;
    }
    if (pixels == 0) return kNaN;
    const double mse = sum / (3.0 * static_cast<double>(pixels));
    if (mse == 0.0) return kInf;
    return 10.0 * std::log10(1.0 / mse);
}

// Nearest-rank percentile (0 < p <= 100) of values, which it reorders.
double nearest_rank_percentile(std::vector<double>& values, unsigned p) {
    // rank = ceil(p / 100 * n), in integers so that e.g. p99 of 1000 values is exactly
    // the 990th, not the 991st through rounding.
    const std::size_t n = values.size();
    const std::size_t rank = std::max<std::size_t>(1, (p * n + 99) / 100);
    const auto nth = values.begin() + static_cast<std::ptrdiff_t>(rank - 1);
    std::nth_element(values.begin(), nth, values.end());
    return *nth;
}

// ---- Text ------------------------------------------------------------------------------

std::string psnr_text(double psnr) {
    if (std::isnan(psnr)) return "n/a (no pixel is finite in both images)";
    if (std::isinf(psnr)) return "inf (tonemapped images identical)";
    return fmt::format("{:.2f} dB", psnr);
}

std::string number_text(double v) {
    return fmt::format("{:.4g}", v);
}

std::size_t pixel_count_of(const CompareResult& r, double fraction) {
    return static_cast<std::size_t>(
        std::llround(fraction * static_cast<double>(std::size_t{r.width} * r.height)));
}

std::string fraction_text(const CompareResult& r, double fraction) {
    return fmt::format("{:.4g}% of pixels ({} of {})", 100.0 * fraction,
                       pixel_count_of(r, fraction), std::size_t{r.width} * r.height);
}

// EV100 for a scale, inverting io::exposure_scale_from_ev100, so that a printed exposure
// can be passed back as --exposure.
double ev100_of_scale(float scale) {
    return -std::log2(1.2 * double{scale});
}

std::string exposure_text(const CompareResult& r) {
    return fmt::format("x{:.4g} (EV100 {:.2f}{})", r.exposure_scale_used,
                       ev100_of_scale(r.exposure_scale_used),
                       r.exposure_automatic ? ", automatic: mean luminance of B -> 0.18" : "");
}

// v with the summary's 4 significant digits, or more where needed to land on the failing
// side of limit, so that a reason never reads "35 dB < 35 dB".
std::string shown(double v, double limit, bool below) {
    for (int digits = 4; digits < 17; ++digits) {
        const std::string s = fmt::format("{:.{}g}", v, digits);
        const double back = std::strtod(s.c_str(), nullptr);
        if (below ? back < limit : back > limit) return s;
    }
    return fmt::format("{:.17g}", v);
}

std::string html_escape(const std::string& s) {
    std::string out;
    out.reserve(s.size());
    for (const char c : s) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&#39;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

// ---- Report ----------------------------------------------------------------------------

// The comparison is of R, G and B only; leaving alpha in would have the browser blend the
// page into the pictures, so they would not show what the figures describe.
io::ImageRGBA8 opaque_preview(const io::ImageRGBA32F& image, float scale) {
    io::ImageRGBA8 out = io::tonemap_to_srgb8(image, scale).image;
    for (std::size_t i = 0; i < out.pixel_count(); ++i) out.pixels[4 * i + 3] = 255;
    return out;
}

// A CSS gradient through the very colours io::heatmap produces (sampled at its 17 control
// points), so the legend cannot drift from the picture.
std::string heatmap_gradient_css() {
    constexpr std::uint32_t kStops = 17;
    io::ImageR32F ramp = io::ImageR32F::make(kStops, 1);
    for (std::uint32_t k = 0; k < kStops; ++k) {
        ramp.pixels[k] = static_cast<float>(k) / static_cast<float>(kStops - 1);
    }
    const io::ImageRGBA8 colours = io::heatmap(ramp, 1.0f);
    std::string css = "linear-gradient(to right";
    for (std::uint32_t k = 0; k < kStops; ++k) {
        const std::uint8_t* c = colours.at(k, 0);
        css += fmt::format(", rgb({}, {}, {}) {:.2f}%", c[0], c[1], c[2], 100.0 * k / (kStops - 1));
    }
    return css + ")";
}

std::string report_html(const CompareResult& r, const std::string& name_a,
                        const std::string& name_b, float heat_max) {
    const std::string a = html_escape(name_a), b = html_escape(name_b);
    std::string rows;
    const auto row = [&rows](const std::string& label, const std::string& value) {
        rows += "<tr><th>" + label + "</th><td>" + html_escape(value) + "</td></tr>\n";
    };
    row("size", size_text(r.width, r.height) + " pixels");
    row("exposure", exposure_text(r));
    row("PSNR (tonemapped 8-bit sRGB, RGB)", psnr_text(r.psnr_db));
    row("mean relative error", number_text(r.mean_rel_error));
    row("p99 relative error", number_text(r.p99_rel_error));
    row("max relative error", number_text(r.max_rel_error));
    row("above threshold " + number_text(r.threshold),
        fraction_text(r, r.fraction_above_threshold));
    if (!std::isnan(r.fraction_beyond_noise)) {
        row("beyond 3 &times; stderr of B",
            fraction_text(r, r.fraction_beyond_noise) + "; about 0.3% expected from noise alone");
    }
    row("non-finite pixels", fmt::format("A {}, B {}", r.nonfinite_a, r.nonfinite_b));

    return fmt::format(
        R"(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>brume compare: {a} vs {b}</title>
<style>
body {{ font-family: sans-serif; margin: 1.5em; color: #222; background: #fafafa; }}
.row {{ display: flex; flex-wrap: wrap; gap: 1em; align-items: flex-start; }}
figure {{ margin: 0; flex: 1 1 0; min-width: 14em; }}
figure img {{ width: 100%; height: auto; image-rendering: pixelated; background: #000;
             border: 1px solid #ccc; }}
figcaption {{ font-size: 0.9em; margin-top: 0.3em; overflow-wrap: anywhere; }}
.bar {{ height: 1em; margin-top: 0.4em; border: 1px solid #ccc; background: {gradient}; }}
.ticks {{ display: flex; justify-content: space-between; font-size: 0.8em; }}
.swatch {{ display: inline-block; width: 0.9em; height: 0.9em; vertical-align: middle;
          background: rgb(255, 0, 255); border: 1px solid #ccc; }}
table {{ border-collapse: collapse; margin-top: 1.5em; }}
th, td {{ text-align: left; padding: 0.2em 1em 0.2em 0; border-bottom: 1px solid #ddd; }}
th {{ font-weight: normal; color: #555; }}
p.note {{ font-size: 0.85em; color: #555; max-width: 60em; }}
</style>
</head>
<body>
<h1>brume compare</h1>
<div class="row">
<figure><img src="a.png" alt="A: {a}"><figcaption><b>A</b> (under test): {a}</figcaption></figure>
<figure><img src="b.png" alt="B: {b}"><figcaption><b>B</b> (reference): {b}</figcaption></figure>
<figure><img src="heatmap.png" alt="relative error heatmap"><figcaption>
<b>relative luminance error</b>
|L<sub>A</sub> &minus; L<sub>B</sub>| / max(L<sub>B</sub>, &epsilon;)
<div class="bar"></div>
<div class="ticks"><span>0</span><span>{threshold} (threshold)</span><span>&ge; {max}</span></div>
<span class="swatch"></span> NaN / Inf
</figcaption></figure>
</div>
<table>
{rows}</table>
<p class="note">A and B are shown with the same exposure (ACES tonemap, sRGB). PSNR is computed
on these tonemapped 8-bit images; the relative errors are of linear luminance (Rec. 709
weights), with &epsilon; = 10<sup>&minus;3</sup> &times; the mean luminance of B so that
near-black pixels do not dominate. Heatmap scale: linear from 0 (black) to {max} (pale
yellow, and everything above); the middle of the scale is the threshold {threshold}.
Non-finite pixels count as error +inf and always fail.</p>
</body>
</html>
)",
        fmt::arg("a", a), fmt::arg("b", b), fmt::arg("gradient", heatmap_gradient_css()),
        fmt::arg("threshold", number_text(r.threshold)), fmt::arg("max", number_text(heat_max)),
        fmt::arg("rows", rows));
}

}  // namespace

CompareResult compare_images(const io::ImageRGBA32F& a, const io::ImageRGBA32F& b,
                             const CompareOptions& options) {
    check_image(a, "A");
    check_image(b, "B");
    if (a.width != b.width || a.height != b.height) {
        throw Error(fmt::format("compare: image sizes differ: A is {}, B is {}",
                                size_text(a.width, a.height), size_text(b.width, b.height)));
    }
    if (!std::isfinite(options.threshold) || !(options.threshold > 0.0f)) {
        throw Error(
            fmt::format("compare: threshold must be finite and > 0, got {}", options.threshold));
    }
    const io::ImageRGBA32F* se = options.reference_stderr;
    if (se != nullptr) {
        if (!se->consistent()) {
            throw Error("compare: reference stderr image: pixel count does not match size");
        }
        if (se->width != b.width || se->height != b.height) {
            throw Error(fmt::format("compare: reference stderr is {}, but B is {}",
                                    size_text(se->width, se->height),
                                    size_text(b.width, b.height)));
        }
    }

    CompareResult r;
    r.width = a.width;
    r.height = a.height;
    r.threshold = options.threshold;
    const std::size_t n = a.pixel_count();

    // Mean over B's finite pixels only: one NaN must not take the scale of all the others.
    double sum_lum_b = 0.0;
    std::size_t finite_b = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const float* pb = b.pixels.data() + 4 * i;
        if (finite_rgba(pb)) {
            sum_lum_b += luminance(pb);
            ++finite_b;
        }
    }
    const double mean_lum_b = finite_b > 0 ? sum_lum_b / static_cast<double>(finite_b) : 0.0;
    const double eps = kEpsFraction * mean_lum_b;

    r.exposure_scale_used = choose_exposure(options, mean_lum_b, &r.exposure_automatic);
    r.psnr_db = tonemapped_psnr(a, b, r.exposure_scale_used);

    r.rel_error = io::ImageR32F::make(a.width, a.height);
    std::vector<double> rel(n);
    std::size_t above = 0, beyond_noise = 0;
    double sum_rel = 0.0, max_rel = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const float* pa = a.pixels.data() + 4 * i;
        const float* pb = b.pixels.data() + 4 * i;
        const bool fa = finite_rgba(pa), fb = finite_rgba(pb);
        r.nonfinite_a += fa ? 0 : 1;
        r.nonfinite_b += fb ? 0 : 1;
        double e = kInf;
        double diff = kInf;
        if (fa && fb) {
            const double la = luminance(pa), lb = luminance(pb);
            diff = std::abs(la - lb);
            const double denom = std::max(lb, eps);
            e = denom > 0.0 ? diff / denom : (diff == 0.0 ? 0.0 : kInf);
        }
        if (se != nullptr) {
            const float* ps = se->pixels.data() + 4 * i;
            // Linear in the channel errors: they come from the same light paths, so they
            // are correlated, and for fully correlated errors this is exact (and for a
            // single-channel stderr file, read as R = G = B, it is that channel).
            const bool within =
                std::isfinite(diff) && finite_rgb(ps) && !(diff > kNoiseSigmas * luminance(ps));
            beyond_noise += within ? 0 : 1;
        }
        rel[i] = e;
        r.rel_error.pixels[i] = static_cast<float>(e);
        sum_rel += e;
        max_rel = std::max(max_rel, e);
        above += e > double{options.threshold} ? 1 : 0;
    }
    const auto count = static_cast<double>(n);
    r.mean_rel_error = sum_rel / count;
    r.max_rel_error = max_rel;
    r.fraction_above_threshold = static_cast<double>(above) / count;
    if (se != nullptr) r.fraction_beyond_noise = static_cast<double>(beyond_noise) / count;
    r.p99_rel_error = nearest_rank_percentile(rel, 99);
    return r;
}

void write_compare_report(const std::string& out_dir, const CompareResult& result,
                          const io::ImageRGBA32F& a, const io::ImageRGBA32F& b,
                          const std::string& name_a, const std::string& name_b) {
    check_image(a, "A");
    check_image(b, "B");
    const auto same_size = [&result](std::uint32_t w, std::uint32_t h) {
        return w == result.width && h == result.height;
    };
    if (!same_size(a.width, a.height) || !same_size(b.width, b.height) ||
        !same_size(result.rel_error.width, result.rel_error.height) ||
        !result.rel_error.consistent()) {
        throw Error(fmt::format(
            "{}: compare report: sizes disagree (result {}, error image {}, A {}, B {})", out_dir,
            size_text(result.width, result.height),
            size_text(result.rel_error.width, result.rel_error.height),
            size_text(a.width, a.height), size_text(b.width, b.height)));
    }
    if (!std::isfinite(result.threshold) || !(result.threshold > 0.0f)) {
        throw Error(fmt::format("{}: compare report: threshold must be finite and > 0, got {}",
                                out_dir, result.threshold));
    }

    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec) throw Error(out_dir + ": cannot create directory: " + ec.message());
    const fs::path dir(out_dir);

    const float heat_max = 2.0f * result.threshold;
    io::write_png((dir / "a.png").string(), opaque_preview(a, result.exposure_scale_used));
    io::write_png((dir / "b.png").string(), opaque_preview(b, result.exposure_scale_used));
    io::write_png((dir / "heatmap.png").string(), io::heatmap(result.rel_error, heat_max));
    io::write_text_file((dir / "index.html").string(),
                        report_html(result, name_a, name_b, heat_max));
}

bool passes(const CompareResult& result, const CompareThresholds& thresholds, std::string* why) {
    std::vector<std::string> failures;
    const auto plural = [](std::size_t k) { return k == 1 ? "pixel" : "pixels"; };
    if (result.nonfinite_a > 0) {
        failures.push_back(
            fmt::format("{} non-finite {} in A", result.nonfinite_a, plural(result.nonfinite_a)));
    }
    if (result.nonfinite_b > 0) {
        failures.push_back(
            fmt::format("{} non-finite {} in B", result.nonfinite_b, plural(result.nonfinite_b)));
    }
    // Written as !(value within limit) so that a NaN figure fails too.
    if (const auto& t = thresholds.min_psnr_db; t && !(result.psnr_db >= *t)) {
        failures.push_back(
            fmt::format("PSNR {} dB < {:g} dB", shown(result.psnr_db, *t, true), *t));
    }
    if (const auto& t = thresholds.max_mean_rel; t && !(result.mean_rel_error <= *t)) {
        failures.push_back(fmt::format("mean relative error {} > {:g}",
                                       shown(result.mean_rel_error, *t, false), *t));
    }
    if (const auto& t = thresholds.max_fraction_above;
        t && !(result.fraction_above_threshold <= *t)) {
        failures.push_back(fmt::format("fraction of pixels above relative error {:g}: {} > {:g}",
                                       result.threshold,
                                       shown(result.fraction_above_threshold, *t, false), *t));
    }
    if (why != nullptr) {
        why->clear();
        for (const std::string& f : failures) *why += (why->empty() ? "" : "; ") + f;
    }
    return failures.empty();
}

std::string format_compare_summary(const CompareResult& r) {
    std::string s;
    const auto line = [&s](const std::string& label, const std::string& value) {
        s += fmt::format("  {:<24} {}\n", label, value);
    };
    s += "compare: A (under test) against B (reference)\n";
    line("size", size_text(r.width, r.height));
    line("exposure", exposure_text(r));
    line("PSNR", psnr_text(r.psnr_db) + ", of the tonemapped 8-bit sRGB images");
    s += "  relative error of linear luminance, |La - Lb| / max(Lb, 1e-3 * mean Lb):\n";
    line("  mean", number_text(r.mean_rel_error));
    line("  p99", number_text(r.p99_rel_error));
    line("  max", number_text(r.max_rel_error));
    line("above " + number_text(r.threshold), fraction_text(r, r.fraction_above_threshold));
    if (!std::isnan(r.fraction_beyond_noise)) {
        line("beyond 3 x stderr of B",
             fraction_text(r, r.fraction_beyond_noise) + "; about 0.3% expected from noise alone");
    }
    line("non-finite pixels",
         fmt::format("A {}, B {}{}", r.nonfinite_a, r.nonfinite_b,
                     r.nonfinite_a + r.nonfinite_b > 0 ? " (error +inf; always fails)" : ""));
    return s;
}

int run_compare_command(const std::string& path_a, const std::string& path_b,
                        const std::string& out_dir, const CompareOptions& options,
                        const CompareThresholds& thresholds, std::ostream& out) {
    const io::ImageRGBA32F a = io::read_exr(path_a);
    const io::ImageRGBA32F b = io::read_exr(path_b);
    CompareResult result;
    try {
        result = compare_images(a, b, options);
    } catch (const Error& e) {
        // compare_images knows the images only as A and B; say which files they are.
        throw Error(fmt::format("{} (A: {}, B: {})", e.what(), path_a, path_b));
    }
    out << "A: " << path_a << "\nB: " << path_b << "\n" << format_compare_summary(result);
    if (!out_dir.empty()) {
        write_compare_report(out_dir, result, a, b, path_a, path_b);
        out << "  report: " << (fs::path(out_dir) / "index.html").string() << "\n";
    }
    std::string why;
    const bool ok = passes(result, thresholds, &why);
    out << (ok ? "PASS" : "FAIL: " + why) << "\n";
    return ok ? 0 : 1;
}

}  // namespace brume::compare
