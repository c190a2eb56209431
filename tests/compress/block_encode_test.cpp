// Brume's block encoders on the fixed corpus (tests/compress/bc_corpus.h): quality against
// stb_dxt (its high-quality mode, linked here and in the benchmark only, as a baseline),
// near-optimality of BC4 against an exhaustive endpoint search, the precision of the BC1
// scalar encoding and the conservative bound that keeps a march from overstepping.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "assets/block_encode.h"
#include "compress/bc_corpus.h"
#include "shared/block_compression.h"
#include "voxel/block_decode.h"

#define STB_DXT_IMPLEMENTATION
#define STB_DXT_STATIC
#include <stb/stb_dxt.h>

namespace brume {
namespace {

using test::corpus_block;
using test::corpus_volume;
using test::CorpusVolume;

struct ErrorStats {
    double sum_sq = 0.0;
    std::uint64_t count = 0;
    double max_abs = 0.0;
    void add(double d) {
        sum_sq += d * d;
        ++count;
        max_abs = std::max(max_abs, std::abs(d));
    }
    double rms() const { return std::sqrt(sum_sq / double(count)); }
    // PSNR against a peak of `peak` (255 for 8-bit, 1 for [0,1] data)
    double psnr(double peak) const {
        return 10.0 * std::log10(peak * peak / (sum_sq / double(count)));
    }
};

// The 4x4 RGBA block at (bx, by) of a w-wide image.
void image_block(const std::vector<std::uint8_t>& image, int w, int bx, int by,
                 std::uint8_t out[64]) {
    for (int i = 0; i < 16; ++i)
        std::memcpy(
            out + 4 * i,
            image.data() +
                (std::size_t(by * 4 + i / 4) * std::size_t(w) + std::size_t(bx * 4 + i % 4)) * 4,
            4);
}

constexpr int image_size = 128;  // 1024 blocks per image, 8 images

TEST(BlockEncode, Bc1MatchesOrBeatsStbDxtHighQualityOnPhotoLikeImages) {
    // Threshold: Brume's PSNR >= stb_dxt's (STB_DXT_HIGHQUAL) on the same blocks, both decoded
    // by the same decoder (decode_bc1, the GPU's). This is the quality the bake promises.
    ErrorStats brume_err, stb_err;
    for (int index = 0; index < test::corpus_image_count; ++index) {
        const auto image = test::photo_like_image(index, image_size, image_size);
        ErrorStats brume_image, stb_image;
        for (int by = 0; by < image_size / 4; ++by)
            for (int bx = 0; bx < image_size / 4; ++bx) {
                std::uint8_t src[64], a[64], b[64];
                image_block(image, image_size, bx, by, src);
                bc::decode_bc1(bc::encode_bc1(src), a);
                bc::Block8 stb;
                stb_compress_dxt_block(stb.data(), src, 0, STB_DXT_HIGHQUAL);
                bc::decode_bc1(stb, b);
                for (int i = 0; i < 16; ++i)
                    for (int c = 0; c < 3; ++c) {
                        brume_image.add(double(a[4 * i + c]) - double(src[4 * i + c]));
                        stb_image.add(double(b[4 * i + c]) - double(src[4 * i + c]));
                        brume_err.add(double(a[4 * i + c]) - double(src[4 * i + c]));
                        stb_err.add(double(b[4 * i + c]) - double(src[4 * i + c]));
                    }
            }
        std::printf("image %d: BC1 Brume %.3f dB (max %.0f), stb_dxt %.3f dB (max %.0f)\n", index,
                    brume_image.psnr(255.0), brume_image.max_abs, stb_image.psnr(255.0),
                    stb_image.max_abs);
    }
    std::printf("BC1 corpus: Brume %.3f dB (max %.0f), stb_dxt high quality %.3f dB (max %.0f)\n",
                brume_err.psnr(255.0), brume_err.max_abs, stb_err.psnr(255.0), stb_err.max_abs);
    EXPECT_GE(brume_err.psnr(255.0), stb_err.psnr(255.0));
}

TEST(BlockEncode, Bc1ConstantColoursTakeTheBestPaletteEntry) {
    // A constant colour's best encoding puts it on an interpolant: per channel the closest
    // value a (q0, q1) pair reaches at index 2 (the table the encoder searches once). The
    // 8-bit lerp does not reach every value from every order of the endpoints, so the
    // threshold is 1 of 255 for every grey level (measured: 1), against up to 4 for the
    // nearest single endpoint (5-bit steps of 8.2).
    int worst = 0;
    for (int v = 0; v < 256; ++v) {
        std::uint8_t src[64], out[64];
        for (int i = 0; i < 16; ++i) {
            src[4 * i] = src[4 * i + 1] = src[4 * i + 2] = std::uint8_t(v);
            src[4 * i + 3] = 255;
        }
        bc::decode_bc1(bc::encode_bc1(src), out);
        for (int i = 0; i < 16; ++i)
            for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(out[4 * i + c]) - v));
    }
    std::printf("BC1 constant grey levels: worst error %d of 255\n", worst);
    EXPECT_LE(worst, 1);
}

