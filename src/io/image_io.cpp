#include "io/image_io.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <system_error>
#include <utility>
#include <vector>

#include <Imath/ImathBox.h>
#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfCompression.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStdIO.h>
#include <png.h>

#include "brume/error.h"
#include "io/atomic_file.h"

namespace brume::io {

namespace {

namespace fs = std::filesystem;

// Upper bound on pixels per image (16384 x 16384). Far above any render target, and it
// turns a corrupt header that claims a gigantic size into a clear error instead of a
// multi-gigabyte allocation.
constexpr std::uint64_t kMaxPixels = std::uint64_t{1} << 28;

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
    throw Error(path + ": " + reason);
}

std::string errno_message(int err) {
    return std::error_code(err, std::generic_category()).message();
}

// Writers create missing parent directories so that callers can name an output tree
// ("out/frames/0001.exr") without preparing it.
void create_parent_directories(const std::string& path) {
    const fs::path parent = fs::path(path).parent_path();
    if (parent.empty()) return;
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec) fail(path, "cannot create directory '" + parent.string() + "': " + ec.message());
}

// Checked before the libraries see the path: their own messages for a missing file are
// inconsistent (OpenEXR reports errno text, libpng nothing at all).
void require_regular_file(const std::string& path, const char* kind) {
    const std::string what = std::string("cannot read ") + kind + ": ";
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (st.type() == fs::file_type::not_found) fail(path, what + "file does not exist");
    if (ec) fail(path, what + ec.message());
    if (fs::is_directory(st)) fail(path, what + "is a directory");
}

void check_size(const std::string& path, std::uint64_t width, std::uint64_t height) {
    if (width == 0 || height == 0) fail(path, "image is empty (0 pixels)");
    if (width * height > kMaxPixels) {
        fail(path, "image is too large (" + std::to_string(width) + " x " + std::to_string(height) +
                       " pixels)");
    }
}

template <typename Image>
void check_writable_image(const std::string& path, const Image& image) {
    check_size(path, image.width, image.height);
    if (!image.consistent()) {
        fail(path, "cannot write image: " + std::to_string(image.pixels.size()) +
                       " values do not match " + std::to_string(image.width) + " x " +
                       std::to_string(image.height) + " x " + std::to_string(Image::channels));
    }
}

// ---- OpenEXR ---------------------------------------------------------------------------

struct ExrChannel {
    const char* name;
    const float* first;  // sample of pixel (0, 0)
};

Imf::PixelType to_imf(ExrPixelType type) {
    return type == ExrPixelType::half ? Imf::HALF : Imf::FLOAT;
}

// Writes channels that share one float layout (float_stride floats between pixels).
// OutputFile does not convert between framebuffer and file pixel types (it rejects the
// mismatch), so half output goes through a converted copy.
void write_exr_channels(const std::string& path, std::uint32_t width, std::uint32_t height,
                        const std::vector<ExrChannel>& channels, std::size_t float_stride,
                        ExrPixelType pixel_type) {
    const std::size_t count = std::size_t{width} * height;
    const std::size_t n = channels.size();
    std::vector<Imath::half> halves;
    if (pixel_type == ExrPixelType::half) {
        // half(float) rounds to nearest; values past 65504 become Inf, NaN stays NaN.
        halves.resize(count * n);
        for (std::size_t i = 0; i < count; ++i) {
            for (std::size_t c = 0; c < n; ++c) {
                halves[i * n + c] = Imath::half(channels[c].first[i * float_stride]);
            }
        }
    }

    create_parent_directories(path);
    // Written under a temporary name and renamed when complete (atomic_file.h).
    AtomicFile atomic(path);
    try {
        std::ofstream os(atomic.temp_path(), std::ios::binary | std::ios::trunc);
        if (!os) fail(path, "cannot open EXR for writing: " + errno_message(errno));
        {
            Imf::StdOFStream stream(os, path.c_str());
            Imf::Header header(static_cast<int>(width), static_cast<int>(height));
            header.compression() = Imf::ZIP_COMPRESSION;
            Imf::FrameBuffer framebuffer;
            for (std::size_t c = 0; c < n; ++c) {
                const char* name = channels[c].name;
                header.channels().insert(name, Imf::Channel(to_imf(pixel_type)));
                // Slice wants a mutable pointer for reading and writing alike; OutputFile
                // only reads through it.
                if (pixel_type == ExrPixelType::half) {
                    const std::size_t xstride = n * sizeof(Imath::half);
                    char* base = reinterpret_cast<char*>(halves.data() + c);
                    framebuffer.insert(name, Imf::Slice(Imf::HALF, base, xstride, xstride * width));
                } else {
                    const std::size_t xstride = float_stride * sizeof(float);
                    char* base =
                        const_cast<char*>(reinterpret_cast<const char*>(channels[c].first));
                    framebuffer.insert(name,
                                       Imf::Slice(Imf::FLOAT, base, xstride, xstride * width));
                }
            }
            Imf::OutputFile file(stream, header);
            file.setFrameBuffer(framebuffer);
            file.writePixels(static_cast<int>(height));
        }  // ~OutputFile writes the scanline offset table, so close the stream after it
        os.close();
        if (!os) fail(path, "cannot write EXR: " + errno_message(errno));
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        fail(path, std::string("cannot write EXR: ") + e.what());
    }
    atomic.commit();
}

