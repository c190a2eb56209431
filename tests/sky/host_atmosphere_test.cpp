// The host's lighting under an atmosphere: the sun through the air to each surface and the
// sky's ambient, against the same shared code on the CPU (fed the GPU's G-buffer, cascades
// and tables), and the reddening of a low sun.
#include <cmath>

#include <gtest/gtest.h>

#include "brume/host_scene.h"
#include "context/volumetrics_state.h"
#include "demo/host_state.h"
#include "io/gpu_readback.h"
#include "scene/scene_file.h"
#include "sky/atmosphere_cpu.h"
#include "support/gpu_fixture.h"

namespace brume::shd {

struct HostAtmosphereCpu {
    HostFrameConstants frame{};
    AtmosphereParams atmosphere_params{};
    const HostSceneData* data = nullptr;
    const std::vector<float>* cascade_texels = nullptr;
    const io::ImageRGBA32F* transmittance_table = nullptr;
    const io::ImageRGBA32F* irradiance_table = nullptr;

    float br_terrain_texel(ivec2 t) const {
        return data->terrain.heights_m[std::size_t(t.y) * data->terrain.width + std::size_t(t.x)];
    }
    GpuPrimitive br_primitive(uint i) const { return data->primitives[i]; }
    GpuPointLight br_point_light(uint i) const { return data->lights[i]; }
    float br_cascade_texel(ivec3 t) const {
        const auto res = std::size_t(frame.cascade_params.x);
        return (
            *cascade_texels)[(std::size_t(t.z) * res + std::size_t(t.y)) * res + std::size_t(t.x)];
    }
    vec3 br_transmittance_lut(vec2 uv) const {
        return AtmosphereCpu::bilinear(*transmittance_table, uv);
    }
    vec3 br_sky_irradiance_lut(vec2 uv) const {
        return AtmosphereCpu::bilinear(*irradiance_table, uv);
    }
    AtmosphereParams br_atmosphere() const { return atmosphere_params; }
    // The scenes here hold no media: nothing shadows the light but the cascades.
    float br_volumetric_shadow(vec3) const { return 1.0f; }

#define BR_HOST_ATMOSPHERE
#include "shared/scene_sdf_body.h"
#include "shared/host_camera_body.h"
#include "shared/atmosphere_lut_body.h"
#include "shared/host_lighting_body.h"
#undef BR_HOST_ATMOSPHERE
};

}  // namespace brume::shd