double bc4_sse(const float v[16], const bc::Block8& b) {
    float d[16];
    bc::decode_bc4(b, d);
    double s = 0.0;
    for (int i = 0; i < 16; ++i) s += double(d[i] - v[i]) * double(d[i] - v[i]);
    return s;
}

// The exhaustive optimum: every (r0, r1) pair of both palettes, indices chosen per texel.
double bc4_optimum_sse(const float v[16]) {
    float units[16];
    for (int i = 0; i < 16; ++i) units[i] = v[i] * 255.0f;
    double best = std::numeric_limits<double>::max();
    for (std::uint32_t r0 = 0; r0 < 256; ++r0)
        for (std::uint32_t r1 = 0; r1 < 256; ++r1)
            best = std::min(best, double(shd::bc4_cost(units, r0, r1)) / (255.0 * 255.0));
    return best;
}

TEST(BlockEncode, Bc4IsNearTheExhaustiveOptimumAndBeatsStbDxt) {
    // 96 blocks: from the noisy density, the distance fields and random values. Thresholds:
    // (1) Brume's total squared error is within 5% of the exhaustive search's (measured 1.9%:
    // the search misses the optimum only on noisy blocks whose best endpoints lie in another
    // basin than the extremes' and the least-squares fit's); (2) on the whole corpus Brume's
    // PSNR >= stb_dxt's BC4.
    std::vector<std::array<float, 16>> blocks;
    const int n = 32;
    for (auto kind :
         {CorpusVolume::noisy_density, CorpusVolume::sphere_sdf, CorpusVolume::torus_sdf}) {
        const auto vol = corpus_volume(kind, n);
        for (int k = 0; k < 24; ++k) {
            std::array<float, 16> b;
            const int z = (k * 7) % n, bx = (k * 3) % (n / 4), by = (k * 5) % (n / 4);
            corpus_block(vol.data() + std::size_t(z) * n * n, n, bx, by, b.data());
            blocks.push_back(b);
        }
    }
    test::CorpusRng rng(99);
    for (int k = 0; k < 24; ++k) {
        std::array<float, 16> b;
        const float lo = rng.uniform(), hi = lo + (1.0f - lo) * rng.uniform();
        for (float& x : b)
            x = k % 3 == 0 ? (rng.uniform() < 0.3f ? 0.0f : lo + (hi - lo) * rng.uniform())
                           : lo + (hi - lo) * rng.uniform();
        blocks.push_back(b);
    }
    double brume_total = 0.0, optimum_total = 0.0;
    for (const auto& b : blocks) {
        brume_total += bc4_sse(b.data(), bc::encode_bc4(b.data()));
        optimum_total += bc4_optimum_sse(b.data());
    }
    std::printf("BC4 on %zu blocks: Brume SSE %.6g, exhaustive optimum %.6g (+%.2f%%)\n",
                blocks.size(), brume_total, optimum_total,
                100.0 * (brume_total / optimum_total - 1.0));
    EXPECT_LE(brume_total, 1.05 * optimum_total);

    // the corpus against stb_dxt
    ErrorStats brume_err, stb_err;
    for (auto kind :
         {CorpusVolume::noisy_density, CorpusVolume::sphere_sdf, CorpusVolume::torus_sdf}) {
        const auto vol = corpus_volume(kind, n);
        for (int z = 0; z < n; ++z)
            for (int by = 0; by < n / 4; ++by)
                for (int bx = 0; bx < n / 4; ++bx) {
                    float v[16], a[16], s[16];
                    corpus_block(vol.data() + std::size_t(z) * n * n, n, bx, by, v);
                    // stb takes 8-bit input: both encoders are measured against the 8-bit source
                    std::uint8_t u8[16];
                    for (int i = 0; i < 16; ++i) {
                        u8[i] = std::uint8_t(std::lround(v[i] * 255.0f));
                        v[i] = float(u8[i]) / 255.0f;
                    }
                    bc::decode_bc4(bc::encode_bc4(v), a);
                    bc::Block8 stb;
                    stb_compress_bc4_block(stb.data(), u8);
                    bc::decode_bc4(stb, s);
                    for (int i = 0; i < 16; ++i) {
                        brume_err.add(double(a[i] - v[i]) * 255.0);
                        stb_err.add(double(s[i] - v[i]) * 255.0);
                    }
                }
    }
    std::printf("BC4 volumes: Brume %.3f dB (max %.3f of 255), stb_dxt %.3f dB (max %.3f)\n",
                brume_err.psnr(255.0), brume_err.max_abs, stb_err.psnr(255.0), stb_err.max_abs);
    EXPECT_GE(brume_err.psnr(255.0), stb_err.psnr(255.0));
}

