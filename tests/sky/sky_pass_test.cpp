// The sky pass against the same shared code on the CPU (fed the GPU's tables), and the
// physics it must show: a blue zenith at noon, a red horizon towards a setting sun, the
// sun's disk, opaque pixels left alone.
#include <cmath>

#include <gtest/gtest.h>

#include "brume/host_scene.h"
#include "context/volumetrics_state.h"
#include "demo/host_state.h"
#include "io/gpu_readback.h"
#include "scene/scene_file.h"
#include "sky/atmosphere_cpu.h"
#include "support/gpu_fixture.h"

namespace brume {
namespace {

class SkyPassTest : public test::GpuTest {
public:
    struct Frame {
        std::unique_ptr<HostScene> host;
        io::ImageRGBA32F color, depth;
    };
    Frame render(const Scene& scene, std::uint32_t w, std::uint32_t h, bool sky_pass = true,
                 HostScene::SkyScattering scattering = HostScene::SkyScattering::marched) {
        Frame f;
        f.host = std::make_unique<HostScene>(ctx(), scene, w, h);
        f.host->set_sky_pass(sky_pass);
        f.host->set_sky_scattering(scattering);
        f.host->set_froxel_fog(false);  // the sky pass alone: it then holds all the air
        test::submit_and_wait([&](VkCommandBuffer cmd) { f.host->record_frame(cmd, 0, nullptr); });
        f.color = test::read_radiance(*f.host);
        f.depth = io::read_image_rgba(ctx(), f.host->depth());
        return f;
    }
};

Scene sky_scene(const char* name) {
    Scene s = scene::load_scene_file(test::test_scene_path(name));
    s.output = {48, 27, 1};
    return s;
}

float luminance(const float* p) {
    return 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2];
}

// GPU and CPU evaluate the sky on the same tables (and, marched, the same cascades); they
// differ by float rounding, lavapipe's 8-bit filter weights (2e-3, as for the tables) and
// the half-float colour target (2^-11): 2.5e-3 relative, for both ways of lighting the sky.
void expect_sky_matches_shared_code(SkyPassTest& t, HostScene::SkyScattering scattering) {
    Scene scene = sky_scene("atmosphere_sunset.json");
    SdfPrimitive box;  // one opaque object, to check the pass leaves it alone
    box.center = {0.0f, 2.0f, -20.0f};
    box.half_extents = {2.0f, 2.0f, 2.0f};
    box.radius_m = 0.0f;
    scene.geometry.primitives = {box};
    const bool marched = scattering == HostScene::SkyScattering::marched;
    auto f = t.render(scene, 48, 27, true, scattering);
    gpu::Context& ctx = test::gpu_context();
    auto& st = f.host->state();
    auto& set = st.volumetrics->state().atmosphere_luts->current();
    const shd::GpuAtmosphereTables tables(ctx, set);
    const std::vector<float> cascades = io::read_image_channel(ctx, f.host->cascades()).pixels;
    shd::AtmosphereCpu cpu;
    tables.attach(cpu);
    cpu.cascade_texels = &cascades;
    // The constants the context recorded with: marched steps by quality, or 0 for the tables.
    const shd::SkyConstants k = st.volumetrics->state().sky;
    const std::uint32_t steps = sky_march_steps(scene.quality);
    ASSERT_EQ(std::uint32_t(k.cascade_params.z), marched ? steps : 0u);
    cpu.sky = k;
    const shd::AtmosphereParams& atm = st.volumetrics->state().atmosphere_luts->params();
    std::size_t sky = 0, opaque = 0;
    float worst = 0.0f;
    for (std::uint32_t y = 0; y < 27; ++y)
        for (std::uint32_t x = 0; x < 48; ++x) {
            const float* got = f.color.at(x, y);
            if (f.depth.at(x, y)[0] > 0.0f) {
                ++opaque;  // aerial perspective: AerialPerspectiveIsShadowedByTheScene
                continue;
            }
            ++sky;
            const glm::vec3 dir = shd::sky_view_direction(k, glm::vec2(x, y));
            const glm::vec3 p = glm::vec3(k.camera_position), l = glm::vec3(k.sun_direction),
                            e = glm::vec3(k.sun_illuminance);
            const glm::vec3 want =
                marched ? cpu.atmosphere_sky_seen_from_marched(atm, p, dir, l, e, k.sun_direction.w,
                                                               steps, true)
                        : cpu.atmosphere_sky_seen_from(atm, p, dir, l, e, k.sun_direction.w);
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::abs(got[c] - want[c]) / std::max(want[c], 1e-3f));
        }
    EXPECT_GT(sky, 48u * 27u / 2);
    EXPECT_GT(opaque, 0u);
    EXPECT_LT(worst, 2.5e-3f);
    std::printf("sky pass (%s) vs shared code: %.2e (%zu sky pixels)\n",
                marched ? "marched" : "tables", worst, sky);
}

