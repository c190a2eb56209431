// Known-answer scenes for the reference renderer: each has a closed form (or an
// independent numeric integral), and each tolerance says where its error comes from.
#include "reference/reference_renderer.h"

#include <atomic>
#include <cmath>

#include <gtest/gtest.h>

#include "brume/error.h"
#include "reference/media.h"
#include "scene/scene_file.h"
#include "shared/phase.h"
#include "support/gpu_fixture.h"

namespace brume::reference {
namespace {

// An empty world: no terrain, no primitives, no sun, no sky.
Scene empty_scene() {
    Scene s;
    s.source = "<test>";
    s.geometry.terrain.enabled = false;
    s.sun.illuminance_lux = 0.0f;
    s.sky_luminance = glm::vec3(0.0f);
    s.ground_luminance = glm::vec3(0.0f);
    s.camera.position = {0.0f, 0.0f, 0.0f};
    s.camera.target = {0.0f, 0.0f, -1.0f};
    s.camera.fov_y_deg = 60.0f;
    s.output = {16, 12, 1};
    return s;
}

MediumVolume box_volume(glm::vec3 center, glm::vec3 half, glm::vec3 sigma_s, glm::vec3 sigma_a) {
    MediumVolume v;
    v.shape = VolumeShape::box;
    v.center = center;
    v.half_extents = half;
    v.sigma_s = sigma_s;
    v.sigma_a = sigma_a;
    return v;
}

// A known-answer scene from tests/scenes/ (docs/scene-format.md gives each answer).
Scene known_answer(const std::string& name) {
    return scene::load_scene_file(test::test_scene_path(name));
}

Options opts(Mode mode, std::uint32_t spp) {
    Options o;
    o.mode = mode;
    o.spp = spp;
    return o;
}

// The camera inside an optically infinite homogeneous medium under a constant ambient:
// L = albedo * ambient * (1 - T) + T * background with T ~ 0, i.e. albedo * ambient. For an
// isotropic phase function the ambient seen is the mean of sky and ground. The estimator
// has no variance here (S / sigma_t is constant), so only float rounding remains (1e-5).
TEST(ReferenceKnownAnswer, InfiniteMediumUnderAmbientIsAlbedoTimesAmbient) {
    Scene s = known_answer("ka_infinite_medium.json");
    const glm::vec3 sigma_s = s.media.volumes.at(0).sigma_s,
                    sigma_a = s.media.volumes.at(0).sigma_a;
    // As shipped (sky = ground = 1000), then with a darker ground: the isotropic share of
    // the upper hemisphere is 1/2 (up to the share table's quadrature, 1e-5), so the
    // ambient seen is the mean of the two.
    for (float ground : {1000.0f, 200.0f}) {
        s.ground_luminance = glm::vec3(ground);
        const Result r = render(s, opts(Mode::single, 4));
        for (std::uint32_t i = 0; i < r.radiance.pixel_count(); ++i)
            for (int c = 0; c < 3; ++c) {
                const double albedo = double(sigma_s[c]) / double(sigma_s[c] + sigma_a[c]);
                const double expected = albedo * 0.5 * (1000.0 + ground);
                ASSERT_NEAR(r.radiance.pixels[i * 4 + c], expected, 2e-5 * expected)
                    << i << " " << c;
                ASSERT_LE(r.standard_error.pixels[i * 4 + c], 1e-3 * expected);
            }
    }
}

// A 10 m slab lit by the sun from straight above, seen from below: along a view ray with
// vertical component d_y the sun's and the view's transmittance multiply to
// exp(-sigma_t (10 - s d_y + s)), so
//   L = sigma_s p(d_y) E e^{-10 sigma_t} (1 - e^{-sigma_t (1 - d_y) 10 / d_y}) / (sigma_t (1 -
//   d_y)).
// Monte Carlo noise only: each pixel may be 5 of its standard errors off (2304 values:
// ~1e-3 chance of a false alarm with the fixed seed), and the mean relative error over
// the image, whose noise is ~50x smaller, must be within 5 of its standard errors too.
TEST(ReferenceKnownAnswer, SunlitSlabSingleScatteringMatchesClosedForm) {
    const Scene s = known_answer("ka_slab_sun.json");
    const auto& slab = s.media.volumes.at(0);
    const float ss = slab.sigma_s.x, sa = slab.sigma_a.x, g = slab.phase.g0,
                E = s.sun.illuminance_lux;
    ASSERT_EQ(s.camera.position, glm::vec3(0.0f, -1.0f, 0.0f));  // the closed form's set-up
    ASSERT_EQ(s.camera.fov_y_deg, 10.0f);
    Options o = opts(Mode::single, 64);
    const Result r = render(s, o);
    const double st = ss + sa;
    std::size_t checked = 0;
    double max_rel_stderr = 0.0, mean_rel = 0.0, var_rel = 0.0;
    for (std::uint32_t y = 0; y < r.radiance.height; ++y) {
        for (std::uint32_t x = 0; x < r.radiance.width; ++x) {
            // The pixel's ray direction, from the same camera the renderer uses.
            const double fy = std::tan(glm::radians(5.0));
            const double fx = fy * double(r.radiance.width) / r.radiance.height;
            const double ndc_x = (x + 0.5) / r.radiance.width * 2.0 - 1.0;
            const double ndc_y = (y + 0.5) / r.radiance.height * 2.0 - 1.0;
            const double dy =
                1.0 / std::sqrt(1.0 + ndc_x * ndc_x * fx * fx + ndc_y * ndc_y * fy * fy);
            const double p = shd::hg_phase(float(dy), g);
            const double k = st * (1.0 - dy);
            const double len = 10.0 / dy;
            const double integral = k > 1e-9 ? -std::expm1(-k * len) / k : len;
            const double expected = ss * p * E * std::exp(-10.0 * st) * integral;
            for (int c = 0; c < 3; ++c) {
                const double got = r.radiance.at(x, y)[c];
                const double se = r.standard_error.at(x, y)[c];
                ASSERT_NEAR(got, expected, 5.0 * se + 1e-4 * expected) << x << "," << y;
                max_rel_stderr = std::max(max_rel_stderr, se / expected);
                mean_rel += (got - expected) / expected;
                var_rel += (se / expected) * (se / expected);
                ++checked;
            }
        }
    }
    EXPECT_EQ(checked, std::size_t(r.radiance.pixel_count()) * 3);
    EXPECT_NEAR(mean_rel / checked, 0.0, 5.0 * std::sqrt(var_rel) / checked);
    // The comparison above means something only if the noise is small (64 spp: ~3%).
    EXPECT_LT(max_rel_stderr, 0.05);
}

// Pure absorbing height fog seen from 2 m: L = T * background, T = exp(-tau) with tau the
// integral of a e^{-b (2 + d_y t - h0)} to infinity. tau here is an independent numeric
// quadrature (Simpson over the 40 e-foldings that hold all but e^-40 of it; not the
// renderer's closed form); no scattering, so no noise: 1e-5 of the background.
TEST(ReferenceKnownAnswer, HeightFogTransmittanceMatchesTheIntegral) {
    const Scene s = known_answer("ka_height_fog.json");
    const auto& fog = s.media.height_fog;
    ASSERT_EQ(s.camera.position, glm::vec3(0.0f, 2.0f, 0.0f));
    ASSERT_EQ(s.camera.fov_y_deg, 90.0f);
    const Result r = render(s, opts(Mode::single, 2));
    const double a = fog.density_per_m, b = fog.falloff_per_m, h0 = fog.base_height_m;
    const double w = r.radiance.width, h = r.radiance.height;
    for (std::uint32_t y = 0; y < r.radiance.height; ++y) {
        for (std::uint32_t x = 0; x < r.radiance.width; x += 7) {
            // The pixel's ray: tan(45 deg) = 1; Vulkan NDC y points down the screen.
            const double ndc_x = (x + 0.5) / w * 2.0 - 1.0, ndc_y = (y + 0.5) / h * 2.0 - 1.0;
            const glm::dvec3 d = glm::normalize(glm::dvec3(ndc_x * w / h, -ndc_y, -1.0));
            double T = 0.0;
            if (d.y > 1e-9) {
                const int n = 200000;  // even
                const double t_max = 40.0 / (b * d.y);
                const double step = t_max / n;
                double tau = 0.0;
                for (int i = 0; i <= n; ++i) {
                    const double wt = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
                    tau += wt * a * std::exp(-b * (2.0 + d.y * (i * step) - h0));
                }
                T = std::exp(-tau * step / 3.0);
            }
            EXPECT_NEAR(r.radiance.at(x, y)[0], 1000.0 * T, 1e-5 * 1000.0) << x << "," << y;
        }
    }
}

// The furnace: a non-absorbing medium (albedo 1) bathed in a uniform environment of
// radiance L is in equilibrium: every path escapes with throughput 1, so the radiance is
// L everywhere, in any number of bounces: exact up to float accumulation (1e-5). So it is
// with absorption if the medium emits L_e = L (Kirchhoff); there each path's emission
// varies with a skewed distribution (per-pixel standard errors from 64 samples are not
// trustworthy), so the mean over all pixels must be within 5 of its standard errors.
TEST(ReferenceKnownAnswer, FurnaceMultipleScatteringIsUniform) {
    for (bool emissive : {false, true}) {
        SCOPED_TRACE(emissive ? "absorbing and emitting" : "scattering only");
        Scene s = known_answer("ka_furnace.json");
        MediumVolume& v = s.media.volumes.at(0);
        if (emissive) {
            v.sigma_a = glm::vec3(0.05f);
            v.emission = glm::vec3(500.0f);
        }
        s.output = {8, 6, 1};
        for (Mode mode : {Mode::single, Mode::multiple}) {
            const Result r = render(s, opts(mode, 64));
            EXPECT_EQ(r.truncated_paths, 0u);
            const bool noisy = emissive && mode == Mode::multiple;
            double sum = 0.0, var = 0.0;
            const std::size_t n = r.radiance.pixel_count() * 3;
            for (std::uint32_t i = 0; i < r.radiance.pixel_count(); ++i)
                for (int c = 0; c < 3; ++c) {
                    const double value = r.radiance.pixels[i * 4 + c];
                    const double se = r.standard_error.pixels[i * 4 + c];
                    if (!noisy) {
                        ASSERT_NEAR(value, 500.0, 5e-3) << i;
                    }
                    sum += value;
                    var += se * se;
                }
            if (noisy) {
                EXPECT_NEAR(sum / n, 500.0, 5.0 * std::sqrt(var) / n + 5e-3);
            }
        }
    }
}

// Multiple mode's free flights, by delta tracking and by inverting the optical depth, must
// find the same transmittance as the closed form (single mode) through absorbing volumes
// and fog: each multiple-mode pixel is a mean of n escapes (0 or 1), a binomial with
// standard deviation sqrt(T (1 - T) / n) from the exact T; 144 values at 5 of those leave a
// 1e-4 chance of a false alarm per free-flight kind (and the seed is fixed).
TEST(ReferenceKnownAnswer, FreeFlightsMatchExactTransmittance) {
    Scene s = empty_scene();
    s.sky_luminance = glm::vec3(1000.0f);
    s.ground_luminance = glm::vec3(1000.0f);
    s.media.volumes.push_back(
        box_volume({0, 0, -6}, {3, 3, 2}, glm::vec3(0.0f), glm::vec3(0.15f, 0.3f, 0.05f)));
    MediumVolume sphere = box_volume({}, {}, glm::vec3(0.0f), glm::vec3(0.2f));
    sphere.shape = VolumeShape::sphere;
    sphere.center = {1.0f, 0.5f, -8.0f};
    sphere.radius_m = 2.0f;
    s.media.volumes.push_back(sphere);
    s.media.height_fog.enabled = true;
    s.media.height_fog.density_per_m = 0.01f;
    s.media.height_fog.falloff_per_m = 0.3f;
    s.media.height_fog.base_height_m = -1.0f;
    s.media.height_fog.albedo = glm::vec3(0.0f);
    s.camera.target = {0.0f, 0.3f, -1.0f};
    s.output = {8, 6, 1};
    constexpr std::uint32_t n = 1024;
    const Result exact = render(s, opts(Mode::single, 1));
    for (FreeFlight f : {FreeFlight::tracking, FreeFlight::analytic}) {
        Options o = opts(Mode::multiple, n);
        o.free_flight = f;
        const Result tracked = render(s, o);
        for (std::uint32_t i = 0; i < exact.radiance.pixel_count(); ++i)
            for (int c = 0; c < 3; ++c) {
                const double T = exact.radiance.pixels[i * 4 + c] / 1000.0;
                const double sigma = 1000.0 * std::sqrt(T * (1.0 - T) / n);
                ASSERT_NEAR(tracked.radiance.pixels[i * 4 + c], 1000.0 * T, 5.0 * sigma + 1e-3)
                    << i << " " << c << (f == FreeFlight::tracking ? " tracking" : " analytic");
            }
    }
}

// Surfaces: flat ground under the sun and the ambient, as in the host's closed-form test,
// and the same for a point light. No media: deterministic, so 1e-4 relative (the
// reference's normal is exact to float; the hit point to its 0.5 mm epsilon).
TEST(ReferenceKnownAnswer, LitGroundMatchesClosedForm) {
    Scene s = empty_scene();
    SdfPrimitive ground;
    ground.center = {0.0f, -1.0f, 0.0f};
    ground.half_extents = {200.0f, 1.0f, 200.0f};
    ground.radius_m = 0.0f;
    ground.albedo = {0.52f, 0.41f, 0.33f};
    s.geometry.primitives = {ground};
    const float elevation = glm::radians(35.0f);
    s.sun.direction = {0.0f, std::sin(elevation), std::cos(elevation)};
    s.sun.illuminance_lux = 80000.0f;
    s.sky_luminance = glm::vec3(5000.0f);
    s.ground_luminance = glm::vec3(1000.0f);
    s.camera.position = {0.0f, 10.0f, 0.0f};
    s.camera.target = {0.0f, 0.0f, 0.0f};
    s.camera.fov_y_deg = 40.0f;
    const Result r = render(s, opts(Mode::single, 1));
    for (std::uint32_t i = 0; i < r.radiance.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double expected =
                ground.albedo[c] / M_PI * (80000.0 * std::sin(elevation) + M_PI * 5000.0);
            ASSERT_NEAR(r.radiance.pixels[i * 4 + c], expected, 1e-4 * expected) << i;
        }
}

TEST(Reference, IsDeterministicAndStopsWhenCancelled) {
    Scene s = empty_scene();
    s.sky_luminance = glm::vec3(100.0f);
    s.sun.illuminance_lux = 1000.0f;
    s.media.volumes.push_back(
        box_volume({0, 0, -5}, glm::vec3(3.0f), glm::vec3(0.2f), glm::vec3(0.05f)));
    Options o = opts(Mode::multiple, 3);
    const Result a = render(s, o);
    const Result b = render(s, o);
    EXPECT_EQ(a.radiance.pixels, b.radiance.pixels);
    o.seed = 2;
    EXPECT_NE(render(s, o).radiance.pixels, a.radiance.pixels);

    std::atomic<bool> cancel{false};
    o.spp = 1000;
    o.cancel = &cancel;
    int calls = 0;
    o.on_progress = [&](const Progress& p) {
        ++calls;
        EXPECT_GE(p.fraction, 0.0);
        EXPECT_LE(p.fraction, 1.0);
        if (p.samples_done >= 2) cancel = true;
    };
    const Result c = render(s, o);
    EXPECT_TRUE(c.cancelled);
    EXPECT_GE(c.spp_done, 2u);
    EXPECT_LT(c.spp_done, 1000u);
    EXPECT_GT(calls, 0);
    for (float v : c.radiance.pixels) ASSERT_TRUE(std::isfinite(v));
}

TEST(Reference, RefusesWhatItCannotRender) {
    Scene s = empty_scene();
    MediumVolume v;
    v.shape = static_cast<VolumeShape>(7);
    s.media.volumes.push_back(v);
    try {
        check_supported(s);
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("not supported"), std::string::npos);
    }
    // render() refuses it too, as it builds the media (the CLI relies on that alone).
    Options tiny;
    tiny.spp = 1;
    tiny.width = tiny.height = 2;
    try {
        render(s, tiny);
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("not supported"), std::string::npos);
    }
    Scene ok = empty_scene();
    Options o;
    o.spp = 0;
    EXPECT_THROW(render(ok, o), Error);
}