TEST(BlockEncode, FastBc4MatchesStbDxtOnTheSameEightBitBlocks) {
    // Effort::fast takes stb_dxt's endpoints (the block's extremes, eight values); its index
    // per texel is the exact nearest interpolant where stb's thresholds approximate it, so
    // on the same 8-bit blocks its error can only be lower or equal. Thresholds: total
    // squared error <= stb's on the whole corpus, and >= the search's (which tries these
    // endpoints among others, so it cannot do worse).
    const int n = 32;
    double fast_sse = 0.0, stb_sse = 0.0, best_sse = 0.0;
    for (auto kind :
         {CorpusVolume::noisy_density, CorpusVolume::sphere_sdf, CorpusVolume::torus_sdf}) {
        const auto vol = corpus_volume(kind, n);
        for (int z = 0; z < n; ++z)
            for (int by = 0; by < n / 4; ++by)
                for (int bx = 0; bx < n / 4; ++bx) {
                    float v[16], f[16], s[16], b[16];
                    corpus_block(vol.data() + std::size_t(z) * n * n, n, bx, by, v);
                    std::uint8_t u8[16];
                    for (int i = 0; i < 16; ++i) {
                        u8[i] = std::uint8_t(std::lround(v[i] * 255.0f));
                        v[i] = float(u8[i]) / 255.0f;
                    }
                    bc::decode_bc4(bc::encode_bc4(v, bc::Effort::fast), f);
                    bc::decode_bc4(bc::encode_bc4(v), b);
                    bc::Block8 stb;
                    stb_compress_bc4_block(stb.data(), u8);
                    bc::decode_bc4(stb, s);
                    for (int i = 0; i < 16; ++i) {
                        const double ef = (f[i] - v[i]) * 255.0, es = (s[i] - v[i]) * 255.0,
                                     eb = (b[i] - v[i]) * 255.0;
                        fast_sse += ef * ef;
                        stb_sse += es * es;
                        best_sse += eb * eb;
                    }
                }
    }
    std::printf("BC4 squared error: fast %.6g, stb_dxt %.6g, search %.6g\n", fast_sse, stb_sse,
                best_sse);
    EXPECT_LE(fast_sse, stb_sse);
    EXPECT_GE(fast_sse, best_sse);
}

TEST(BlockEncode, Bc5AndBc3AreTheirChannelEncoders) {
    // BC5 is two BC4 blocks; BC3 is a BC4-style alpha block and a BC1 colour block. Threshold:
    // byte-identical to the single-channel encoders (one code path, nothing to drift).
    const auto image = test::photo_like_image(3, 16, 16);
    for (int by = 0; by < 4; ++by)
        for (int bx = 0; bx < 4; ++bx) {
            std::uint8_t src[64];
            image_block(image, 16, bx, by, src);
            float r[16], g[16], alpha[16];
            for (int i = 0; i < 16; ++i) {
                src[4 * i + 3] = std::uint8_t(16 * (i % 4) + 40 * bx + 3 * by);  // alpha gradient
                r[i] = float(src[4 * i]) / 255.0f;
                g[i] = float(src[4 * i + 1]) / 255.0f;
                alpha[i] = float(src[4 * i + 3]) / 255.0f;
            }
            const bc::Block16 bc5 = bc::encode_bc5(r, g), bc3 = bc::encode_bc3(src);
            const bc::Block8 br = bc::encode_bc4(r), bg = bc::encode_bc4(g),
                             ba = bc::encode_bc4(alpha), bcol = bc::encode_bc1(src);
            EXPECT_EQ(0, std::memcmp(bc5.data(), br.data(), 8));
            EXPECT_EQ(0, std::memcmp(bc5.data() + 8, bg.data(), 8));
            EXPECT_EQ(0, std::memcmp(bc3.data(), ba.data(), 8));
            EXPECT_EQ(0, std::memcmp(bc3.data() + 8, bcol.data(), 8));
        }
}

