#include "scene/terrain.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <thread>

#include <png.h>

#include "brume/error.h"
#include "io/atomic_file.h"

namespace brume::scene {
namespace {

constexpr const char* k_terrain_ptr = "/geometry/terrain";

// "<scene>: /geometry/terrain/<key>: <reason>", or without the scene when none is known.
[[noreturn]] void fail(const std::string& source, const std::string& key,
                       const std::string& reason) {
    const std::string where = std::string(k_terrain_ptr) + (key.empty() ? "" : "/" + key);
    throw Error(source.empty() ? where + ": " + reason : source + ": " + where + ": " + reason);
}

std::string number(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

// ---- Row-parallel loops --------------------------------------------------------------

// Runs f(row) for every row on all cores. Rows are independent and each writes only its
// own outputs, so the result does not depend on the thread count or schedule.
template <typename F>
void for_each_row(std::uint32_t rows, const F& f) {
    std::atomic<std::uint32_t> next{0};
    const auto work = [&] {
        for (std::uint32_t r = next.fetch_add(1); r < rows; r = next.fetch_add(1)) f(r);
    };
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    const unsigned extra = rows < 64 ? 0u : std::min(cores, 64u) - 1u;
    std::vector<std::thread> threads;
    try {
        for (unsigned i = 0; i < extra; ++i) threads.emplace_back(work);
    } catch (const std::system_error&) {
        // Fewer threads than asked for: the ones running and this one finish the rows.
    }
    work();
    for (std::thread& t : threads) t.join();
}

// ---- Procedural terrain --------------------------------------------------------------

std::uint32_t mix32(std::uint32_t h) {
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return h;
}

std::uint32_t hash2(std::int32_t x, std::int32_t y, std::uint32_t seed) {
    return mix32(seed ^
                 mix32(static_cast<std::uint32_t>(y) ^ mix32(static_cast<std::uint32_t>(x))));
}

float fade(float t) {
    return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f);
}

// 2D gradient (Perlin) noise in about [-1, 1], zero at lattice points.
float gradient_noise(glm::vec2 p, std::uint32_t seed) {
    static constexpr float s = 0.70710678f;
    static constexpr glm::vec2 grads[8] = {{1, 0}, {-1, 0}, {0, 1},  {0, -1},
                                           {s, s}, {-s, s}, {s, -s}, {-s, -s}};
    const float fx = std::floor(p.x), fy = std::floor(p.y);
    const auto ix = static_cast<std::int32_t>(fx), iy = static_cast<std::int32_t>(fy);
    const float tx = p.x - fx, ty = p.y - fy;
    const auto corner = [&](std::int32_t dx, std::int32_t dy) {
        const glm::vec2 g = grads[hash2(ix + dx, iy + dy, seed) & 7u];
        return g.x * (tx - static_cast<float>(dx)) + g.y * (ty - static_cast<float>(dy));
    };
    const float u = fade(tx), v = fade(ty);
    const float a = corner(0, 0) + u * (corner(1, 0) - corner(0, 0));
    const float b = corner(0, 1) + u * (corner(1, 1) - corner(0, 1));
    return 1.41421356f * (a + v * (b - a));
}

// Fractal sum: each octave has twice the frequency and half the amplitude of the one
// before, and is rotated (3-4-5 triangle: exact) so the lattices do not line up into
// visible axis-aligned ridges.
float fbm(glm::vec2 p, int octaves, std::uint32_t seed) {
    float sum = 0.0f, amplitude = 1.0f, total = 0.0f;
    for (int o = 0; o < octaves; ++o) {
        sum += amplitude * gradient_noise(p, seed + static_cast<std::uint32_t>(o) * 0x9e3779b9u);
        total += amplitude;
        amplitude *= 0.5f;
        p = 2.0f * glm::vec2(0.8f * p.x - 0.6f * p.y, 0.6f * p.x + 0.8f * p.y) +
            glm::vec2(17.31f, -5.77f);
    }
    return sum / total;
}

float smoothstep(float e0, float e1, float x) {
    const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

void validate_common(const TerrainDesc& d, const std::string& source) {
    if (!(d.metres_per_texel > 0.0f) || !std::isfinite(d.metres_per_texel)) {
        fail(source, "metres_per_texel",
             "must be a finite number > 0 (got " + number(d.metres_per_texel) + ")");
    }
    if (!std::isfinite(d.height_min_m) || !std::isfinite(d.height_max_m) ||
        !(d.height_max_m > d.height_min_m)) {
        fail(source, "height_max",
             "height_max (" + number(d.height_max_m) + ") must be greater than height_min (" +
                 number(d.height_min_m) + ")");
    }
}

void check_extent(std::uint32_t w, std::uint32_t h, float metres_per_texel,
                  const std::string& source, const std::string& key) {
    const double half = 0.5 * (std::max(w, h) - 1.0) * metres_per_texel;
    if (half > SceneLimits::max_coordinate_m) {
        fail(source, key,
             "the terrain reaches " + number(half) +
                 " m from the origin; coordinates are "
                 "limited to " +
                 number(SceneLimits::max_coordinate_m) + " m");
    }
}

// Raw shape before normalisation: fbm hills, domain-warped so that ridges bend, with a
// meandering valley along z through the middle of the grid.
float raw_height(glm::vec2 xz, const TerrainDesc& d, float half_extent, float phase) {
    const glm::vec2 p = xz / d.feature_size_m;
    const glm::vec2 warp(fbm(p + glm::vec2(5.2f, 1.3f), 3, d.seed ^ 0x68bc21ebu),
                         fbm(p + glm::vec2(1.7f, 9.2f), 3, d.seed ^ 0x02e5be93u));
    const glm::vec2 q = p + 0.45f * warp;
    // Ridged noise (1 - |n|, squared) gives sharp crests and gullies that rounded fbm
    // alone lacks; the blend keeps the large shapes of the fbm.
    const float ridges =
        1.0f - std::fabs(fbm(q * 1.7f + glm::vec2(3.1f, 7.9f), d.octaves, d.seed ^ 0x1b873593u));
    const float hills = 0.6f * (0.5f + 0.5f * fbm(q, d.octaves, d.seed)) + 0.4f * ridges * ridges;
    const float centre_x = 0.15f * half_extent * std::sin(xz.y / half_extent * 1.3f + phase);
    const float across = std::fabs(xz.x - centre_x) / half_extent;  // 0 on the valley line
    const float flank = smoothstep(0.06f, 0.6f, across);
    // The floor keeps a little of the noise so it is not a flat plane; the flanks rise
    // into hills whose crests carry all of it.
    return (1.0f - flank) * 0.06f * hills + flank * (0.25f + 0.75f * hills);
}

void build_procedural(const TerrainDesc& d, const std::string& source, Heightfield& hf) {
    if (d.resolution < 2 || d.resolution > SceneLimits::max_terrain_resolution) {
        fail(source, "resolution",
             "must be an integer in [2, " + std::to_string(SceneLimits::max_terrain_resolution) +
                 "] (got " + std::to_string(d.resolution) + ")");
    }
    if (d.octaves < 1 || d.octaves > k_max_terrain_octaves) {
        fail(source, "octaves",
             "must be an integer in [1, " + std::to_string(k_max_terrain_octaves) + "] (got " +
                 std::to_string(d.octaves) + ")");
    }
    if (!(d.feature_size_m > 0.0f) || !std::isfinite(d.feature_size_m)) {
        fail(source, "feature_size",
             "must be a finite number > 0 (got " + number(d.feature_size_m) + ")");
    }
    check_extent(d.resolution, d.resolution, d.metres_per_texel, source, "metres_per_texel");

    const std::uint32_t n = d.resolution;
    hf.width = hf.height = n;
    // Heights are a function of world xz, so the origin is needed while generating.
    hf.origin_xz = glm::vec2(-0.5f * static_cast<float>(n - 1) * d.metres_per_texel);
    hf.heights_m.assign(std::size_t{n} * n, 0.0f);
    const float half_extent = 0.5f * static_cast<float>(n - 1) * d.metres_per_texel;
    const float phase =
        static_cast<float>(mix32(d.seed ^ 0x5bd1e995u)) * (6.2831853f / 4294967296.0f);

    std::vector<float> row_lo(n), row_hi(n);
    for_each_row(n, [&](std::uint32_t j) {
        float lo = INFINITY, hi = -INFINITY;
        float* row = hf.heights_m.data() + std::size_t{j} * n;
        for (std::uint32_t i = 0; i < n; ++i) {
            const glm::vec2 xz = hf.origin_xz + glm::vec2(i, j) * d.metres_per_texel;
            row[i] = raw_height(xz, d, half_extent, phase);
            lo = std::min(lo, row[i]);
            hi = std::max(hi, row[i]);
        }
        row_lo[j] = lo;
        row_hi[j] = hi;
    });
    // Normalise so the terrain spans exactly the range the scene asks for.
    const float lo = *std::min_element(row_lo.begin(), row_lo.end());
    const float hi = *std::max_element(row_hi.begin(), row_hi.end());
    const double scale = hi > lo ? (double{d.height_max_m} - d.height_min_m) / (hi - lo) : 0.0;
    for (float& h : hf.heights_m) {
        h = static_cast<float>(d.height_min_m + (double{h} - lo) * scale);
        h = std::clamp(h, d.height_min_m, d.height_max_m);
    }
}

// ---- PNG heightmaps ------------------------------------------------------------------
// libpng reports errors by longjmp. Jumping over C++ frames with destructors is undefined,
// so each function that calls setjmp holds nothing but plain data, and the C++ caller
// owns the buffers and the cleanup.

struct PngState {
    png_structp png = nullptr;
    png_infop info = nullptr;
    std::FILE* file = nullptr;
    char message[256] = "";
};

void on_png_error(png_structp png, png_const_charp message) {
    auto* state = static_cast<PngState*>(png_get_error_ptr(png));
    std::snprintf(state->message, sizeof state->message, "%s", message);
    png_longjmp(png, 1);
}

// Warnings (an odd ancillary chunk, say) do not change the samples; stay quiet.
void on_png_warning(png_structp, png_const_charp) {}

bool png_read_header(PngState& s, png_uint_32& width, png_uint_32& height, int& bit_depth,
                     int& color_type) {
    if (setjmp(png_jmpbuf(s.png))) return false;
    png_init_io(s.png, s.file);
    png_read_info(s.png, s.info);
    int interlace = 0, compression = 0, filter = 0;
    png_get_IHDR(s.png, s.info, &width, &height, &bit_depth, &color_type, &interlace, &compression,
                 &filter);
    return true;
}

bool png_read_pixels(PngState& s, png_bytepp rows, std::size_t row_bytes) {
    if (setjmp(png_jmpbuf(s.png))) return false;
    png_set_interlace_handling(s.png);
    png_read_update_info(s.png, s.info);
    // The rows were sized for 16-bit grey; never let libpng write past them.
    if (png_get_rowbytes(s.png, s.info) != row_bytes) {
        std::snprintf(s.message, sizeof s.message, "unexpected row size %zu (expected %zu)",
                      static_cast<std::size_t>(png_get_rowbytes(s.png, s.info)), row_bytes);
        return false;
    }
    png_read_image(s.png, rows);
    png_read_end(s.png, nullptr);
    return true;
}

bool png_write_all(PngState& s, png_uint_32 width, png_uint_32 height, png_bytepp rows) {
    if (setjmp(png_jmpbuf(s.png))) return false;
    png_init_io(s.png, s.file);
    png_set_IHDR(s.png, s.info, width, height, 16, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(s.png, s.info);
    png_write_image(s.png, rows);
    png_write_end(s.png, nullptr);
    return true;
}

std::string color_type_name(int color_type) {
    switch (color_type) {
        case PNG_COLOR_TYPE_GRAY:
            return "greyscale";
        case PNG_COLOR_TYPE_GRAY_ALPHA:
            return "greyscale+alpha";
        case PNG_COLOR_TYPE_PALETTE:
            return "palette";
        case PNG_COLOR_TYPE_RGB:
            return "RGB";
        case PNG_COLOR_TYPE_RGB_ALPHA:
            return "RGBA";
        default:
            return "colour type " + std::to_string(color_type);
    }
}

void build_from_png(const TerrainDesc& d, const std::string& base_dir, const std::string& source,
                    Heightfield& hf) {
    const std::string path = resolve_scene_path(base_dir, d.heightmap);
    const auto bad = [&](const std::string& reason) {
        fail(source, "heightmap", path + ": " + reason);
    };

    PngState s;
    struct Cleanup {
        PngState& s;
        ~Cleanup() {
            if (s.png != nullptr) png_destroy_read_struct(&s.png, &s.info, nullptr);
            if (s.file != nullptr) std::fclose(s.file);
        }
    } cleanup{s};
    s.file = std::fopen(path.c_str(), "rb");
    if (s.file == nullptr) bad(std::string("cannot open heightmap: ") + std::strerror(errno));
    s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &s, on_png_error, on_png_warning);
    if (s.png == nullptr) bad("cannot initialise libpng");
    s.info = png_create_info_struct(s.png);
    if (s.info == nullptr) bad("cannot initialise libpng");

    png_uint_32 width = 0, height = 0;
    int bit_depth = 0, color_type = 0;
    if (!png_read_header(s, width, height, bit_depth, color_type)) {
        bad(std::string("cannot read PNG heightmap: ") + s.message);
    }
    // 8 bits give 256 height levels, which shows as terracing on any real slope; colour
    // channels have no agreed meaning as height. Converting either would hide a mistake.
    if (color_type != PNG_COLOR_TYPE_GRAY || bit_depth != 16) {
        bad("is a " + std::to_string(bit_depth) + "-bit " + color_type_name(color_type) +
            " PNG; heightmaps must be 16-bit greyscale (one channel: 8 bits give only 256 "
            "height levels, which shows as terracing)");
    }
    const std::uint32_t max_res = SceneLimits::max_terrain_resolution;
    if (width < 2 || height < 2 || width > max_res || height > max_res) {
        bad("is " + std::to_string(width) + " x " + std::to_string(height) +
            " texels; heightmaps must be 2 to " + std::to_string(max_res) +
            " texels a side (SceneLimits::max_terrain_resolution)");
    }
    check_extent(width, height, d.metres_per_texel, source, "metres_per_texel");

    const std::size_t row_bytes = std::size_t{width} * 2;
    std::vector<png_byte> pixels(row_bytes * height);
    std::vector<png_bytep> rows(height);
    for (std::uint32_t j = 0; j < height; ++j) rows[j] = pixels.data() + j * row_bytes;
    if (!png_read_pixels(s, rows.data(), row_bytes))
        bad(std::string("cannot read PNG heightmap: ") + s.message);

    hf.width = width;
    hf.height = height;
    hf.heights_m.resize(std::size_t{width} * height);
    const double lo = d.height_min_m, span = double{d.height_max_m} - d.height_min_m;
    for (std::size_t k = 0; k < hf.heights_m.size(); ++k) {
        // PNG stores 16-bit samples big-endian.
        const unsigned v = (unsigned{pixels[2 * k]} << 8) | pixels[2 * k + 1];
        hf.heights_m[k] = static_cast<float>(lo + span * (v / 65535.0));
    }
}

// Max |gradient| of the bilinear surface. In a cell, dh/dx is linear in the z fraction
// only and dh/dz in the x fraction only, so |gradient|^2 = gx(v)^2 + gz(u)^2 peaks at
// max gx^2 + max gz^2, each taken over the cell's two edges: exact, not sampled. The
// clamped extension outside the grid only has gradients already counted on its edges.
float max_bilinear_slope(const Heightfield& hf) {
    if (hf.width < 2 || hf.height < 2) return 0.0f;
    std::vector<double> row_max(hf.height - 1, 0.0);
    for_each_row(hf.height - 1, [&](std::uint32_t j) {
        const float* r0 = hf.heights_m.data() + std::size_t{j} * hf.width;
        const float* r1 = r0 + hf.width;
        double worst = 0.0;
        for (std::uint32_t i = 0; i + 1 < hf.width; ++i) {
            const double dx0 = double{r0[i + 1]} - r0[i], dx1 = double{r1[i + 1]} - r1[i];
            const double dz0 = double{r1[i]} - r0[i], dz1 = double{r1[i + 1]} - r0[i + 1];
            worst =
                std::max(worst, std::max(dx0 * dx0, dx1 * dx1) + std::max(dz0 * dz0, dz1 * dz1));
        }
        row_max[j] = worst;
    });
    const double worst = *std::max_element(row_max.begin(), row_max.end());
    // A relative margin keeps the bound conservative against float rounding on the GPU.
    return static_cast<float>(std::sqrt(worst) / hf.metres_per_texel * (1.0 + 1.0e-5));
}

}  // namespace

std::string resolve_scene_path(const std::string& base_dir, const std::string& path) {
    if (base_dir.empty()) return path;
    return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

Heightfield build_heightfield(const TerrainDesc& desc, const std::string& base_dir,
                              const std::string& source_for_errors) {
    validate_common(desc, source_for_errors);
    Heightfield hf;
    hf.metres_per_texel = desc.metres_per_texel;
    if (desc.heightmap.empty()) {
        build_procedural(desc, source_for_errors, hf);
    } else {
        build_from_png(desc, base_dir, source_for_errors, hf);
    }
    hf.origin_xz = -0.5f *
                   glm::vec2(static_cast<float>(hf.width - 1), static_cast<float>(hf.height - 1)) *
                   hf.metres_per_texel;
    const auto [lo, hi] = std::minmax_element(hf.heights_m.begin(), hf.heights_m.end());
    hf.min_height_m = *lo;
    hf.max_height_m = *hi;
    hf.max_slope = max_bilinear_slope(hf);
    return hf;
}

float sample_height_bilinear(const Heightfield& hf, glm::vec2 xz) {
    if (hf.width == 0 || hf.height == 0 ||
        hf.heights_m.size() < std::size_t{hf.width} * hf.height) {
        return 0.0f;
    }
    const auto axis = [](float world, float origin, float step, std::uint32_t n, std::uint32_t& i0,
                         std::uint32_t& i1, float& t) {
        float u = (world - origin) / step;
        if (std::isnan(u)) u = 0.0f;
        u = std::clamp(u, 0.0f, static_cast<float>(n - 1));
        const float f = std::floor(u);
        i0 = static_cast<std::uint32_t>(f);
        i1 = std::min(i0 + 1, n - 1);
        t = u - f;
    };
    std::uint32_t x0, x1, z0, z1;
    float tx, tz;
    axis(xz.x, hf.origin_xz.x, hf.metres_per_texel, hf.width, x0, x1, tx);
    axis(xz.y, hf.origin_xz.y, hf.metres_per_texel, hf.height, z0, z1, tz);
    const auto at = [&](std::uint32_t i, std::uint32_t j) {
        return hf.heights_m[std::size_t{j} * hf.width + i];
    };
    const float a = at(x0, z0) + tx * (at(x1, z0) - at(x0, z0));
    const float b = at(x0, z1) + tx * (at(x1, z1) - at(x0, z1));
    return a + tz * (b - a);
}

void write_heightmap_png(const std::string& path, const Heightfield& hf) {
    const auto bad = [&](const std::string& reason) { throw Error(path + ": " + reason); };
    if (hf.width == 0 || hf.height == 0 || hf.width > 0x7fffffffu || hf.height > 0x7fffffffu) {
        bad("cannot write a " + std::to_string(hf.width) + " x " + std::to_string(hf.height) +
            " heightmap");
    }
    if (hf.heights_m.size() != std::size_t{hf.width} * hf.height) {
        bad("heightfield has " + std::to_string(hf.heights_m.size()) + " heights for " +
            std::to_string(hf.width) + " x " + std::to_string(hf.height) + " texels");
    }
    const std::size_t row_bytes = std::size_t{hf.width} * 2;
    std::vector<png_byte> pixels(row_bytes * hf.height);
    const double lo = hf.min_height_m, span = double{hf.max_height_m} - hf.min_height_m;
    for (std::size_t k = 0; k < hf.heights_m.size(); ++k) {
        const double t = span > 0.0 ? (hf.heights_m[k] - lo) / span : 0.0;
        const auto v = static_cast<unsigned>(std::lround(std::clamp(t, 0.0, 1.0) * 65535.0));
        pixels[2 * k] = static_cast<png_byte>(v >> 8);
        pixels[2 * k + 1] = static_cast<png_byte>(v & 0xffu);
    }
    std::vector<png_bytep> rows(hf.height);
    for (std::uint32_t j = 0; j < hf.height; ++j) rows[j] = pixels.data() + j * row_bytes;

    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(parent, ec);
        if (ec) bad("cannot create folder " + parent.string() + ": " + ec.message());
    }
    // Written under a temporary name and renamed when complete (io/atomic_file.h); declared
    // first so that a failure removes the temporary after the file is closed.
    io::AtomicFile atomic(path);
    PngState s;
    struct Cleanup {
        PngState& s;
        ~Cleanup() {
            if (s.png != nullptr) png_destroy_write_struct(&s.png, &s.info);
            if (s.file != nullptr) std::fclose(s.file);
        }
    } cleanup{s};
    s.file = std::fopen(atomic.temp_path().c_str(), "wb");
    if (s.file == nullptr) bad(std::string("cannot create heightmap: ") + std::strerror(errno));
    s.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &s, on_png_error, on_png_warning);
    if (s.png == nullptr) bad("cannot initialise libpng");
    s.info = png_create_info_struct(s.png);
    if (s.info == nullptr) bad("cannot initialise libpng");
    if (!png_write_all(s, hf.width, hf.height, rows.data())) {
        bad(std::string("cannot write PNG heightmap: ") + s.message);
    }
    std::FILE* file = s.file;
    s.file = nullptr;
    if (std::fclose(file) != 0) bad(std::string("cannot write heightmap: ") + std::strerror(errno));
    atomic.commit();
}

}  // namespace brume::scene