TEST_F(SkyPassTest, MarchedSkyMatchesTheSharedCodeOnTheCpu) {
    expect_sky_matches_shared_code(*this, HostScene::SkyScattering::marched);
}

TEST_F(SkyPassTest, TabulatedSkyMatchesTheSharedCodeOnTheCpu) {
    expect_sky_matches_shared_code(*this, HostScene::SkyScattering::tables);
}

// Rayleigh scattering (~1/lambda^4) makes the zenith blue at noon; towards a sun 5 degrees
// up, the long path through the air leaves the horizon red-dominated relative to noon's.
TEST_F(SkyPassTest, BlueNoonAndRedSunset) {
    Frame noon = render(sky_scene("atmosphere_noon.json"), 48, 27);
    Frame sunset = render(sky_scene("atmosphere_sunset.json"), 48, 27);
    const float* zenith = noon.color.at(24, 0);  // the top row looks 45 degrees up
    EXPECT_GT(zenith[2], 1.3f * zenith[0]) << "noon sky not blue";
    // The row just above the horizon, in the sun's azimuth (30 degrees right of the view).
    const std::uint32_t row = 12;
    const float* near_sun = sunset.color.at(24 + 7, row);
    const float* noon_same = noon.color.at(24 + 7, row);
    EXPECT_GT(near_sun[0] / near_sun[2], 1.5f * noon_same[0] / noon_same[2]) << "sunset not red";
    // Everything is finite and non-negative, also below the horizon (the ground).
    for (const auto* f : {&noon, &sunset})
        for (float v : f->color.pixels) {
            ASSERT_TRUE(std::isfinite(v));
            ASSERT_GE(v, 0.0f);
        }
    EXPECT_LT(luminance(sunset.color.at(24, 26)), luminance(sunset.color.at(24, 0)));
}

// The sun's disk: a camera looking straight at the sun sees in its central pixel the disk,
// E T / solid angle ~ 1e9 cd/m^2. The colour is pre-exposed, so the disk holds its
// radiance rather than clamping at the half float's 65504: T, the direct
// transmittance, lies in [0.55, 1] for a sun 70 degrees up (Earth's vertical optical depth
// is at most 0.27 in blue, Rayleigh, and 1 / mu = 1.06). The aureole is dimmer and finite.
TEST_F(SkyPassTest, TheSunDiskHoldsItsRadianceFinitely) {
    Scene s = sky_scene("atmosphere_noon.json");
    s.camera.target = s.camera.position + s.sun.direction * 10.0f;
    s.camera.fov_y_deg = 1.0f;  // the disk (0.27 degrees radius) covers the middle pixels
    // Full sun's exposure ("sunny 16": EV100 15, x 2.5e-5): the disk's ~1.3e9 cd/m^2 then
    // pre-exposes to ~3.3e4, inside a half float (at EV 14 it would just clamp).
    s.camera.exposure_ev100 = 15.0f;
    Frame f = render(s, 33, 33);
    const double r = glm::radians(double(s.sun.angular_radius_deg));
    const double solid_angle = 2.0 * 3.14159265358979 * (1.0 - std::cos(r));
    for (int c = 0; c < 3; ++c) {
        const double e = double(s.sun.color[c]) * s.sun.illuminance_lux;
        const double t = f.color.at(16, 16)[c] * solid_angle / e;
        EXPECT_GT(t, 0.55) << c;
        EXPECT_LE(t, 1.0) << c;
        EXPECT_LT(f.color.at(16, 16)[c] * f.host->exposure(), 65504.0f) << "not clamped";
    }
    const float* corner = f.color.at(0, 0);  // 0.7 degrees off the centre: aureole
    for (int c = 0; c < 3; ++c) {
        EXPECT_TRUE(std::isfinite(corner[c]));
        EXPECT_LT(corner[c], 0.01f * f.color.at(16, 16)[c]);
    }
}

}  // namespace
}  // namespace brume