// The ambient share table: for any phase the shares of the upper and lower hemisphere add
// to 1 by symmetry, isotropic is 1/2, and a strongly forward lobe looking up sees the sky.
TEST(ReferenceMedia, UpperHemisphereShare) {
    Phase iso;
    for (double dy : {-1.0, -0.3, 0.0, 0.5, 1.0})
        EXPECT_NEAR(upper_hemisphere_share(iso, dy), 0.5, 1e-5);
    Phase rayleigh{Phase::Kind::rayleigh, {}};
    for (double dy : {-0.6, 0.0, 0.9})  // symmetric under cos -> -cos, so like isotropic
        EXPECT_NEAR(upper_hemisphere_share(rayleigh, dy), 0.5, 1e-5);
    Phase forward;
    forward.hg.g0 = 0.9f;
    for (double dy : {-0.8, 0.2, 0.7})
        EXPECT_NEAR(upper_hemisphere_share(forward, dy) + upper_hemisphere_share(forward, -dy), 1.0,
                    1e-5);
    EXPECT_GT(upper_hemisphere_share(forward, 1.0), 0.95);
    EXPECT_LT(upper_hemisphere_share(forward, -1.0), 0.05);
}

// Optical depth inversion round-trips through every medium kind, including rays into fog
// that never thins (infinite optical depth).
TEST(ReferenceMedia, OpticalDepthInversionRoundTrips) {
    Scene s = empty_scene();
    s.media.volumes.push_back(box_volume({0, 0, -5}, {1, 2, 3}, glm::vec3(0.3f), glm::vec3(0.1f)));
    s.media.height_fog.enabled = true;
    s.media.height_fog.density_per_m = 0.02f;
    s.media.height_fog.falloff_per_m = 0.1f;
    const MediaSet m = MediaSet::from_scene(s);
    for (double dy : {-0.5, 0.0, 0.3}) {
        const Ray ray{{0.0, 1.0, 0.0}, glm::normalize(glm::dvec3(0.1, dy, -1.0))};
        for (double tau : {1e-4, 0.1, 1.0, 5.0}) {
            const double t = m.invert_optical_depth(ray, 0.0, k_inf, 0, tau);
            if (!std::isfinite(t)) continue;  // an upward ray may hold less than tau
            EXPECT_NEAR(m.optical_depth(ray, 0.0, t, 0), tau, 1e-9 * std::max(1.0, tau));
        }
    }
}

}  // namespace
}  // namespace brume::reference

