// The sky pass against the ground truth: the reference path-traces the same atmosphere
// (Rayleigh, Mie and ozone layers over the planet, every order of scattering, the sun's
// disk shadowed by the planet) where the GPU uses the transmittance table, single
// scattering marched per pixel and Hillaire's multiple-scattering transfer for the orders
// >= 2. What differs is Hillaire's approximation (isotropic orders >= 2, the same light at
// neighbouring points: 8-10% low in blue at the ground against the true sum of orders,
// pinned in tests/sky) and the reference's Monte Carlo noise, measured by its standard
// error. Small images (16 x 9, 90 degrees: each pixel ~5.6 degrees of sky) keep the
// path tracer to a few seconds per scene.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "brume/host_scene.h"
#include "compare/image_compare.h"
#include "io/gpu_readback.h"
#include "reference/reference_renderer.h"
#include "scene/scene_file.h"
#include "support/gpu_fixture.h"

namespace brume {
namespace {

constexpr std::uint32_t k_width = 16, k_height = 9, k_spp = 96;

double luminance(const float* p) {
    return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
}

struct SkyCase {
    const char* scene;
    double max_channel_error;  // |mean GPU / mean reference - 1| per channel
    double min_psnr_db;        // of the tonemapped images
    double max_mean_rel;       // mean relative luminance error per pixel
    // The marched sky's red channel must be at least twice closer to the reference than
    // the 3D tables' (their azimuth mean is far off towards a sun near the horizon).
    bool march_beats_tables = false;
};

// What one case measured, for its assertions and the printed table.
struct SkyMeasurement {
    glm::dvec3 channel_ratio{1.0};         // mean GPU / mean reference, per channel
    glm::dvec3 channel_noise{0.0};         // standard error of that ratio from the reference
    glm::dvec3 tables_channel_ratio{1.0};  // the same for the sky from the 3D tables
    compare::CompareResult compare;
};

class SkyVsReferenceTables : public test::GpuTest {
protected:
    io::ImageRGBA32F render_gpu(const Scene& scene, HostScene::SkyScattering scattering) {
        HostScene host(ctx(), scene, k_width, k_height);
        host.set_sky_scattering(scattering);
        // The sky pass alone, holding all the air: at 16 x 9 pixels a froxel column would
        // span 45 degrees (tests/froxel compares the froxel volume's air).
        host.set_froxel_fog(false);
        test::submit_and_wait([&](VkCommandBuffer cmd) { host.record_frame(cmd, 0, nullptr); });
        return test::read_radiance(host);
    }