namespace brume {
namespace {

// A mountain (a long box) between the camera and a low sun: the air in front of it lies
// in its shadow. The pass's opaque pixels must equal surface * T + in-scatter from the
// shared code on the CPU (same tables, same cascades: 2.5e-3 as for the sky), and the
// in-scatter must be far below what the same air would scatter unshadowed: no Mie halo
// shows through the mountain.
TEST_F(SkyPassTest, AerialPerspectiveIsShadowedByTheScene) {
    Scene scene = sky_scene("atmosphere_sunset.json");
    scene.quality = Quality::high;  // cascades out to 400 m: the ridge and its shadow fit
    // Look toward the sun's azimuth so its forward Mie lobe would light the air in front,
    // at a ridge 300 m away across the view (a box turned to face the camera), 60 m tall:
    // with the sun 5 degrees up its shadow reaches 690 m back, past the camera.
    const glm::vec3 sun_flat =
        glm::normalize(glm::vec3(scene.sun.direction.x, 0.0f, scene.sun.direction.z));
    SdfPrimitive mountain;
    mountain.center = sun_flat * 300.0f;  // y = 0: the ridge rises 60 m
    mountain.half_extents = {40.0f, 60.0f, 1000.0f};
    mountain.rotation_y_deg = glm::degrees(std::atan2(sun_flat.z, sun_flat.x));
    mountain.radius_m = 0.0f;
    scene.geometry.primitives = {mountain};
    scene.camera.position = {0.0f, 20.0f, 0.0f};
    scene.camera.target = scene.camera.position + sun_flat * 100.0f + glm::vec3(0.0f, 2.0f, 0.0f);
    scene.camera.fov_y_deg = 20.0f;
    Frame bare = render(scene, 48, 27, false);  // the host's lit surfaces, no sky pass
    Frame f = render(scene, 48, 27);
    auto& st = f.host->state();
    auto& set = st.volumetrics->state().atmosphere_luts->current();
    const shd::GpuAtmosphereTables tables(ctx(), set);
    const std::vector<float> cascades = io::read_image_channel(ctx(), f.host->cascades()).pixels;
    shd::AtmosphereCpu cpu;
    tables.attach(cpu);
    cpu.cascade_texels = &cascades;
    cpu.sky = st.volumetrics->state().sky;
    cpu.sky.cascade_params.z = 0.0f;  // sky pixels from the tables (only opaque ones are checked)
    const shd::AtmosphereParams& atm = st.volumetrics->state().atmosphere_luts->params();
    std::size_t opaque = 0;
    float worst = 0.0f;
    double shadowed_sum = 0.0, unshadowed_sum = 0.0;
    for (std::uint32_t y = 0; y < 27; ++y)
        for (std::uint32_t x = 0; x < 48; ++x) {
            const float depth = f.depth.at(x, y)[0];
            if (depth <= 0.0f) continue;
            ++opaque;
            const glm::vec3 dir = shd::sky_view_direction(cpu.sky, glm::vec2(x, y));
            const float t =
                cpu.sky.camera_forward.w / depth / glm::dot(dir, glm::vec3(cpu.sky.camera_forward));
            glm::vec3 T;
            cpu.shadows = true;
            const glm::vec3 in = cpu.atmosphere_aerial_perspective(
                atm, glm::vec3(cpu.sky.camera_position), dir, t, glm::vec3(cpu.sky.sun_direction),
                glm::vec3(cpu.sky.sun_illuminance), atmosphere::SkyPass::k_aerial_steps, T);
            cpu.shadows = false;
            glm::vec3 T2;
            const glm::vec3 lit = cpu.atmosphere_aerial_perspective(
                atm, glm::vec3(cpu.sky.camera_position), dir, t, glm::vec3(cpu.sky.sun_direction),
                glm::vec3(cpu.sky.sun_illuminance), atmosphere::SkyPass::k_aerial_steps, T2);
            const float* surface = bare.color.at(x, y);
            const float* got = f.color.at(x, y);
            for (int c = 0; c < 3; ++c) {
                const float want = surface[c] * T[c] + in[c];
                worst = std::max(worst, std::abs(got[c] - want) / std::max(want, 1e-3f));
            }
            shadowed_sum += shd::br_luminance(in);
            unshadowed_sum += shd::br_luminance(lit);
        }
    ASSERT_GT(opaque, 48u * 27u / 8);
    EXPECT_LT(worst, 2.5e-3f);
    // The single scattering of the sun is shadowed all the way; what remains is the
    // unshadowed orders >= 2: measured 5% of the unshadowed in-scatter, 15% allowed.
    std::printf("aerial perspective vs shared code %.2e; shadowed / unshadowed in-scatter %.3f\n",
                worst, shadowed_sum / unshadowed_sum);
    EXPECT_LT(shadowed_sum, 0.15 * unshadowed_sum);
}

}  // namespace
}  // namespace brume