// ---- PNG -------------------------------------------------------------------------------
//
// libpng reports errors by longjmp to the setjmp point in png_jmpbuf. Jumping over a C++
// frame that owns objects with destructors is undefined behaviour, so each setjmp lives
// in a small function below whose locals are all trivially destructible, that makes the
// libpng calls and returns false after a jump. The owning C++ code (vectors, the FILE
// and png struct guards) stays in the callers, outside any jump.

struct PngErrorContext {
    char message[256] = "unknown libpng error";
};

[[noreturn]] void on_png_error(png_structp png, png_const_charp message) {
    auto* context = static_cast<PngErrorContext*>(png_get_error_ptr(png));
    std::snprintf(context->message, sizeof context->message, "%s",
                  message != nullptr ? message : "unknown libpng error");
    png_longjmp(png, 1);
}

// Warnings (unknown chunks, odd iCCP profiles) do not affect the pixels; keep stderr
// clean.
void on_png_warning(png_structp, png_const_charp) {}

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

struct PngReadStructs {
    png_structp png = nullptr;
    png_infop info = nullptr;
    PngReadStructs() = default;
    PngReadStructs(const PngReadStructs&) = delete;
    PngReadStructs& operator=(const PngReadStructs&) = delete;
    ~PngReadStructs() {
        if (png != nullptr) png_destroy_read_struct(&png, &info, nullptr);
    }
};

struct PngWriteStructs {
    png_structp png = nullptr;
    png_infop info = nullptr;
    PngWriteStructs() = default;
    PngWriteStructs(const PngWriteStructs&) = delete;
    PngWriteStructs& operator=(const PngWriteStructs&) = delete;
    ~PngWriteStructs() {
        if (png != nullptr) png_destroy_write_struct(&png, &info);
    }
};

struct PngLayout {
    png_uint_32 width = 0, height = 0;
    std::size_t rowbytes = 0;
};