namespace brume::reference {
namespace {

Scene earth_scene(float sun_elevation_deg, float altitude_m) {
    Scene s;
    s.source = "<earth>";
    s.geometry.terrain.enabled = false;
    s.sky_luminance = glm::vec3(0.0f);
    s.ground_luminance = glm::vec3(0.0f);
    s.atmosphere.enabled = true;
    s.atmosphere.origin_altitude_m = altitude_m;
    const float e = glm::radians(sun_elevation_deg);
    s.sun.direction = {0.0f, std::sin(e), -std::cos(e)};
    s.sun.illuminance_lux = 100000.0f;
    s.sun.color = glm::vec3(1.0f);
    s.camera.position = {0.0f, 2.0f, 0.0f};
    s.camera.target = {0.0f, 2.0f, -10.0f};
    s.camera.fov_y_deg = 90.0f;
    s.output = {8, 6, 1};
    return s;
}

// A vertical ray is radial, so its altitude is its length: the optical depth from the
// ground to space has the closed form sum over layers of sigma_t H (1 - e^{-(top - bottom)/H})
// plus the ozone tent's area (its half width). The quadrature must match to 1e-9.
TEST(ReferenceAtmosphere, ZenithOpticalDepthMatchesTheColumnsInClosedForm) {
    const Scene s = earth_scene(45.0f, 0.0f);
    const MediaSet m = MediaSet::from_scene(s);
    const AtmosphereDesc& a = s.atmosphere;
    const double thickness = a.top_radius_m - a.bottom_radius_m;
    const Ray up{{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}};
    for (int c = 0; c < 3; ++c) {
        const double h_r = a.rayleigh_scale_height_m, h_m = a.mie_scale_height_m;
        const double rayleigh =
            double(a.rayleigh_scattering[c]) * h_r * -std::expm1(-thickness / h_r);
        const double mie = double(a.mie_extinction[c]) * h_m * -std::expm1(-thickness / h_m);
        const double ozone = double(a.ozone_absorption[c]) * a.ozone_half_width_m;
        const double expected = rayleigh + mie + ozone;
        EXPECT_NEAR(m.optical_depth(up, 0.0, k_inf, c), expected, 1e-9 * expected) << c;
    }
}

// Awkward observers and suns render finite images: the sun below the horizon (twilight),
// an observer above the atmosphere, one underground (who sees nothing lit: black).
TEST(ReferenceAtmosphere, AwkwardObserversAndSunsStayFinite) {
    struct Case {
        float sun, altitude;
        bool black;
    };
    for (const Case& k :
         {Case{-2.0f, 0.0f, false}, Case{30.0f, 200000.0f, false}, Case{30.0f, -500.0f, true}}) {
        SCOPED_TRACE(k.altitude);
        const Result r = render(earth_scene(k.sun, k.altitude), opts(Mode::single, 2));
        double sum = 0.0;
        for (float v : r.radiance.pixels) {
            ASSERT_TRUE(std::isfinite(v));
            ASSERT_GE(v, 0.0f);
            sum += v;
        }
        if (k.black) {
            EXPECT_EQ(sum, 8.0 * 6.0);  // alpha only
        } else {
            EXPECT_GT(sum, 8.0 * 6.0);
        }
    }
}

}  // namespace
}  // namespace brume::reference