// The scalar a BC1 block decodes to at the specification's real interpolants (a GPU that
// does not round the palette to 8 bits).
void decode_bc1_scalar_real(const bc::Block8& b, float out[16]) {
    const std::uint32_t c0 = std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8,
                        c1 = std::uint32_t(b[2]) | std::uint32_t(b[3]) << 8;
    std::uint32_t idx;
    std::memcpy(&idx, b.data() + 4, 4);
    const glm::uvec3 e0 = shd::bc1_endpoint_rgb8(c0), e1 = shd::bc1_endpoint_rgb8(c1);
    for (int i = 0; i < 16; ++i) {
        const glm::vec3 p = shd::bc1_palette_real(e0, e1, (idx >> (2 * i)) & 3u, c0 > c1);
        out[i] = glm::dot(p / 255.0f, shd::BC1_SCALAR_WEIGHTS);
    }
}

TEST(BlockEncode, Bc1ScalarEndpointPrecisionIsTheCodeSpacing) {
    // A constant block is one endpoint: its error is the distance to the nearest of the 65536
    // codes' scalars. Closed form: sort every code's scalar; the nearest encoding is within
    // half the largest gap, at_most within the largest gap (the code at or below). Checked on
    // 4000 constants; the gap itself is the encoding's endpoint precision (about 16 bits).
    std::vector<float> scalars(65536);
    for (std::uint32_t c = 0; c < 65536; ++c) scalars[c] = shd::bc1_scalar_of_code(c);
    std::sort(scalars.begin(), scalars.end());
    float gap = 0.0f;
    for (std::size_t i = 1; i < scalars.size(); ++i)
        gap = std::max(gap, scalars[i] - scalars[i - 1]);
    std::printf("BC1 scalar: largest gap between code scalars %.3g (%.1f bits)\n", gap,
                -std::log2(gap));
    test::CorpusRng rng(7);
    float worst_nearest = 0.0f, worst_at_most = 0.0f;
    for (int k = 0; k < 4000; ++k) {
        float v[16], d[16], e[16];
        const float x = rng.uniform();
        std::fill(v, v + 16, x);
        bc::decode_bc1_scalar(bc::encode_bc1_scalar(v, bc::ScalarBound::nearest), d);
        bc::decode_bc1_scalar(bc::encode_bc1_scalar(v, bc::ScalarBound::at_most), e);
        for (int i = 0; i < 16; ++i) {
            worst_nearest = std::max(worst_nearest, std::abs(d[i] - x));
            worst_at_most = std::max(worst_at_most, x - e[i]);
            EXPECT_LE(e[i], x);
        }
    }
    std::printf("BC1 scalar constants: worst error nearest %.3g, at_most %.3g\n", worst_nearest,
                worst_at_most);
    // float rounding of the scalars themselves: 2 ulps of 1
    EXPECT_LE(worst_nearest, 0.5f * gap + 2.4e-7f);
    EXPECT_LE(worst_at_most, gap + 2.4e-7f);
}

TEST(BlockEncode, Bc1ScalarPrecisionOnVolumes) {
    // Precision reached on the fixed volumes (32^3 each, 2048 blocks), in units of the [0,1]
    // range. With four levels per block the error is set by the block's range, not by the
    // 16-bit endpoints: a distance field normalised over +-16 voxels changes 0.031 per voxel,
    // so a block spans ~0.1 and four levels leave ~0.015 between neighbours. Measured (nearest
    // / at_most, RMS and max): SDFs 0.0076 / 0.0209 RMS, 0.019 / 0.046 max; noisy density
    // 0.039 RMS (0.0368 for an unconstrained real-valued four-level fit of the same blocks).
    // Thresholds 10% above the measured values: the encoder is deterministic, so they catch a
    // regression of the search and nothing else.
    const int n = 32;
    for (auto kind :
         {CorpusVolume::sphere_sdf, CorpusVolume::torus_sdf, CorpusVolume::noisy_density}) {
        const auto vol = corpus_volume(kind, n);
        ErrorStats nearest, at_most;
        for (int z = 0; z < n; ++z)
            for (int by = 0; by < n / 4; ++by)
                for (int bx = 0; bx < n / 4; ++bx) {
                    float v[16], a[16], b[16];
                    corpus_block(vol.data() + std::size_t(z) * n * n, n, bx, by, v);
                    bc::decode_bc1_scalar(bc::encode_bc1_scalar(v, bc::ScalarBound::nearest), a);
                    bc::decode_bc1_scalar(bc::encode_bc1_scalar(v, bc::ScalarBound::at_most), b);
                    for (int i = 0; i < 16; ++i) {
                        nearest.add(a[i] - v[i]);
                        at_most.add(b[i] - v[i]);
                    }
                }
        const char* name = kind == CorpusVolume::sphere_sdf  ? "sphere SDF"
                           : kind == CorpusVolume::torus_sdf ? "torus SDF"
                                                             : "noisy density";
        std::printf("BC1 scalar %s: nearest RMS %.3g max %.3g; at_most RMS %.3g max %.3g\n", name,
                    nearest.rms(), nearest.max_abs, at_most.rms(), at_most.max_abs);
        if (kind == CorpusVolume::noisy_density) {
            EXPECT_LE(nearest.rms(), 0.043);
            EXPECT_LE(at_most.rms(), 0.1);
        } else {
            EXPECT_LE(nearest.rms(), 0.0084);
            EXPECT_LE(nearest.max_abs, 0.021);
            EXPECT_LE(at_most.rms(), 0.023);
            EXPECT_LE(at_most.max_abs, 0.051);
        }
    }
}