    SkyMeasurement measure(const char* name) {
        Scene scene = scene::load_scene_file(test::test_scene_path(name));
        scene.output = {k_width, k_height, 1};
        const io::ImageRGBA32F marched = render_gpu(scene, HostScene::SkyScattering::marched);
        const io::ImageRGBA32F tables = render_gpu(scene, HostScene::SkyScattering::tables);
        reference::Options o;
        o.mode = reference::Mode::multiple;
        o.spp = k_spp;
        const reference::Result ref = reference::render(scene, o);
        SkyMeasurement m;
        for (int c = 0; c < 3; ++c) {
            double g = 0.0, t = 0.0, r = 0.0, var = 0.0;
            for (std::size_t i = 0; i < ref.radiance.pixel_count(); ++i) {
                g += marched.pixels[i * 4 + c];
                t += tables.pixels[i * 4 + c];
                r += ref.radiance.pixels[i * 4 + c];
                var += double(ref.standard_error.pixels[i * 4 + c]) *
                       ref.standard_error.pixels[i * 4 + c];
            }
            m.channel_ratio[c] = g / r;
            m.tables_channel_ratio[c] = t / r;
            m.channel_noise[c] = std::sqrt(var) / r;  // the pixels' errors are independent
        }
        compare::CompareOptions co;
        co.reference_stderr = &ref.standard_error;
        m.compare = compare::compare_images(marched, ref.radiance, co);
        std::printf(
            "%-30s GPU/ref R %.3f G %.3f B %.3f (noise %.3f)  tables R %.3f G %.3f B %.3f  "
            "PSNR %.1f dB  mean rel %.3f  reference %.1f s\n",
            name, m.channel_ratio.r, m.channel_ratio.g, m.channel_ratio.b,
            std::max({m.channel_noise.r, m.channel_noise.g, m.channel_noise.b}),
            m.tables_channel_ratio.r, m.tables_channel_ratio.g, m.tables_channel_ratio.b,
            m.compare.psnr_db, m.compare.mean_rel_error, ref.seconds);
        // Row profile: the horizon is where the sky's approximations show first.
        for (std::uint32_t y = 0; y < k_height; ++y) {
            double g = 0.0, r = 0.0;
            for (std::uint32_t x = 0; x < k_width; ++x) {
                g += luminance(marched.at(x, y));
                r += luminance(ref.radiance.at(x, y));
            }
            std::printf("  row %u: GPU/ref %.3f\n", y, g / r);
        }
        return m;
    }
};

class SkyVsReference : public SkyVsReferenceTables,
                       public ::testing::WithParamInterface<SkyCase> {};

TEST_P(SkyVsReference, MatchesThePathTracedAtmosphere) {
    const SkyCase& k = GetParam();
    const SkyMeasurement m = measure(k.scene);
    for (int c = 0; c < 3; ++c)
        EXPECT_LT(std::abs(m.channel_ratio[c] - 1.0),
                  k.max_channel_error + 4.0 * m.channel_noise[c])
            << "channel " << c;
    EXPECT_GT(m.compare.psnr_db, k.min_psnr_db) << compare::format_compare_summary(m.compare);
    EXPECT_LT(m.compare.mean_rel_error, k.max_mean_rel)
        << compare::format_compare_summary(m.compare);
    EXPECT_EQ(m.compare.nonfinite_a, 0u);
    if (k.march_beats_tables) {
        EXPECT_GT(std::abs(m.tables_channel_ratio.r - 1.0),
                  2.0 * std::abs(m.channel_ratio.r - 1.0));
    }
}

// Thresholds from the measured values (lavapipe, 96 spp; in brackets) with a margin for
// the reference's noise, which the channel test adds on top (4 standard errors):
//   noon: little multiple scattering, every approximation small: channels 0.9% [3%],
//     PSNR 41.8 dB [38], mean relative error 1.7% [3%], the noise's share of it.
//   sunset (sun 5 degrees up): the orders >= 2 matter more and Hillaire's are low in blue:
//     6.3% [9%], 34.9 dB [32], 4.1% [6%].
//   twilight (sun 2 degrees below): only air above ~4 km is lit; the reference's noise
//     dominates (15% per pixel, 3.7% on the channel means): 9.2% [12%], 25.8 dB [23],
//     12.8% [18%]. The 3D tables' sky is far off here (red 0.69 of the reference where
//     the marched sky has 0.96): the reason the sky is marched.
//   observer at 10 km: 2.4% [5%], 34.1 dB [31], 4.7% [7%].
//   hazy (10x Mie): strongly forward-scattering multiple scattering, which Hillaire's
//     isotropic orders >= 2 underestimate most at the horizon (17% in the horizon row):
//     7.7% [11%], 34.4 dB [31], 4.8% [7%].
INSTANTIATE_TEST_SUITE_P(
    Atmospheres, SkyVsReference,
    ::testing::Values(SkyCase{"atmosphere_noon.json", 0.03, 38.0, 0.03},
                      SkyCase{"atmosphere_sunset.json", 0.09, 32.0, 0.06},
                      SkyCase{"atmosphere_twilight.json", 0.12, 23.0, 0.18, true},
                      SkyCase{"atmosphere_high_observer.json", 0.05, 31.0, 0.07},
                      SkyCase{"atmosphere_hazy.json", 0.11, 31.0, 0.07}),
    [](const ::testing::TestParamInfo<SkyCase>& param) {
        std::string n = param.param.scene;
        n = n.substr(11, n.size() - 11 - 5);  // "atmosphere_" ... ".json"
        return n;
    });

}  // namespace
}  // namespace brume