namespace brume {
namespace {

// Observers and suns the tables' parameterisations find awkward must still render: finite,
// non-negative, with both ways of lighting the sky. From 100 km (above the 60 km top) the
// rays that miss the atmosphere see black space, the planet below is lit by day; a scene
// 500 m below the planet's ground (a valley below sea level) sees the sky of the ground
// (the atmosphere's maths clamp it there), and a sun 60 degrees below the horizon without
// a moon gives a dark, finite picture.
TEST_F(SkyPassTest, AwkwardObserversAndSunsRenderFinite) {
    struct Case {
        const char* what;
        float altitude_m;
        glm::vec3 sun;
        glm::vec3 target;  // relative to the camera
    };
    const Case cases[] = {
        {"above the atmosphere, looking down",
         100000.0f,
         {0.17f, 0.94f, -0.3f},
         {0.0f, -60.0f, -100.0f}},
        {"above the atmosphere, looking up",
         100000.0f,
         {0.17f, 0.94f, -0.3f},
         {0.0f, 100.0f, -60.0f}},
        {"underground", -500.0f, {0.17f, 0.94f, -0.3f}, {0.0f, 0.0f, -100.0f}},
        {"sun far below the horizon", 0.0f, {0.3f, -0.87f, -0.4f}, {0.0f, 20.0f, -100.0f}},
    };
    for (const Case& c : cases) {
        for (auto scattering :
             {HostScene::SkyScattering::marched, HostScene::SkyScattering::tables}) {
            // The tables' own handling of observers above the atmosphere; the rest is shared.
            if (scattering == HostScene::SkyScattering::tables && c.altitude_m < 60000.0f) continue;
            Scene s = sky_scene("atmosphere_noon.json");
            s.atmosphere.origin_altitude_m = c.altitude_m;
            s.sun.direction = glm::normalize(c.sun);
            s.camera.target = s.camera.position + c.target;
            Frame f = render(s, 32, 18, true, scattering);
            double sum = 0.0;
            for (std::size_t i = 0; i < f.color.pixels.size(); ++i) {
                const float v = f.color.pixels[i];
                ASSERT_TRUE(std::isfinite(v)) << c.what;
                ASSERT_GE(v, 0.0f) << c.what;
                if (i % 4 != 3) sum += v;  // not alpha
            }
            const bool marched = scattering == HostScene::SkyScattering::marched;
            const double mean = sum / double(f.color.pixel_count() * 3);
            std::printf("%-36s %-7s mean radiance %.4g\n", c.what, marched ? "marched" : "tables",
                        mean);
            if (c.sun.y < -0.5f) {
                EXPECT_LT(mean, 1e-2) << c.what;  // no direct or first-order light at all
            }
            if (c.altitude_m < 0.0f) {
                EXPECT_GT(mean, 100.0) << c.what;  // a day sky
            }
            if (c.altitude_m > 60000.0f && c.target.y > 0.0f) {
                // Looking up from space at rays that never enter the atmosphere: black.
                EXPECT_EQ(f.color.at(16, 0)[1], 0.0f) << c.what;
            }
            if (c.altitude_m > 60000.0f && c.target.y < 0.0f) {
                // The sunlit planet and its air below.
                EXPECT_GT(luminance(f.color.at(16, 17)), 100.0f) << c.what;
            }
        }
    }
}

}  // namespace
}  // namespace brume
