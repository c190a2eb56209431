// The fixed data the block encoders are measured on (tests and bench/bc_bench.cpp):
// - photo-like images: Debian ships no Kodak-style photograph set, so these are generated,
//   deterministic for an index: a sky gradient, overlapping lit objects with soft and hard
//   edges, fractal (1/f) texture in luminance and chroma, and sensor noise, the statistics
//   BC1 benchmarks stress (smooth gradients, edges between colours, fine texture);
// - volumes: slices of smooth signed distance fields (a sphere and a torus, scaled to [0,1])
//   and of noisy density (fractal noise through a soft threshold, as fog models hold).
// Everything is a pure function of its arguments (no std:: distributions, whose output
// differs between standard libraries).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace brume::test {

// SplitMix64: a fixed, portable stream of random numbers.
struct CorpusRng {
    std::uint64_t state;
    explicit CorpusRng(std::uint64_t seed) : state(seed) {}
    std::uint64_t next() {
        std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    float uniform() { return float(next() >> 40) / float(1u << 24); }  // [0,1)
    float gaussian() {                                                 // Box-Muller
        const float u = std::max(uniform(), 1e-7f), v = uniform();
        return std::sqrt(-2.0f * std::log(u)) * std::cos(6.2831853f * v);
    }
};

// Smooth value noise on a lattice of hashed values, and its fractal sum (amplitude 1/f).
inline float corpus_hash(int x, int y, int z, std::uint32_t seed) {
    std::uint32_t h = std::uint32_t(x) * 73856093u ^ std::uint32_t(y) * 19349663u ^
                      std::uint32_t(z) * 83492791u ^ seed * 2654435761u;
    h ^= h >> 13;
    h *= 0x5bd1e995u;
    h ^= h >> 15;
    return float(h & 0xFFFFFFu) / float(0xFFFFFF);
}

inline float corpus_value_noise(float x, float y, float z, std::uint32_t seed) {
    const int ix = int(std::floor(x)), iy = int(std::floor(y)), iz = int(std::floor(z));
    const float fx = x - float(ix), fy = y - float(iy), fz = z - float(iz);
    const float sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy),
                sz = fz * fz * (3 - 2 * fz);
    float c[2][2];
    for (int dz = 0; dz < 2; ++dz)
        for (int dy = 0; dy < 2; ++dy) {
            const float a = corpus_hash(ix, iy + dy, iz + dz, seed),
                        b = corpus_hash(ix + 1, iy + dy, iz + dz, seed);
            c[dz][dy] = a + (b - a) * sx;
        }
    const float y0 = c[0][0] + (c[0][1] - c[0][0]) * sy, y1 = c[1][0] + (c[1][1] - c[1][0]) * sy;
    return y0 + (y1 - y0) * sz;
}

inline float corpus_fbm(float x, float y, float z, int octaves, std::uint32_t seed) {
    float sum = 0.0f, amplitude = 0.5f, norm = 0.0f;
    for (int o = 0; o < octaves; ++o) {
        sum += amplitude * corpus_value_noise(x, y, z, seed + std::uint32_t(o));
        norm += amplitude;
        x *= 2.0f;
        y *= 2.0f;
        z *= 2.0f;
        amplitude *= 0.5f;
    }
    return sum / norm;
}

inline constexpr int corpus_image_count = 8;