TEST(BlockEncode, Bc1ScalarAtMostNeverExceedsItsSource) {
    // The conservative bound, proved by exhaustion over 20000 blocks: random values, smooth
    // gradients (distance fields), constants, steps, values at and near 0 and 1. Threshold:
    // zero texels above their source, for the 8-bit decoder (the GPU's) and for the
    // specification's real-valued palette (a GPU that does not round the interpolants).
    test::CorpusRng rng(2024);
    std::uint64_t violations = 0, violations_real = 0;
    for (int k = 0; k < 20000; ++k) {
        float v[16];
        const int kind = k % 5;
        const float a = rng.uniform(), b = rng.uniform() * 0.05f, gx = rng.uniform() - 0.5f,
                    gy = rng.uniform() - 0.5f;
        for (int i = 0; i < 16; ++i) {
            switch (kind) {
                case 0:
                    v[i] = rng.uniform();
                    break;
                case 1:
                    v[i] = a + b * (gx * float(i % 4) + gy * float(i / 4));
                    break;  // gradient
                case 2:
                    v[i] = a;
                    break;
                case 3:
                    v[i] = (i % 4) < 2 ? a : a * 0.5f;
                    break;  // step
                default:
                    v[i] =
                        rng.uniform() < 0.5f ? rng.uniform() * 1e-4f : 1.0f - rng.uniform() * 1e-4f;
                    break;
            }
            v[i] = std::clamp(v[i], 0.0f, 1.0f);
        }
        const bc::Block8 block = bc::encode_bc1_scalar(v, bc::ScalarBound::at_most);
        float d[16], r[16];
        bc::decode_bc1_scalar(block, d);
        decode_bc1_scalar_real(block, r);
        for (int i = 0; i < 16; ++i) {
            violations += d[i] > v[i];
            violations_real += r[i] > v[i];
        }
    }
    EXPECT_EQ(violations, 0u);
    EXPECT_EQ(violations_real, 0u);
}

TEST(BlockEncode, BadInputIsClampedNeverPropagated) {
    // NaN, infinities and values outside [0,1]: the encoders clamp (NaN reads as 0), so every
    // decoded texel is finite and in [0,1]. Threshold: exact for the clamped values the
    // palette holds (0 and 1 are endpoints or the six-value palette's extremes).
    const float inf = std::numeric_limits<float>::infinity(),
                nan = std::numeric_limits<float>::quiet_NaN();
    float v[16] = {nan,  -inf, inf,   -3.0f, 7.0f, 0.0f, 1.0f,  nan,
                   0.0f, 1.0f, -0.0f, 1.0f,  nan,  2.0f, -1.0f, 0.0f};
    float d[16], s[16], g[16], g2[16];
    bc::decode_bc4(bc::encode_bc4(v), d);
    bc::decode_bc1_scalar(bc::encode_bc1_scalar(v, bc::ScalarBound::at_most), s);
    bc::decode_bc5(bc::encode_bc5(v, v), g, g2);
    for (int i = 0; i < 16; ++i) {
        const float expected = std::isnan(v[i]) ? 0.0f : std::clamp(v[i], 0.0f, 1.0f);
        EXPECT_EQ(d[i], expected) << i;
        EXPECT_EQ(g[i], expected) << i;
        EXPECT_EQ(g2[i], expected) << i;
        EXPECT_TRUE(std::isfinite(s[i]) && s[i] >= 0.0f && s[i] <= expected) << i << " " << s[i];
    }
}

}  // namespace
}  // namespace brume