// Reads the header and sets transforms so that every PNG decodes to 8-bit RGBA.
bool png_read_header(png_structp png, png_infop info, std::FILE* file, PngLayout* out) {
    if (setjmp(png_jmpbuf(png)) != 0) return false;
    png_init_io(png, file);
    png_read_info(png, info);
    const int color_type = png_get_color_type(png, info);
    const int bit_depth = png_get_bit_depth(png, info);
    const bool has_trns = png_get_valid(png, info, PNG_INFO_tRNS) != 0;
    if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
    if (color_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
    if (has_trns) png_set_tRNS_to_alpha(png);
    if (bit_depth == 16) png_set_scale_16(png);  // rounds, unlike png_set_strip_16
    if ((color_type & PNG_COLOR_MASK_COLOR) == 0) png_set_gray_to_rgb(png);
    if ((color_type & PNG_COLOR_MASK_ALPHA) == 0 && !has_trns) {
        png_set_add_alpha(png, 0xFF, PNG_FILLER_AFTER);
    }
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    out->width = png_get_image_width(png, info);
    out->height = png_get_image_height(png, info);
    out->rowbytes = png_get_rowbytes(png, info);
    return true;
}

// png_read_end also consumes the chunks after the image data, so a file cut off
// anywhere (even just before IEND) is reported rather than half-read.
bool png_read_pixels(png_structp png, png_infop info, png_bytepp rows) {
    if (setjmp(png_jmpbuf(png)) != 0) return false;
    png_read_image(png, rows);
    png_read_end(png, info);
    return true;
}

bool png_write_all(png_structp png, png_infop info, std::FILE* file, png_uint_32 width,
                   png_uint_32 height, png_bytepp rows) {
    if (setjmp(png_jmpbuf(png)) != 0) return false;
    png_init_io(png, file);
    png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    // Tag the data as sRGB (plus the equivalent gAMA/cHRM for older viewers) so that
    // viewers do not apply a guessed gamma to what tonemap_to_srgb8 already encoded.
    png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_write_info(png, info);
    png_write_image(png, rows);
    png_write_end(png, nullptr);
    return true;
}

// ---- Display transforms ----------------------------------------------------------------

std::uint8_t to_unorm8(float v) {  // v in [0, 1]
    return static_cast<std::uint8_t>(v * 255.0f + 0.5f);
}

constexpr std::array<std::uint8_t, 4> kMagenta = {255, 0, 255, 255};

void check_positive(const char* what, const char* name, float value) {
    if (!std::isfinite(value) || !(value > 0.0f)) {
        throw Error(std::string(what) + ": " + name + " must be finite and > 0, got " +
                    std::to_string(value));
    }
}

// matplotlib's 'inferno' (sRGB values in [0, 1]) sampled at t = k / 16, the nearest of
// its 256 table entries. Linear interpolation between these stays within 6.3 / 255 of
// the full table, while keeping the lightness ramp monotonic.
constexpr std::array<std::array<float, 3>, 17> kInferno = {{
    {0.001462f, 0.000466f, 0.013866f},
    {0.042253f, 0.028139f, 0.141141f},
    {0.129285f, 0.047293f, 0.290788f},
    {0.238273f, 0.036621f, 0.396353f},
    {0.341500f, 0.062325f, 0.429425f},
    {0.441207f, 0.099338f, 0.431594f},
    {0.540920f, 0.134729f, 0.415123f},
    {0.640135f, 0.171438f, 0.381065f},
    {0.735683f, 0.215906f, 0.330245f},
    {0.817341f, 0.270954f, 0.270390f},
    {0.890341f, 0.347957f, 0.198286f},
    {0.944285f, 0.442772f, 0.120354f},
    {0.977092f, 0.550850f, 0.039050f},
    {0.987945f, 0.667748f, 0.058329f},
    {0.976108f, 0.789974f, 0.196018f},
    {0.948683f, 0.910473f, 0.395289f},
    {0.988362f, 0.998364f, 0.644924f},
}};

}  // namespace

// ---- OpenEXR ---------------------------------------------------------------------------

void write_exr(const std::string& path, const ImageRGBA32F& image, ExrChannels channels,
               ExrPixelType pixel_type) {
    check_writable_image(path, image);
    const float* p = image.pixels.data();
    std::vector<ExrChannel> list = {{"R", p + 0}, {"G", p + 1}, {"B", p + 2}};
    if (channels == ExrChannels::rgba) list.push_back({"A", p + 3});
    write_exr_channels(path, image.width, image.height, list, 4, pixel_type);
}

void write_exr(const std::string& path, const ImageR32F& image, const std::string& channel_name,
               ExrPixelType pixel_type) {
    check_writable_image(path, image);
    if (channel_name.empty()) fail(path, "cannot write EXR: empty channel name");
    write_exr_channels(path, image.width, image.height,
                       {{channel_name.c_str(), image.pixels.data()}}, 1, pixel_type);
}