// Photo-like image `index` (0 .. corpus_image_count - 1), RGBA8 (alpha 255), row-major.
inline std::vector<std::uint8_t> photo_like_image(int index, int width, int height) {
    CorpusRng rng(0xB5u + std::uint64_t(index) * 7919u);
    const auto seed = std::uint32_t(index * 101 + 7);
    // sky: a vertical gradient between two colours
    float top[3], bottom[3];
    for (int c = 0; c < 3; ++c) {
        top[c] = 60.0f + 180.0f * rng.uniform();
        bottom[c] = 40.0f + 200.0f * rng.uniform();
    }
    struct Object {
        float cx, cy, rx, ry, softness, colour[3], light;
        bool box;
    };
    std::vector<Object> objects(10 + std::size_t(index % 4) * 3);
    for (auto& o : objects) {
        o.cx = rng.uniform();
        o.cy = rng.uniform();
        o.rx = 0.05f + 0.3f * rng.uniform();
        o.ry = 0.05f + 0.3f * rng.uniform();
        o.softness = rng.uniform() < 0.5f ? 0.002f : 0.03f * rng.uniform() + 0.002f;
        for (float& c : o.colour) c = 255.0f * rng.uniform();
        o.light = 0.3f + 0.7f * rng.uniform();
        o.box = rng.uniform() < 0.4f;
    }
    const float texture = 0.1f + 0.3f * float(index % 3) / 2.0f;  // strength of the fine detail
    const float noise = 1.0f + float(index % 4);                  // sensor noise sigma (8-bit)
    std::vector<std::uint8_t> out(std::size_t(width) * std::size_t(height) * 4);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const float u = float(x) / float(width), v = float(y) / float(height);
            float rgb[3];
            for (int c = 0; c < 3; ++c) rgb[c] = top[c] + (bottom[c] - top[c]) * v;
            for (const auto& o : objects) {
                const float dx = (u - o.cx) / o.rx, dy = (v - o.cy) / o.ry;
                const float d =
                    o.box ? std::max(std::abs(dx), std::abs(dy)) : std::sqrt(dx * dx + dy * dy);
                const float cover =
                    std::clamp((1.0f - d) / (o.softness / std::min(o.rx, o.ry)), 0.0f, 1.0f);
                if (cover <= 0.0f) continue;
                // lit from the upper left: brighter towards it
                const float shade =
                    o.light * (1.0f - 0.35f * std::clamp(0.5f * (dx + dy) + 0.5f, 0.0f, 1.0f));
                for (int c = 0; c < 3; ++c) rgb[c] += (o.colour[c] * shade - rgb[c]) * cover;
            }
            const float fx = float(x) / 16.0f, fy = float(y) / 16.0f;
            const float lum = corpus_fbm(fx, fy, 0.0f, 5, seed) - 0.5f;
            const float chroma = corpus_fbm(fx * 0.5f, fy * 0.5f, 3.0f, 3, seed + 50u) - 0.5f;
            for (int c = 0; c < 3; ++c) {
                float value =
                    rgb[c] * (1.0f + texture * 2.0f * lum) + (c == 0 ? 30.0f : -15.0f) * chroma;
                value += noise * rng.gaussian();
                out[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4 + std::size_t(c)] =
                    std::uint8_t(std::clamp(std::lround(value), 0l, 255l));
            }
            out[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4 + 3] = 255;
        }
    return out;
}

enum class CorpusVolume { sphere_sdf, torus_sdf, noisy_density };

// A volume of n^3 values in [0,1], x fastest. The distance fields are normalised as a baked
// tile stores them: 0.5 + d / (2 range), range = the distance that maps to 0 or 1.
inline std::vector<float> corpus_volume(CorpusVolume kind, int n) {
    std::vector<float> v(std::size_t(n) * std::size_t(n) * std::size_t(n));
    const float range = 0.5f * float(n);  // voxels
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const float px = float(x) + 0.5f - 0.5f * float(n),
                            py = float(y) + 0.5f - 0.5f * float(n),
                            pz = float(z) + 0.5f - 0.5f * float(n);
                float value = 0.0f;
                if (kind == CorpusVolume::sphere_sdf) {
                    const float d = std::sqrt(px * px + py * py + pz * pz) - 0.3f * float(n);
                    value = std::clamp(0.5f + d / (2.0f * range), 0.0f, 1.0f);
                } else if (kind == CorpusVolume::torus_sdf) {
                    const float q = std::sqrt(px * px + pz * pz) - 0.28f * float(n);
                    const float d = std::sqrt(q * q + py * py) - 0.1f * float(n);
                    value = std::clamp(0.5f + d / (2.0f * range), 0.0f, 1.0f);
                } else {
                    const float f =
                        corpus_fbm(float(x) / 8.0f, float(y) / 8.0f, float(z) / 8.0f, 4, 77u);
                    value = std::clamp((f - 0.4f) * 4.0f, 0.0f,
                                       1.0f);  // soft threshold: empty, edges, dense
                }
                v[(std::size_t(z) * std::size_t(n) + std::size_t(y)) * std::size_t(n) +
                  std::size_t(x)] = value;
            }
    return v;
}

// The 4x4 block at (bx, by) of a w-wide single-channel slice (row-major), into out[16].
inline void corpus_block(const float* slice, int w, int bx, int by, float out[16]) {
    for (int i = 0; i < 16; ++i)
        out[i] = slice[std::size_t(by * 4 + i / 4) * std::size_t(w) + std::size_t(bx * 4 + i % 4)];
}

}  // namespace brume::test