namespace brume {
namespace {

Scene lit_ground(const char* name) {
    Scene s = scene::load_scene_file(test::test_scene_path(name));
    s.output = {48, 27, 1};
    s.quality = Quality::low;
    SdfPrimitive ground;
    ground.center = {0.0f, -1.0f, 0.0f};
    ground.half_extents = {400.0f, 1.0f, 400.0f};
    ground.radius_m = 0.0f;
    ground.albedo = {0.5f, 0.5f, 0.5f};
    SdfPrimitive block;
    block.center = {4.0f, 2.0f, -15.0f};
    block.half_extents = {2.0f, 2.0f, 2.0f};
    block.radius_m = 0.0f;
    block.albedo = {0.6f, 0.6f, 0.6f};
    s.geometry.primitives = {ground, block};
    s.camera.target = {0.0f, 0.0f, -10.0f};
    return s;
}

class HostAtmosphereTest : public test::GpuTest {
public:
    io::ImageRGBA32F render(const Scene& scene, std::unique_ptr<HostScene>& host) {
        host = std::make_unique<HostScene>(ctx(), scene, scene.output.width, scene.output.height);
        host->set_sky_pass(false);  // the lighting's own output
        host->set_froxel_fog(false);
        test::submit_and_wait([&](VkCommandBuffer cmd) { host->record_frame(cmd, 0, nullptr); });
        return test::read_radiance(*host);
    }
};

// A moonlit night: the sun 20 degrees below the horizon, the moon 30 degrees up (0.25 lux
// at the top of the atmosphere), which the cascades then follow.
Scene moonlit_ground() {
    Scene s = lit_ground("atmosphere_noon.json");
    s.sun.direction = glm::normalize(glm::vec3(0.3f, -0.36f, -0.9f));
    s.moon.enabled = true;
    s.moon.direction = glm::normalize(glm::vec3(-0.5f, 0.577f, -0.75f));
    // A night's exposure (moonlit landscapes are taken at EV100 -3 to -1): the colour is
    // pre-exposed, and at noon's EV 14 the moonlit ground (~0.02 cd/m^2) would sink into
    // the half float's subnormals, as it would be black on screen.
    s.camera.exposure_ev100 = -2.0f;
    return s;
}

// GPU and CPU run shade_surface with the atmosphere on the same inputs; the differences are
// float rounding, lavapipe's 8-bit filter weights and the half-float output: 2.5e-3.
void expect_lighting_matches_shared_code(HostAtmosphereTest& t, const Scene& scene) {
    gpu::Context& ctx = test::gpu_context();
    std::unique_ptr<HostScene> host;
    const io::ImageRGBA32F gpu = t.render(scene, host);
    auto& st = host->state();
    auto& luts = st.volumetrics->state().atmosphere_luts->current();
    const io::ImageRGBA32F depth = io::read_image_rgba(ctx, host->depth());
    const io::ImageRGBA32F normal = io::read_image_rgba(ctx, host->normal());
    const io::ImageRGBA32F albedo = io::read_image_rgba(ctx, host->albedo());
    const std::vector<float> cascades = io::read_image_channel(ctx, host->cascades()).pixels;
    const io::ImageRGBA32F transmittance = io::read_image_rgba(ctx, luts.transmittance);
    const io::ImageRGBA32F irradiance = io::read_image_rgba(ctx, luts.sky_irradiance);
    shd::HostAtmosphereCpu cpu;
    cpu.frame = st.constants;
    cpu.atmosphere_params = st.volumetrics->state().atmosphere_luts->params();
    cpu.data = &st.data;
    cpu.cascade_texels = &cascades;
    cpu.transmittance_table = &transmittance;
    cpu.irradiance_table = &irradiance;
    std::size_t opaque = 0;
    float worst = 0.0f;
    for (std::uint32_t y = 0; y < gpu.height; ++y)
        for (std::uint32_t x = 0; x < gpu.width; ++x) {
            const float d = depth.at(x, y)[0];
            if (d <= 0.0f) continue;
            ++opaque;
            glm::vec3 origin, dir;
            cpu.camera_ray(glm::vec2(x, y), origin, dir);
            const float view_depth = cpu.frame.camera_position.w / d;
            const glm::vec3 p =
                origin + dir * (view_depth / glm::dot(dir, glm::vec3(cpu.frame.camera_forward)));
            const glm::vec3 n(normal.at(x, y)[0], normal.at(x, y)[1], normal.at(x, y)[2]);
            const glm::vec3 a(albedo.at(x, y)[0], albedo.at(x, y)[1], albedo.at(x, y)[2]);
            const glm::vec3 want = cpu.shade_surface(p, n, a, view_depth);
            // Relative to the value, floored at 1e-3 of the brightest channel of the scene's
            // key light reaching the ground (by night the moon's ~0.02 cd/m^2).
            const float floor = 1e-3f * std::max(want[1], 1e-6f);
            for (int c = 0; c < 3; ++c)
                worst =
                    std::max(worst, std::abs(gpu.at(x, y)[c] - want[c]) / std::max(want[c], floor));
        }
    EXPECT_GT(opaque, gpu.pixel_count() / 3);
    EXPECT_LT(worst, 2.5e-3f);
    std::printf("host lighting under the atmosphere vs shared code: %.2e\n", worst);
}

TEST_F(HostAtmosphereTest, LightingMatchesTheSharedCode) {
    expect_lighting_matches_shared_code(*this, lit_ground("atmosphere_sunset.json"));
}

TEST_F(HostAtmosphereTest, MoonlightMatchesTheSharedCode) {
    expect_lighting_matches_shared_code(*this, moonlit_ground());
}

// By night the cascades follow the moon: the block casts a moon shadow on the ground (the
// sun's visibility AOV then reports the moon's), and the open ground is lit by the moon
// through the air, albedo / pi * E T cos(theta), plus the moonlit sky's ambient: measured
// 1.18x the direct term in green; 1.0x - 1.4x allowed (the sky's share at the ground is
// 10-30% for a body 30 degrees up, the same as for the sun).
TEST_F(HostAtmosphereTest, TheMoonLightsAndShadowsTheNight) {
    const Scene scene = moonlit_ground();
    std::unique_ptr<HostScene> host;
    const io::ImageRGBA32F color = render(scene, host);
    ASSERT_GT(host->state().constants.cascade_light.w, 0.5f);
    const io::ImageR32F vis = io::read_image_channel(ctx(), host->sun_visibility());
    const io::ImageRGBA32F depth = io::read_image_rgba(ctx(), host->depth());
    const io::ImageRGBA32F normal = io::read_image_rgba(ctx(), host->normal());
    std::size_t ground = 0, shadowed = 0;
    for (std::uint32_t y = 0; y < color.height; ++y)
        for (std::uint32_t x = 0; x < color.width; ++x) {
            if (depth.at(x, y)[0] <= 0.0f || normal.at(x, y)[1] < 0.99f) continue;
            ++ground;
            if (vis.at(x, y) < 0.5f) ++shadowed;
        }
    EXPECT_GT(shadowed, 0u) << "no moon shadow";
    EXPECT_LT(shadowed, ground / 4) << "the moon should light most of the ground";
    // The ground just below the camera, far from the block's shadow.
    const float* g = color.at(24, 26);
    ASSERT_GT(vis.at(24, 26), 0.99f);
    const shd::AtmosphereParams& atm = host->state().volumetrics->state().atmosphere_luts->params();
    const io::ImageRGBA32F transmittance = io::read_image_rgba(
        ctx(), host->state().volumetrics->state().atmosphere_luts->current().transmittance);
    shd::AtmosphereCpu cpu;
    cpu.transmittance_table = &transmittance;
    const glm::vec3 m = glm::normalize(scene.moon.direction);
    const glm::vec3 T = cpu.atmosphere_transmittance_to_sun(atm, atm.radii.x + 2.0f, m.y);
    const float direct = 0.5f / shd::BR_PI * scene.moon.illuminance_lux * T.g * m.y;
    std::printf("moonlit ground %.4g cd/m^2 (green), direct moon term %.4g: ratio %.3f\n", g[1],
                direct, g[1] / direct);
    EXPECT_GT(g[1], 1.0f * direct);
    EXPECT_LT(g[1], 1.4f * direct);
}

// A sun 5 degrees up crosses ~11 air masses and grazes the ground (cos 85 deg): the ground
// is far dimmer than at noon (measured 25x in green; 4x required) and, lit mostly by the
// sky then, bluer (B/R 1.10 against 0.92 at noon).
TEST_F(HostAtmosphereTest, ALowSunDimsTheGroundAndLeavesItToTheSky) {
    std::unique_ptr<HostScene> a, b;
    const io::ImageRGBA32F noon = render(lit_ground("atmosphere_noon.json"), a);
    const io::ImageRGBA32F sunset = render(lit_ground("atmosphere_sunset.json"), b);
    const float* n = noon.at(24, 26);  // the ground just below the camera
    const float* s = sunset.at(24, 26);
    std::printf("ground at noon %.0f %.0f %.0f, at sunset %.0f %.0f %.0f\n", n[0], n[1], n[2], s[0],
                s[1], s[2]);
    EXPECT_LT(s[1], 0.25f * n[1]);
    EXPECT_GT(s[2] / s[0], n[2] / n[0]);
    for (const auto* img : {&noon, &sunset})
        for (float v : img->pixels) ASSERT_TRUE(std::isfinite(v));
}

}  // namespace
}  // namespace brume