ImageRGBA32F read_exr(const std::string& path) {
    require_regular_file(path, "EXR");
    try {
        Imf::InputFile file(path.c_str());
        const Imf::Header& header = file.header();
        const Imath::Box2i window = header.dataWindow();
        const std::int64_t width = std::int64_t{window.max.x} - window.min.x + 1;
        const std::int64_t height = std::int64_t{window.max.y} - window.min.y + 1;
        if (width <= 0 || height <= 0) fail(path, "cannot read EXR: empty data window");
        check_size(path, static_cast<std::uint64_t>(width), static_cast<std::uint64_t>(height));

        const Imf::ChannelList& list = header.channels();
        std::vector<std::string> names;
        for (auto it = list.begin(); it != list.end(); ++it) {
            names.emplace_back(it.name());
            if (it.channel().xSampling != 1 || it.channel().ySampling != 1) {
                fail(path, std::string("cannot read EXR: channel '") + it.name() +
                               "' is subsampled, which is not supported");
            }
        }
        const bool has_rgb = list.findChannel("R") != nullptr && list.findChannel("G") != nullptr &&
                             list.findChannel("B") != nullptr;
        if (!has_rgb && names.size() != 1) {
            std::string found;
            for (const std::string& n : names) found += (found.empty() ? "" : ", ") + n;
            fail(path, "cannot read EXR: unsupported channels {" + found +
                           "}: expected R, G, B (optional A) or a single channel");
        }

        // A starts at 1 so that files without alpha read as opaque.
        ImageRGBA32F image =
            ImageRGBA32F::make(static_cast<std::uint32_t>(width),
                               static_cast<std::uint32_t>(height), {0.0f, 0.0f, 0.0f, 1.0f});
        constexpr std::size_t kPixel = 4 * sizeof(float);
        const std::size_t row = kPixel * static_cast<std::size_t>(width);
        std::vector<float> single;  // only for single-channel files
        Imf::FrameBuffer framebuffer;
        if (has_rgb) {
            float* base = image.pixels.data();
            framebuffer.insert("R", Imf::Slice::Make(Imf::FLOAT, base + 0, window, kPixel, row));
            framebuffer.insert("G", Imf::Slice::Make(Imf::FLOAT, base + 1, window, kPixel, row));
            framebuffer.insert("B", Imf::Slice::Make(Imf::FLOAT, base + 2, window, kPixel, row));
            if (list.findChannel("A") != nullptr) {
                framebuffer.insert("A",
                                   Imf::Slice::Make(Imf::FLOAT, base + 3, window, kPixel, row));
            }
        } else {
            single.resize(image.pixel_count());
            framebuffer.insert(names.front(),
                               Imf::Slice::Make(Imf::FLOAT, single.data(), window, sizeof(float),
                                                sizeof(float) * static_cast<std::size_t>(width)));
        }
        file.setFrameBuffer(framebuffer);
        file.readPixels(window.min.y, window.max.y);

        if (!has_rgb) {
            for (std::size_t i = 0; i < single.size(); ++i) {
                float* px = image.pixels.data() + 4 * i;
                px[0] = px[1] = px[2] = single[i];
            }
        }
        return image;
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        // OpenEXR's Iex exceptions (bad magic, truncated data, decompression failure)
        // and allocation failures all end up here.
        fail(path, std::string("cannot read EXR: ") + e.what());
    }
}

// ---- PNG -------------------------------------------------------------------------------

void write_png(const std::string& path, const ImageRGBA8& image) {
    check_writable_image(path, image);
    create_parent_directories(path);

    // Declared before the FILE so that it removes the temporary after the file is closed.
    AtomicFile atomic(path);
    FilePtr file(std::fopen(atomic.temp_path().c_str(), "wb"));
    if (!file) fail(path, "cannot open PNG for writing: " + errno_message(errno));

    PngErrorContext context;
    PngWriteStructs s;
    s.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &context, on_png_error, on_png_warning);
    if (s.png != nullptr) s.info = png_create_info_struct(s.png);
    if (s.png == nullptr || s.info == nullptr) fail(path, "cannot write PNG: out of memory");

    // libpng takes non-const row pointers for writing too; it copies each row before any
    // transform, so the image is not modified.
    std::vector<png_bytep> rows(image.height);
    const std::size_t stride = std::size_t{image.width} * 4;
    for (std::uint32_t y = 0; y < image.height; ++y) {
        rows[y] = const_cast<png_bytep>(image.pixels.data() + y * stride);
    }
    if (!png_write_all(s.png, s.info, file.get(), image.width, image.height, rows.data())) {
        fail(path, std::string("cannot write PNG: ") + context.message);
    }
    // fclose flushes: a full disk shows up here, not in fwrite.
    if (std::fclose(file.release()) != 0) fail(path, "cannot write PNG: " + errno_message(errno));
    atomic.commit();
}

ImageRGBA8 read_png(const std::string& path) {
    require_regular_file(path, "PNG");
    FilePtr file(std::fopen(path.c_str(), "rb"));
    if (!file) fail(path, "cannot open PNG: " + errno_message(errno));

    PngErrorContext context;
    PngReadStructs s;
    s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &context, on_png_error, on_png_warning);
    if (s.png != nullptr) s.info = png_create_info_struct(s.png);
    if (s.png == nullptr || s.info == nullptr) fail(path, "cannot read PNG: out of memory");

    // libpng says only "Read Error" when the data runs out; say why.
    const auto reason = [&] {
        std::string r = std::string("cannot read PNG: ") + context.message;
        if (std::feof(file.get()) != 0) r += " (unexpected end of file: truncated or not a PNG)";
        return r;
    };
    PngLayout layout;
    if (!png_read_header(s.png, s.info, file.get(), &layout)) fail(path, reason());
    check_size(path, layout.width, layout.height);
    if (layout.rowbytes != std::size_t{layout.width} * 4) {
        fail(path,
             "cannot read PNG: unexpected decoded row size " + std::to_string(layout.rowbytes));
    }

    ImageRGBA8 image{layout.width, layout.height,
                     std::vector<std::uint8_t>(layout.rowbytes * layout.height)};
    std::vector<png_bytep> rows(layout.height);
    for (png_uint_32 y = 0; y < layout.height; ++y) {
        rows[y] = image.pixels.data() + y * layout.rowbytes;
    }
    if (!png_read_pixels(s.png, s.info, rows.data())) fail(path, reason());
    return image;
}

