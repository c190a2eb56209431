// The demo host's passes: each GPU pass against its CPU reference (the same shared code
// evaluated in C++, fed the same inputs), plus closed-form scenes for the physics.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "brume/error.h"
#include "brume/host_scene.h"
#include "gpu/context_state.h"
#include "demo/host_reference.h"
#include "io/gpu_readback.h"
#include "support/gpu_fixture.h"

namespace brume {
namespace {

Scene small_scene() {
    Scene s;
    s.source = "<test>";
    s.camera.position = {-14.0f, 9.0f, 18.0f};
    s.camera.target = {0.0f, 1.0f, 0.0f};
    s.camera.fov_y_deg = 50.0f;
    s.sun.direction = glm::normalize(glm::vec3(0.5f, 0.7f, 0.3f));
    s.sun.illuminance_lux = 50000.0f;
    s.sky_luminance = {2000.0f, 3000.0f, 4000.0f};
    auto& t = s.geometry.terrain;
    t.enabled = true;
    t.resolution = 48;
    t.metres_per_texel = 1.0f;
    t.height_min_m = 0.0f;
    t.height_max_m = 3.0f;
    t.feature_size_m = 20.0f;
    t.octaves = 3;
    SdfPrimitive box;
    box.shape = SdfShape::box;
    box.center = {0.0f, 3.0f, 0.0f};
    box.half_extents = {3.0f, 3.0f, 2.0f};
    box.rotation_y_deg = 30.0f;
    box.radius_m = 0.2f;
    box.albedo = {0.7f, 0.3f, 0.2f};
    SdfPrimitive door;
    door.shape = SdfShape::sphere;
    door.op = SdfOp::subtract;
    door.center = {0.0f, 2.0f, 2.0f};
    door.radius_m = 1.5f;
    SdfPrimitive capsule;
    capsule.shape = SdfShape::capsule;
    capsule.a = {6.0f, 1.0f, -3.0f};
    capsule.b = {6.0f, 6.0f, -3.0f};
    capsule.radius_m = 0.8f;
    capsule.albedo = {0.2f, 0.5f, 0.8f};
    s.geometry.primitives = {box, door, capsule};
    PointLight light;
    light.position = {-4.0f, 2.0f, 4.0f};
    light.color = {1.0f, 0.8f, 0.6f};
    light.intensity_cd = 20000.0f;
    light.range_m = 15.0f;
    s.lights = {light};
    s.quality = Quality::low;
    return s;
}

struct Frame {
    std::unique_ptr<HostScene> host;
    io::ImageRGBA32F depth, normal, albedo, motion, color, cascades;
};

Frame render(const Scene& scene, std::uint32_t w, std::uint32_t h, std::uint32_t frames = 1) {
    auto& ctx = test::gpu_context();
    Frame f;
    f.host = std::make_unique<HostScene>(ctx, scene, w, h);
    for (std::uint32_t i = 0; i < frames; ++i)
        test::submit_and_wait([&](VkCommandBuffer cmd) { f.host->record_frame(cmd, i, nullptr); });
    f.depth = io::read_image_rgba(ctx, f.host->depth());
    f.normal = io::read_image_rgba(ctx, f.host->normal());
    f.albedo = io::read_image_rgba(ctx, f.host->albedo());
    f.motion = io::read_image_rgba(ctx, f.host->motion());
    f.color = test::read_radiance(*f.host);
    f.cascades = io::read_image_rgba(ctx, f.host->cascades());
    return f;
}

std::vector<float> channel(const io::ImageRGBA32F& img, int c) {
    std::vector<float> out(img.pixel_count());
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = img.pixels[i * 4 + c];
    return out;
}

std::vector<glm::vec4> texels(const io::ImageRGBA32F& img) {
    std::vector<glm::vec4> out(img.pixel_count());
    for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = glm::vec4(img.pixels[i * 4], img.pixels[i * 4 + 1], img.pixels[i * 4 + 2],
                           img.pixels[i * 4 + 3]);
    return out;
}

// Fraction of elements where `ok` fails.
template <class Ok>
double failing_fraction(std::size_t n, Ok&& ok) {
    std::size_t bad = 0;
    for (std::size_t i = 0; i < n; ++i) bad += ok(i) ? 0 : 1;
    return double(bad) / double(n);
}

class HostSceneTest : public test::GpuTest {};

// GPU and CPU run the same sphere tracer; they differ by float rounding (fma contraction,
// transcendental ulps). A ray that grazes a silhouette can flip between hit and miss on a
// one-ulp difference, so up to 1% of pixels may disagree; all others agree to 1e-4
// relative in depth (rounding growing over ~100 steps), to half precision in the normal
// and to 8-bit quantisation in albedo.
TEST_F(HostSceneTest, GBufferMatchesCpuReference) {
    const Scene scene = small_scene();
    Frame f = render(scene, 96, 64);
    const auto& st = f.host->state();
    const CpuGBuffer ref = reference_gbuffer(st.data, st.constants);
    const std::size_t n = ref.depth.size();
    std::size_t hits = 0;
    for (float d : ref.depth) hits += d > 0.0f;
    EXPECT_GT(hits, n / 2) << "the test camera should mostly see geometry";
    EXPECT_GT(n - hits, n / 20) << "and some sky";
    const double bad = failing_fraction(n, [&](std::size_t i) {
        const float a = f.depth.pixels[i * 4], b = ref.depth[i];
        if ((a > 0.0f) != (b > 0.0f)) return false;
        if (std::abs(a - b) > 1e-4f * b) return false;
        const glm::vec3 na(f.normal.pixels[i * 4], f.normal.pixels[i * 4 + 1],
                           f.normal.pixels[i * 4 + 2]);
        if (b > 0.0f && glm::dot(na, glm::vec3(ref.normal[i])) < 0.999f) return false;
        for (int c = 0; c < 3; ++c)
            if (std::abs(f.albedo.pixels[i * 4 + c] - ref.albedo[i][c]) > 0.6f / 255.0f)
                return false;
        return true;
    });
    EXPECT_LT(bad, 0.01);
}

TEST_F(HostSceneTest, ShadowCascadesMatchCpuReference) {
    const Scene scene = small_scene();
    Frame f = render(scene, 32, 24);
    const auto& st = f.host->state();
    const std::vector<float> ref = reference_shadow_cascades(st.data, st.constants);
    const std::vector<float> gpu = channel(f.cascades, 0);
    ASSERT_EQ(ref.size(), gpu.size());
    std::size_t occluded = 0;
    for (float h : ref) occluded += h > -1e8f;
    EXPECT_GT(occluded, ref.size() / 2);
    // As for the G-buffer: sun rays grazing an edge may flip; the rest agree to 1e-4 of the
    // scene's extent along the sun.
    const double bad = failing_fraction(ref.size(), [&](std::size_t i) {
        return std::abs(gpu[i] - ref[i]) <= 1e-4f * std::max(1.0f, std::abs(ref[i]));
    });
    EXPECT_LT(bad, 0.01);
}

// Fed the GPU's own G-buffer and cascades, the CPU lighting must reproduce the GPU's
// colour to the precision of its half-float output (2^-11 relative), except where a
// point-light shadow ray grazes an edge (at most 1% of pixels).
TEST_F(HostSceneTest, LightingMatchesCpuReference) {
    const Scene scene = small_scene();
    Frame f = render(scene, 96, 64);
    const auto& st = f.host->state();
    const auto ref = reference_lighting(st.data, st.constants, channel(f.depth, 0),
                                        texels(f.normal), texels(f.albedo), channel(f.cascades, 0));
    const double bad = failing_fraction(ref.size(), [&](std::size_t i) {
        for (int c = 0; c < 3; ++c) {
            const float a = f.color.pixels[i * 4 + c], b = ref[i][c];
            if (!std::isfinite(a) || std::abs(a - b) > 1e-3f * std::abs(b) + 1e-3f) return false;
        }
        return true;
    });
    EXPECT_LT(bad, 0.01);
}

Scene flat_ground_scene() {
    Scene s;
    s.source = "<flat>";
    s.geometry.terrain.enabled = false;
    SdfPrimitive ground;  // a slab whose top face is the plane y = 0
    ground.center = {0.0f, -1.0f, 0.0f};
    ground.half_extents = {200.0f, 1.0f, 200.0f};
    ground.radius_m = 0.0f;
    ground.albedo = {0.5f, 0.4f, 0.3f};
    s.geometry.primitives = {ground};
    s.camera.position = {0.0f, 10.0f, 0.0f};
    s.camera.target = {0.0f, 0.0f, 0.0f};  // straight down
    s.camera.fov_y_deg = 40.0f;
    s.quality = Quality::low;
    return s;
}

// Flat Lambertian ground under a sun at elevation e and a uniform sky L: every pixel sees
// L_out = albedo / pi * (E cos(90 - e) + pi L), no shadows. Depth of the centre pixel is
// near / 10 m. Tolerance: half-float colour (2^-11) and the tracer's hit epsilon (2 mm).
TEST_F(HostSceneTest, FlatGroundMatchesClosedForm) {
    Scene s = flat_ground_scene();
    s.sun.direction = glm::normalize(
        glm::vec3(0.0f, std::sin(glm::radians(35.0f)), std::cos(glm::radians(35.0f))));
    s.sun.illuminance_lux = 80000.0f;
    s.sky_luminance = glm::vec3(5000.0f);
    s.ground_luminance = glm::vec3(1000.0f);  // faces up: sees none of it
    Frame f = render(s, 32, 32);
    const glm::vec3 albedo = s.geometry.primitives[0].albedo;
    const float e_sun = 80000.0f * std::sin(glm::radians(35.0f));
    for (std::uint32_t i = 0; i < 32 * 32; ++i) {
        for (int c = 0; c < 3; ++c) {
            // The albedo went through the 8-bit G-buffer (checked there to 0.6/255).
            const float a8 = f.albedo.pixels[i * 4 + c];
            ASSERT_NEAR(a8, albedo[c], 0.6f / 255.0f);
            const float expected = a8 / float(M_PI) * (e_sun + float(M_PI) * 5000.0f);
            ASSERT_NEAR(f.color.pixels[i * 4 + c], expected, expected * 1e-3f) << i;
        }
    }
    // Centre pixels: view depth 10 m within the 2 mm hit tolerance.
    const float depth = f.depth.pixels[(16 * 32 + 16) * 4];
    EXPECT_NEAR(s.camera.near_m / depth, 10.0f, 2.1e-3f * 1.1f);
}

// A point light h metres above flat ground, no sun, no sky: the pixel under it receives
// E = I / h^2 (1 - (h/R)^4)^2, so L = albedo / pi * E.
TEST_F(HostSceneTest, PointLightMatchesInverseSquareLaw) {
    Scene s = flat_ground_scene();
    s.sun.illuminance_lux = 0.0f;
    s.sky_luminance = glm::vec3(0.0f);
    PointLight light;
    light.position = {0.0f, 2.0f, 0.0f};
    light.intensity_cd = 1000.0f;
    light.range_m = 4.0f;
    s.lights = {light};
    s.camera.position = {0.0f, 10.0f, 0.001f};
    Frame f = render(s, 33, 33);  // odd: a pixel centre sits on the axis
    const float x = 2.0f / 4.0f;
    const float window = (1.0f - x * x * x * x) * (1.0f - x * x * x * x);
    const float e = 1000.0f / 4.0f * window;
    const std::size_t centre = (16 * 33 + 16) * 4;
    for (int c = 0; c < 3; ++c) {
        const float a8 = f.albedo.pixels[centre + c];
        // The pixel's footprint is ~6 cm off-axis at most: cos and 1/r^2 change < 0.1%.
        EXPECT_NEAR(f.color.pixels[centre + c], a8 / float(M_PI) * e, a8 / float(M_PI) * e * 2e-3f);
    }
    // Beyond the range (the corner is 5.5 m from the light) nothing is lit.
    EXPECT_EQ(f.color.pixels[0], 0.0f);
}

// A box hovering over flat ground shadows the ground along -sun and nowhere else.
TEST_F(HostSceneTest, SunShadowFallsWhereTheOccluderIs) {
    Scene s = flat_ground_scene();
    s.sun.direction = glm::vec3(0.0f, 1.0f, 0.0f);  // overhead
    s.sky_luminance = glm::vec3(0.0f);
    SdfPrimitive box;
    box.center = {0.0f, 4.0f, 0.0f};
    box.half_extents = {1.0f, 0.5f, 1.0f};
    box.radius_m = 0.0f;
    s.geometry.primitives.push_back(box);
    s.camera.position = {0.0f, 20.0f, 0.001f};
    s.camera.fov_y_deg = 60.0f;
    Frame f = render(s, 64, 64);
    auto& ctx = test::gpu_context();
    const io::ImageR32F vis = io::read_image_channel(ctx, f.host->sun_visibility());
    // Overhead sun: the shadow lies exactly under the box, hidden by it from this camera;
    // the ground around and the box top (facing the sun) are lit.
    EXPECT_NEAR(vis.at(1, 1), 1.0f, 1e-3f);
    EXPECT_NEAR(vis.at(62, 62), 1.0f, 1e-3f);
    EXPECT_NEAR(vis.at(32, 32), 1.0f, 1e-3f);
    // Sun from +x at 45 degrees: the box (x in [-1, 1], y in [3.5, 4.5]) shadows the ground
    // for x in [-5.5, -2.5].
    s.sun.direction = glm::normalize(glm::vec3(1.0f, 1.0f, 0.0f));
    Frame g = render(s, 64, 64);
    const io::ImageR32F vis2 = io::read_image_channel(ctx, g.host->sun_visibility());
    // Project ground points: the camera looks straight down from 20 m with a 60-degree fov.
    const float half = 20.0f * std::tan(glm::radians(30.0f));
    const auto px = [&](float world_x) {
        return static_cast<std::uint32_t>((world_x / half * 0.5f + 0.5f) * 64.0f);
    };
    const std::uint32_t x_shadow = px(-4.0f), x_lit = px(-8.0f);
    // Looking down with up = -z, image x follows world +x.
    EXPECT_LT(vis2.at(x_shadow, 32), 0.05f);
    EXPECT_GT(vis2.at(x_lit, 32), 0.95f);
}

TEST_F(HostSceneTest, MotionVectorsFollowTheCamera) {
    Scene s = flat_ground_scene();
    // A camera sliding 1 m per frame along +x over flat ground 10 m below, looking down.
    s.camera.fps = 1.0f;
    CameraKey k0, k1;
    k0.time_s = 0.0;
    k0.position = {0.0f, 10.0f, 0.0f};
    k0.target = {0.0f, 0.0f, -0.001f};
    k0.fov_y_deg = 40.0f;
    k1 = k0;
    k1.time_s = 10.0;
    k1.position.x = 10.0f;
    k1.target.x = 10.0f;
    s.camera.path = {k0, k1};
    Frame f = render(s, 32, 32, 2);
    // 1 m at 10 m with a 40-degree fov over 32 pixels: 32 / (2 * 10 * tan 20deg) px per m.
    const float px_per_m = 32.0f / (2.0f * 10.0f * std::tan(glm::radians(20.0f)));
    const std::size_t centre = (16 * 32 + 16) * 4;
    // The ground moves opposite to the camera: -x on screen; half precision of ~4.4 px.
    EXPECT_NEAR(f.motion.pixels[centre], -px_per_m, 5e-3f);
    EXPECT_NEAR(f.motion.pixels[centre + 1], 0.0f, 5e-3f);
}

TEST_F(HostSceneTest, RefusesBadTargetsAndSizes) {
    auto& ctx = test::gpu_context();
    const Scene scene = flat_ground_scene();
    EXPECT_THROW(HostScene(ctx, scene, 0, 10), Error);
    EXPECT_THROW(HostScene(ctx, scene, 100000, 100000), Error);
    HostScene host(ctx, scene, 16, 16);
    gpu::ImageDesc d;
    d.name = "wrong size";
    d.format = VK_FORMAT_R32_SFLOAT;
    d.width = 8;
    d.height = 8;
    gpu::Image small = gpu::Image::create(ctx, d);
    test::submit_and_wait([&](VkCommandBuffer cmd) {
        HostTargets targets;
        targets.depth = &small;
        EXPECT_THROW(host.record_frame(cmd, 0, nullptr, targets), Error);
    });
}

}  // namespace
}  // namespace brume
