// The detail noise on the CPU (shaders/shared/detail_noise.h, src/assets/detail_noise.h):
// exact periodicity, a seam that behaves like the interior, the value range, determinism for
// a seed, and its spectrum.
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "assets/detail_noise.h"
#include "assets/noise_config.h"
#include "shared/detail_noise.h"

namespace brume {
namespace {

using assets::NoiseConfig;
using assets::NoiseKind;

// Four channels that cover both kinds, lacunarities 2 and 3 and one to four octaves.
NoiseConfig test_config(std::uint32_t size, std::uint32_t seed) {
    NoiseConfig c;
    c.size = size;
    c.seed = seed;
    c.channels[0] = {NoiseKind::alligator, 2, 3, 2, 0.5f, 0.0f, 0.0f, 0.5f};
    c.channels[1] = {NoiseKind::alligator, 3, 2, 3, 0.6f, 0.0f, 0.0f, 1.0f};
    c.channels[2] = {NoiseKind::curly_alligator, 2, 4, 2, 0.5f, 0.75f, 0.0f, 0.5f};
    c.channels[3] = {NoiseKind::curly_alligator, 5, 1, 2, 0.5f, 1.0f, 0.1f, 0.6f};
    return c;
}

// A small deterministic generator for test positions (no std:: engine, as the noise).
struct TestHash {
    std::uint32_t state;
    std::uint32_t next() {
        return state = shd::detail_noise_hash(glm::uvec4(state, 7u, 11u, 13u)).x;
    }
};

TEST(DetailNoise, TexelLatticeIsExactlyPeriodic) {
    // Texel t and t + size are split into integer cells and identical local offsets, and the
    // cells hash modulo each octave's period: the values must be bitwise equal (tolerance 0).
    const NoiseConfig config = test_config(32, 17);
    TestHash h{5};
    int compared = 0;
    for (int i = 0; i < 300; ++i) {
        const glm::ivec3 t(h.next() % 32, h.next() % 32, h.next() % 32);
        for (glm::ivec3 shift : {glm::ivec3(32, 0, 0), glm::ivec3(0, 32, 0), glm::ivec3(0, 0, 32),
                                 glm::ivec3(64, 96, 32)}) {
            for (std::uint32_t c = 0; c < 4; ++c) {
                const float a = assets::detail_noise_texel(config, c, t);
                const float b = assets::detail_noise_texel(config, c, t + shift);
                ASSERT_EQ(a, b) << "channel " << c << " texel " << t.x << "," << t.y << "," << t.z;
                ++compared;
            }
        }
    }
    EXPECT_EQ(compared, 300 * 4 * 4);
}

TEST(DetailNoise, ContinuousFieldIsExactlyPeriodicAtDyadicPoints) {
    // p = k / 1024 times an integer frequency <= 2^7 and p + 1 times it are exact in float, so
    // the split into cell and local offset is exact and the values are bitwise equal.
    const NoiseConfig config = test_config(32, 3);
    TestHash h{9};
    for (int i = 0; i < 300; ++i) {
        const glm::vec3 p(float(h.next() % 1024) / 1024.0f, float(h.next() % 1024) / 1024.0f,
                          float(h.next() % 1024) / 1024.0f);
        for (std::uint32_t c = 0; c < 4; ++c) {
            const shd::DetailNoiseChannel ch = assets::shader_channel(config, c);
            const float a = shd::detail_noise_fbm(ch, p);
            ASSERT_EQ(a, shd::detail_noise_fbm(ch, p + glm::vec3(1.0f, 0.0f, 0.0f)));
            ASSERT_EQ(a, shd::detail_noise_fbm(ch, p + glm::vec3(0.0f, 1.0f, 0.0f)));
            ASSERT_EQ(a, shd::detail_noise_fbm(ch, p + glm::vec3(0.0f, 0.0f, 1.0f)));
            ASSERT_EQ(a, shd::detail_noise_fbm(ch, p - glm::vec3(1.0f, 1.0f, 1.0f)));
        }
    }
}

TEST(DetailNoise, CurlFieldIsPeriodicAndContinuous) {
    // Periodic: the potential hashes the wrapped lattice, so cell + period gives bitwise the
    // same curl. Continuous across cell faces: the quintic fade has zero slope at 0 and 1, so
    // the curl on a face from either side is the same sum of the face's four corners; float
    // rounding of those sums stays under 1e-5 (terms are at most 1.875 * 4 in size).
    TestHash h{21};
    for (int i = 0; i < 500; ++i) {
        const glm::ivec3 cell(h.next() % 8, h.next() % 8, h.next() % 8);
        const glm::vec3 local(float(h.next() >> 8) / 16777216.0f,
                              float(h.next() >> 8) / 16777216.0f,
                              float(h.next() >> 8) / 16777216.0f);
        const glm::vec3 a = shd::detail_noise_curl(cell, local, 8, 1234u);
        const glm::vec3 b = shd::detail_noise_curl(cell + glm::ivec3(8, -8, 16), local, 8, 1234u);
        ASSERT_EQ(a.x, b.x);
        ASSERT_EQ(a.y, b.y);
        ASSERT_EQ(a.z, b.z);
        // The face x = cell.x + 1 seen from this cell (local.x = 1) and from the next (0).
        const glm::vec3 left =
            shd::detail_noise_curl(cell, glm::vec3(1.0f, local.y, local.z), 8, 1234u);
        const glm::vec3 right = shd::detail_noise_curl(cell + glm::ivec3(1, 0, 0),
                                                       glm::vec3(0.0f, local.y, local.z), 8, 1234u);
        ASSERT_NEAR(left.x, right.x, 1e-5f);
        ASSERT_NEAR(left.y, right.y, 1e-5f);
        ASSERT_NEAR(left.z, right.z, 1e-5f);
    }
}

// Statistics of each plane pair (texel i, texel i + 1) along `axis` of an n^3 field f(texel):
// the RMS of the forward differences and the correlation of the two planes. The last pair
// takes texel n - 1 with wrap(texel 0) (the field itself: across its seam).
struct Stat {
    double seam = 0, mean = 0, sd = 0;  // the seam pair's value; the interior pairs' mean, sd
    double z() const { return std::abs(seam - mean) / sd; }
};
struct PlaneStats {
    Stat rms, correlation;
};
Stat summarise_planes(const std::vector<double>& v) {
    const std::size_t n = v.size();
    Stat s;
    s.seam = v[n - 1];
    s.mean = std::accumulate(v.begin(), v.end() - 1, 0.0) / double(n - 1);
    double var = 0;
    for (std::size_t i = 0; i + 1 < n; ++i) var += (v[i] - s.mean) * (v[i] - s.mean);
    s.sd = std::sqrt(var / double(n - 2));
    return s;
}
template <class F, class G>
PlaneStats plane_stats(const F& f, const G& wrap, int n, int axis) {
    // Per pair: sums of a, b, a^2, b^2, a b over the plane.
    std::vector<std::array<double, 5>> sums(n, {0, 0, 0, 0, 0});
    std::vector<double> line(n + 1);
    for (int a = 0; a < n; ++a) {
        for (int b = 0; b < n; ++b) {
            for (int i = 0; i <= n; ++i) {
                glm::ivec3 p = axis == 0   ? glm::ivec3(i % n, a, b)
                               : axis == 1 ? glm::ivec3(a, i % n, b)
                                           : glm::ivec3(a, b, i % n);
                line[i] = i == n ? wrap(p) : f(p);
            }
            for (int i = 0; i < n; ++i) {
                const double x = line[i], y = line[i + 1];
                sums[i][0] += x;
                sums[i][1] += y;
                sums[i][2] += x * x;
                sums[i][3] += y * y;
                sums[i][4] += x * y;
            }
        }
    }
    std::vector<double> rms(n), corr(n);
    const double m = double(n) * n;
    for (int i = 0; i < n; ++i) {
        const auto& q = sums[i];
        rms[i] = std::sqrt((q[2] + q[3] - 2 * q[4]) / m);
        const double cov = q[4] / m - q[0] / m * (q[1] / m);
        const double va = q[2] / m - q[0] / m * (q[0] / m), vb = q[3] / m - q[1] / m * (q[1] / m);
        corr[i] = cov / std::sqrt(va * vb);
    }
    return {summarise_planes(rms), summarise_planes(corr)};
}

TEST(DetailNoise, SeamGradientsMatchTheInterior) {
    // The stored bytes across the wrap (texel n - 1 to texel 0) must be statistically one more
    // interior plane pair: the RMS of their differences and their correlation each within 4
    // standard deviations of the 63 interior pairs' (4 sigma: a Gaussian sample lands outside
    // with probability 6e-5). Measured: RMS within 2.1 sd; correlation within 3.4 sd, the
    // largest on the 2-cell channel, whose planes hold few independent cells (the interior
    // pair 47-48 is as low as the seam there). 64^3 texels, so that even the roughest
    // channel (5 cells) has 13 texels per cell. The control shows the test sees a seam: the
    // same volume spliced to another seed's texel plane 0 at the wrap (its correlation lands
    // 5.6 to 52 sd away, measured).
    const NoiseConfig config = test_config(64, 5);
    const NoiseConfig other = test_config(64, 6);
    const int n = 64;
    const assets::DetailNoiseVolume v = assets::generate_detail_noise(config, {});
    double worst = 0.0, weakest_control = 1e9;
    for (std::uint32_t c = 0; c < 4; ++c) {
        auto field = [&](glm::ivec3 t) {
            return v.rgba[((std::size_t(t.z) * n + t.y) * n + t.x) * 4 + c] / 255.0;
        };
        auto spliced = [&](glm::ivec3 t) {
            return shd::detail_noise_unorm8(assets::detail_noise_texel(other, c, t)) / 255.0;
        };
        for (int axis = 0; axis < 3; ++axis) {
            const PlaneStats s = plane_stats(field, field, n, axis);
            for (const Stat* stat : {&s.rms, &s.correlation}) {
                EXPECT_LE(stat->z(), 4.0)
                    << "channel " << c << " axis " << axis << " "
                    << (stat == &s.rms ? "RMS" : "correlation") << ": seam " << stat->seam
                    << ", interior " << stat->mean << " +- " << stat->sd;
                worst = std::max(worst, stat->z());
            }
            EXPECT_GT(s.rms.mean, 0.0) << "channel " << c << " is constant";
        }
        const PlaneStats broken = plane_stats(field, spliced, n, 0);
        EXPECT_GT(broken.correlation.z(), 4.0)
            << "channel " << c << ": a spliced seam went unseen (correlation "
            << broken.correlation.seam << ", interior " << broken.correlation.mean << " +- "
            << broken.correlation.sd << ")";
        weakest_control = std::min(weakest_control, broken.correlation.z());
    }
    std::printf("seam: worst |seam - interior| %.2f sd; spliced control at least %.1f sd\n", worst,
                weakest_control);
}

TEST(DetailNoise, ValuesStayInRange) {
    // The fBm is a weighted mean of octaves that are each max - second max of weights in [0, 1)
    // times smoothstep values in [0, 1]: it lies in [0, 1) exactly, before the remap; after it,
    // in [0, 1] and every byte is the nearest of its value.
    const NoiseConfig config = test_config(32, 8);
    float lo = 1.0f, hi = 0.0f;
    for (std::uint32_t c = 0; c < 4; ++c) {
        const shd::DetailNoiseChannel ch = assets::shader_channel(config, c);
        for (int z = 0; z < 32; ++z)
            for (int y = 0; y < 32; ++y)
                for (int x = 0; x < 32; ++x) {
                    const float f = shd::detail_noise_fbm_texel(ch, {x, y, z}, 32);
                    ASSERT_GE(f, 0.0f);
                    ASSERT_LT(f, 1.0f);
                    lo = std::min(lo, f);
                    hi = std::max(hi, f);
                }
    }
    EXPECT_LT(lo, 0.05f);  // creases reach near 0 ...
    EXPECT_GT(hi, 0.4f);   // ... and cell centres well above (measured: 0.001 and 0.8)
    const assets::DetailNoiseVolume volume = assets::generate_detail_noise(config, {});
    for (std::uint32_t c = 0; c < 4; ++c) {
        for (int i = 0; i < 32 * 32 * 32; i += 37) {
            const glm::ivec3 t(i % 32, i / 32 % 32, i / 1024);
            const float v = assets::detail_noise_texel(config, c, t);
            ASSERT_EQ(volume.rgba[std::size_t(i) * 4 + c], std::lround(v * 255.0f));
        }
    }
}

TEST(DetailNoise, DefaultRemapUsesTheByteRange) {
    // The shipped remap [0, 0.5] is chosen from the measured distribution of 3-octave fBm
    // (99th percentile 0.46, maximum ~0.84): at most 2% of texels clip at 255 (measured
    // 0.2-0.7% at 64^3, the same at 128^3) and the mean sits in the lower half (measured
    // 0.30-0.32).
    NoiseConfig config = assets::load_noise_config(BRUME_SOURCE_DIR "/assets/noise/default.json");
    config.size = 64;  // the smallest that keeps the finest default octave (32 cells) legal
    const assets::DetailNoiseVolume volume = assets::generate_detail_noise(config, {});
    for (int c = 0; c < 4; ++c) {
        std::size_t clipped = 0;
        for (std::size_t i = c; i < volume.rgba.size(); i += 4) clipped += volume.rgba[i] == 255;
        EXPECT_LE(double(clipped) / (volume.rgba.size() / 4), 0.02) << "channel " << c;
        std::printf("channel %d: %.2f%% clipped, mean %.3f, min %.3f\n", c,
                    100.0 * double(clipped) / double(volume.rgba.size() / 4), volume.stats[c].mean,
                    volume.stats[c].min);
        EXPECT_GT(volume.stats[c].mean, 0.15) << "channel " << c;
        EXPECT_LT(volume.stats[c].mean, 0.5) << "channel " << c;
        // The creases reach the bottom: 3-octave fBm's measured minimum is ~0.0014 (byte 0
        // or 1 after the remap), never exactly 0 where all three octaves would need a crease.
        EXPECT_LE(volume.stats[c].min, 2.0 / 255.0) << "channel " << c;
    }
}

// The fraction of texels whose bytes agree between channel ca of a and channel cb of b, and
// the fraction that independent fields with the same two histograms would give.
std::pair<double, double> equal_fraction(const std::vector<std::uint8_t>& a, int ca,
                                         const std::vector<std::uint8_t>& b, int cb) {
    std::vector<double> ha(256, 0.0), hb(256, 0.0);
    std::size_t same = 0;
    const std::size_t texels = a.size() / 4;
    for (std::size_t i = 0; i < texels; ++i) {
        same += a[i * 4 + ca] == b[i * 4 + cb];
        ha[a[i * 4 + ca]] += 1.0 / double(texels);
        hb[b[i * 4 + cb]] += 1.0 / double(texels);
    }
    double independent = 0;
    for (int v = 0; v < 256; ++v) independent += ha[v] * hb[v];
    return {double(same) / double(texels), independent};
}

TEST(DetailNoise, DeterministicForASeed) {
    const NoiseConfig config = test_config(32, 99);
    const assets::DetailNoiseVolume a = assets::generate_detail_noise(config, {});
    std::vector<std::uint8_t> serial;
    {
        // Each texel is one task's: the thread count must not change a byte.
        tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        serial = assets::generate_detail_noise(config, {}).rgba;
    }
    ASSERT_EQ(a.rgba, serial);
    EXPECT_EQ(a.rgba, assets::generate_detail_noise(config, {}).rgba);

    // Another seed gives another field: for independent fields the fraction of texels with
    // equal bytes is sum_v p_a(v) p_b(v) from the two histograms (1-22% here: remaps that
    // clamp put many texels on byte 0); shared cells would push it far above. The allowance
    // 1.5x + 0.01 covers the sampling noise of 32^3 spatially correlated texels.
    const assets::DetailNoiseVolume b = assets::generate_detail_noise(test_config(32, 100), {});
    for (int c = 0; c < 4; ++c) {
        const auto [same, independent] = equal_fraction(a.rgba, c, b.rgba, c);
        EXPECT_LE(same, 1.5 * independent + 0.01) << "channel " << c;
        EXPECT_LT(same, 0.5) << "channel " << c;
    }
}

TEST(DetailNoise, ChannelsOfOneSeedAreIndependent) {
    // Two channels with the same parameters differ by their channel index alone; the bound is
    // that of independent fields, as above.
    NoiseConfig config = test_config(32, 4);
    config.channels[1] = config.channels[0];
    const assets::DetailNoiseVolume v = assets::generate_detail_noise(config, {});
    const auto [same, independent] = equal_fraction(v.rgba, 0, v.rgba, 1);
    EXPECT_LE(same, 1.5 * independent + 0.01);
}

TEST(DetailNoise, ProgressReportsTheWholeStage) {
    std::vector<double> fractions;
    NoiseConfig tiny = test_config(8, 1);
    for (auto& c : tiny.channels) c = {c.kind, 2, 2, 2, 0.5f, c.curl_strength, 0.0f, 1.0f};
    assets::generate_detail_noise(tiny, [&](const std::string& stage, double f) {
        EXPECT_EQ(stage, "noise");
        fractions.push_back(f);
    });
    ASSERT_GE(fractions.size(), 2u);
    EXPECT_EQ(fractions.front(), 0.0);
    EXPECT_EQ(fractions.back(), 1.0);
    EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
}

// The radially averaged power spectrum (mean removed) of the n x n slices z of one channel,
// bins of |k| in cycles per period rounded to integers, 0 .. n / 2, summed over the slices.
std::vector<double> radial_spectrum(const shd::DetailNoiseChannel& c, int n,
                                    const std::vector<int>& zs) {
    std::vector<double> power(n / 2 + 1, 0.0);
    std::vector<std::complex<double>> twiddle(n);
    for (int k = 0; k < n; ++k) twiddle[k] = std::polar(1.0, -2.0 * M_PI * k / n);
    for (int z : zs) {
        std::vector<std::complex<double>> a(n * n), b(n * n);
        double mean = 0;
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                a[y * n + x] = shd::detail_noise_fbm_texel(c, {x, y, z}, n);
                mean += a[y * n + x].real();
            }
        mean /= n * n;
        for (auto& v : a) v -= mean;
        for (int y = 0; y < n; ++y)  // DFT along x, then along y
            for (int k = 0; k < n; ++k) {
                std::complex<double> s = 0;
                for (int x = 0; x < n; ++x) s += a[y * n + x] * twiddle[(k * x) % n];
                b[y * n + k] = s;
            }
        for (int l = 0; l < n; ++l)
            for (int k = 0; k < n; ++k) {
                std::complex<double> s = 0;
                for (int y = 0; y < n; ++y) s += b[y * n + k] * twiddle[(l * y) % n];
                const int kx = k <= n / 2 ? k : k - n, ky = l <= n / 2 ? l : l - n;
                const long bin = std::lround(std::sqrt(double(kx * kx + ky * ky)));
                if (bin <= n / 2) power[bin] += std::norm(s);
            }
    }
    return power;
}

struct SpectrumSummary {
    double centroid = 0;       // power-weighted mean |k| (k >= 1)
    double fraction_near = 0;  // power in |k| in [F / 4, 2 F] over all of k >= 1
};

SpectrumSummary summarise(const std::vector<double>& p, double frequency) {
    double total = 0, weighted = 0, near = 0;
    for (std::size_t k = 1; k < p.size(); ++k) {
        total += p[k];
        weighted += double(k) * p[k];
        if (double(k) >= frequency / 4 && double(k) <= 2 * frequency) near += p[k];
    }
    return {weighted / total, near / total};
}

TEST(DetailNoise, SpectrumSitsAtEachOctaveFrequency) {
    // Each octave of F cells per period is one Alligator noise of that frequency. Its power
    // (64^2 slices, 4 of them averaged) must sit at the cell scale: at least 85% of it at
    // |k| in [F/4, 2F] (measured 0.91-0.99 here; over six seeds 0.93-0.99 with a seed-to-seed
    // sd of 0.02) and its centroid in [0.55, 1.0] F (measured 0.66-0.73 F here, 0.75-0.85 F
    // over six seeds, sd 0.05-0.1 F for one slice, halved by averaging four).
    NoiseConfig config = test_config(64, 12);
    config.channels[0] = {NoiseKind::alligator, 4, 3, 2, 0.5f, 0.0f, 0.0f, 1.0f};
    const shd::DetailNoiseChannel fbm = assets::shader_channel(config, 0);
    const std::vector<int> zs = {0, 16, 32, 48};
    std::vector<double> centroids;
    for (int o = 0; o < 3; ++o) {
        shd::DetailNoiseChannel octave = fbm;
        octave.frequency = fbm.frequency << o;
        octave.octaves = 1;
        const SpectrumSummary s = summarise(radial_spectrum(octave, 64, zs), octave.frequency);
        EXPECT_GE(s.fraction_near, 0.85) << "octave " << o << " (F = " << octave.frequency << ")";
        EXPECT_GE(s.centroid, 0.55 * octave.frequency) << "octave " << o;
        EXPECT_LE(s.centroid, 1.0 * octave.frequency) << "octave " << o;
        centroids.push_back(s.centroid);
        std::printf("octave %d (F = %d): %.3f of the power at [F/4, 2F], centroid %.3f F\n", o,
                    octave.frequency, s.fraction_near, s.centroid / octave.frequency);
    }
    // Lacunarity 2: each octave's centroid twice the last, within 25% (the ratio of two
    // estimates each within ~8%, a 3-sigma band).
    for (int o = 1; o < 3; ++o) {
        EXPECT_NEAR(centroids[o] / centroids[o - 1], 2.0, 0.5) << "octave " << o;
    }
    // The fBm of the three adds the finer octaves' power: its centroid lies between the first
    // octave's and the last's.
    const std::vector<double> p_fbm = radial_spectrum(fbm, 64, zs);
    const SpectrumSummary s_fbm = summarise(p_fbm, fbm.frequency);
    EXPECT_GT(s_fbm.centroid, centroids[0]);
    EXPECT_LT(s_fbm.centroid, centroids[2]);
}

TEST(DetailNoise, CurlWarpMovesPowerToHigherFrequencies) {
    // Curly-Alligator stretches the cells into wisps: with the same cells (seed, channel,
    // frequency) its centroid is above Alligator's (measured 1.86 F against 0.78 F at a curl
    // strength of 0.5; "above" means by 30%, which the seed-to-seed sd of 0.1-0.25 F allows).
    NoiseConfig config = test_config(64, 31);
    config.channels[0] = {NoiseKind::alligator, 4, 1, 2, 0.5f, 0.0f, 0.0f, 1.0f};
    config.channels[1] = {NoiseKind::curly_alligator, 4, 1, 2, 0.5f, 0.5f, 0.0f, 1.0f};
    shd::DetailNoiseChannel plain = assets::shader_channel(config, 0);
    shd::DetailNoiseChannel curly = assets::shader_channel(config, 1);
    curly.channel = plain.channel;
    const std::vector<int> zs = {0, 16, 32, 48};
    const double c_plain = summarise(radial_spectrum(plain, 64, zs), 4).centroid;
    const double c_curly = summarise(radial_spectrum(curly, 64, zs), 4).centroid;
    EXPECT_GT(c_curly, 1.3 * c_plain);
    std::printf("centroid: Alligator %.3f F, Curly-Alligator %.3f F\n", c_plain / 4, c_curly / 4);
}

}  // namespace
}  // namespace brume