// ---- Display transforms ----------------------------------------------------------------

float srgb_oetf(float linear) {
    if (!(linear > 0.0f)) return 0.0f;  // also maps NaN to 0
    if (linear >= 1.0f) return 1.0f;
    if (linear <= 0.0031308f) return 12.92f * linear;
    return 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

float aces_filmic(float x) {
    if (!(x > 0.0f)) return 0.0f;  // also maps NaN to 0
    // The fit reaches 1 at x ~ 7.24 and stays above it; capping x keeps x * x finite for
    // huge (or infinite) inputs without changing the result.
    x = std::min(x, 1.0e4f);
    const float y = (x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f);
    return std::clamp(y, 0.0f, 1.0f);
}

TonemapResult tonemap_to_srgb8(const ImageRGBA32F& linear, float exposure_scale, Tonemap op) {
    check_positive("tonemap_to_srgb8", "exposure_scale", exposure_scale);
    if (!linear.consistent()) throw Error("tonemap_to_srgb8: pixel count does not match size");
    TonemapResult result;
    result.image = ImageRGBA8{linear.width, linear.height,
                              std::vector<std::uint8_t>(linear.pixel_count() * 4)};
    for (std::size_t i = 0; i < linear.pixel_count(); ++i) {
        const float* in = linear.pixels.data() + 4 * i;
        std::uint8_t* out = result.image.pixels.data() + 4 * i;
        if (!std::isfinite(in[0]) || !std::isfinite(in[1]) || !std::isfinite(in[2]) ||
            !std::isfinite(in[3])) {
            std::copy(kMagenta.begin(), kMagenta.end(), out);
            ++result.nonfinite_pixels;
            continue;
        }
        for (int c = 0; c < 3; ++c) {
            const float exposed = in[c] * exposure_scale;
            const float display =
                op == Tonemap::aces ? aces_filmic(exposed) : std::clamp(exposed, 0.0f, 1.0f);
            out[c] = to_unorm8(srgb_oetf(display));
        }
        out[3] = to_unorm8(std::clamp(in[3], 0.0f, 1.0f));
    }
    return result;
}

float exposure_scale_from_ev100(float ev100) {
    // Saturation-based sensitivity (ISO 12232): the luminance that saturates the sensor
    // is L_max = 78 / (S * q) * 2^EV100, with ISO speed S = 100 and lens/vignetting
    // factor q = 0.65, so 78 / (100 * 0.65) = 1.2. Dividing by L_max maps it to 1.0
    // (as in Lagarde & de Rousiers, "Moving Frostbite to PBR", 2014).
    return 1.0f / (1.2f * std::exp2(ev100));
}

ImageRGBA8 heatmap(const ImageR32F& values, float max_value) {
    check_positive("heatmap", "max_value", max_value);
    if (!values.consistent()) throw Error("heatmap: pixel count does not match size");
    ImageRGBA8 image{values.width, values.height,
                     std::vector<std::uint8_t>(values.pixel_count() * 4)};
    constexpr int kSegments = static_cast<int>(kInferno.size()) - 1;
    for (std::size_t i = 0; i < values.pixel_count(); ++i) {
        std::uint8_t* out = image.pixels.data() + 4 * i;
        const float v = values.pixels[i];
        if (!std::isfinite(v)) {
            std::copy(kMagenta.begin(), kMagenta.end(), out);
            continue;
        }
        const float t = std::clamp(v / max_value, 0.0f, 1.0f) * kSegments;
        const int k = std::min(static_cast<int>(t), kSegments - 1);
        const float f = t - static_cast<float>(k);
        for (int c = 0; c < 3; ++c) {
            const float a = kInferno[k][c], b = kInferno[k + 1][c];
            out[c] = to_unorm8(a + (b - a) * f);
        }
        out[3] = 255;
    }
    return image;
}

}  // namespace brume::io
