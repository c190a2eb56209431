// The froxel volume over time: the populate pass's history converges for a still camera,
// drops what a moving light leaves behind, never blends across a cut, and never keeps a
// NaN or Inf.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "brume/host_scene.h"
#include "context/volumetrics_state.h"
#include "demo/host_state.h"
#include "compare/image_compare.h"
#include "io/gpu_readback.h"
#include "reference/reference_renderer.h"
#include "support/gpu_fixture.h"

namespace brume {
namespace {

Scene lamp_fog_scene() {
    Scene s;
    s.source = "<temporal>";
    s.camera.position = {0.0f, 2.0f, 8.0f};
    s.camera.target = {0.0f, 2.0f, -10.0f};
    s.camera.fov_y_deg = 40.0f;
    s.camera.exposure_ev100 = 4.0f;
    s.sun.illuminance_lux = 0.0f;
    s.sky_luminance = glm::vec3(2.0f);
    s.ground_luminance = glm::vec3(1.0f);
    s.geometry.terrain.enabled = false;
    SdfPrimitive back;
    back.center = {0.0f, 0.0f, -30.0f};
    back.half_extents = {40.0f, 40.0f, 1.0f};
    back.radius_m = 0.0f;
    back.albedo = glm::vec3(0.2f);
    s.geometry.primitives = {back};
    s.media.height_fog.enabled = true;
    s.media.height_fog.density_per_m = 0.05f;
    s.media.height_fog.falloff_per_m = 0.05f;
    s.media.height_fog.albedo = glm::vec3(0.9f);
    MediumVolume box;
    box.center = {3.0f, 2.0f, -6.0f};
    box.half_extents = {1.5f, 1.5f, 1.5f};
    box.sigma_s = glm::vec3(0.3f);
    box.sigma_a = glm::vec3(0.05f);
    s.media.volumes = {box};
    PointLight lamp;
    lamp.position = {-3.0f, 2.0f, -6.0f};
    lamp.intensity_cd = 300.0f;
    lamp.range_m = 6.0f;
    lamp.shadows = false;
    s.lights = {lamp};
    s.quality = Quality::high;
    s.output = {128, 72, 1};
    return s;
}

class FroxelTemporal : public test::GpuTest {
public:
    io::ImageRGBA32F render(HostScene& host, std::uint32_t frame) {
        test::submit_and_wait([&](VkCommandBuffer cmd) { host.record_frame(cmd, frame, nullptr); });
        return test::read_radiance(host);
    }
};

double mean_rel_change(const io::ImageRGBA32F& a, const io::ImageRGBA32F& b) {
    double sum = 0.0;
    for (std::size_t i = 0; i < a.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c)
            sum += std::abs(a.pixels[i * 4 + c] - b.pixels[i * 4 + c]) /
                   std::max(b.pixels[i * 4 + c], 1e-3f);
    return sum / double(a.pixel_count() * 3);
}

// A still camera: each frame blends a new jittered sample at 1 - 0.9, so once the history
// has built up the change from one frame to the next is about a tenth of what it is
// between frames rendered without history (the samples' own spread): measured 0.06x at
// frame 40; 0.3x allowed.
TEST_F(FroxelTemporal, AStillCameraConverges) {
    const Scene s = lamp_fog_scene();
    HostScene host(ctx(), s, s.output.width, s.output.height);
    io::ImageRGBA32F prev;
    for (std::uint32_t f = 0; f < 40; ++f) prev = render(host, f);
    const io::ImageRGBA32F last = render(host, 40);
    const double accumulated = mean_rel_change(last, prev);
    // The spread of the samples: frames 39 and 40, each without history.
    HostScene fresh(ctx(), s, s.output.width, s.output.height);
    const io::ImageRGBA32F a = render(fresh, 39);
    fresh.reset_history();
    const io::ImageRGBA32F b = render(fresh, 40);
    const double spread = mean_rel_change(b, a);
    std::printf("frame-to-frame change at frame 40: %.2e with history, %.2e without (%.2fx)\n",
                accumulated, spread, accumulated / spread);
    EXPECT_GT(spread, 0.0) << "the jitter should move the samples";
    EXPECT_LT(accumulated, 0.3 * spread);
}

// A lamp that jumps, against a run where it always stood at its new place (same frames,
// same jitter). Right after the move, where the lamp was must be as dark as in that run:
// with the radiance's history dropped on the frame the lights change there is no trail
// (a history weight of 0.9 would keep 90% of the old glow); measured equal to 0.1%, 5%
// allowed. Twelve frames later the two runs' histories agree again: measured 0.5% mean,
// 1% allowed.
TEST_F(FroxelTemporal, AMovingLightLeavesNoTrail) {
    Scene s = lamp_fog_scene();
    const glm::vec3 moved_to(3.0f, 2.5f, -4.0f);
    HostScene host(ctx(), s, s.output.width, s.output.height);
    Scene t = s;
    t.lights[0].position = moved_to;
    HostScene always(ctx(), t, t.output.width, t.output.height);
    const io::ImageRGBA32F before = render(host, 0);
    for (std::uint32_t f = 1; f < 12; ++f) render(host, f);
    for (std::uint32_t f = 0; f < 12; ++f) render(always, f);
    std::vector<shd::GpuPointLight> lights = host.state().data.lights;
    lights[0].position_range = glm::vec4(moved_to, lights[0].position_range.w);
    host.state().volumetrics->state().froxels->set_point_lights(lights);
    const io::ImageRGBA32F moved = render(host, 12);
    const io::ImageRGBA32F want = render(always, 12);
    // The lamp's old place on screen: the brightest pixel before the move.
    std::uint32_t bx = 0, by = 0;
    for (std::uint32_t y = 0; y < before.height; ++y)
        for (std::uint32_t x = 0; x < before.width; ++x)
            if (before.at(x, y)[1] > before.at(bx, by)[1]) bx = x, by = y;
    const float old_spot = moved.at(bx, by)[1], old_spot_want = want.at(bx, by)[1];
    std::printf("old spot (%u, %u): %.3g before the move, %.3g after, %.3g without a move\n", bx,
                by, before.at(bx, by)[1], old_spot, old_spot_want);
    EXPECT_GT(before.at(bx, by)[1], 2.0f * old_spot_want) << "the lamp should light its old spot";
    EXPECT_LT(std::abs(old_spot - old_spot_want), 0.05f * old_spot_want);
    io::ImageRGBA32F a, b;
    for (std::uint32_t f = 13; f <= 24; ++f) {
        a = render(host, f);
        b = render(always, f);
    }
    const double diff = mean_rel_change(a, b);
    std::printf("12 frames after the move: mean difference %.2e\n", diff);
    EXPECT_LT(diff, 0.01);
}

// A camera that moves (sideways and forwards, 0.3 m and 2 degrees a frame past the lamp
// and the box): each frame against the reference of that frame. The history is
// reprojected with the previous camera: a trail (history left where the view no longer is)
// would make the moving camera's frames much worse than frames rendered without any history
// at the same poses. Measured mean relative error over frames 4..11: 4.87% with history,
// 4.25% without (the froxel approximations and the reference's 16-spp noise); the 15% more
// is the bilinear resampling of the reprojected history, which blurs it a little each frame,
// the height fog's share among it, which the apply pass's per-pixel closed form then no
// longer cancels exactly (it assumes the columns hold this frame's share). At most 20% more
// allowed. (Before a single frame held each volume's exact share of the froxel depth and
// the exact height fog per pixel, without history measured 4.47%, with 4.75%: 6%, 10%
// allowed; the trail this test guards against costs far more.)
TEST_F(FroxelTemporal, AMovingCameraLeavesNoTrail) {
    Scene s = lamp_fog_scene();
    s.output = {96, 54, 1};
    for (int k = 0; k < 2; ++k) {
        CameraKey key;
        key.time_s = double(k) * 12.0 / 30.0;
        key.position = glm::vec3(-1.8f + 3.6f * float(k), 2.0f, 8.0f - 1.2f * float(k));
        key.target =
            key.position + glm::vec3(std::sin(glm::radians(-12.0f + 24.0f * float(k))), 0.0f,
                                     -std::cos(glm::radians(-12.0f + 24.0f * float(k))));
        key.fov_y_deg = 40.0f;
        s.camera.path.push_back(key);
    }
    HostScene moving(ctx(), s, s.output.width, s.output.height);
    HostScene fresh(ctx(), s, s.output.width, s.output.height);
    double with_history = 0.0, without = 0.0;
    for (std::uint32_t f = 0; f < 12; ++f) {
        test::submit_and_wait([&](VkCommandBuffer cmd) { moving.record_frame(cmd, f, nullptr); });
        if (f < 4) continue;
        fresh.reset_history();
        test::submit_and_wait([&](VkCommandBuffer cmd) { fresh.record_frame(cmd, f, nullptr); });
        reference::Options o;
        o.spp = 16;
        o.frame = f;
        const reference::Result ref = reference::render(s, o);
        with_history +=
            compare::compare_images(test::read_radiance(moving), ref.radiance, {}).mean_rel_error;
        without +=
            compare::compare_images(test::read_radiance(fresh), ref.radiance, {}).mean_rel_error;
    }
    std::printf(
        "mean relative error against the reference, moving camera: with history %.4f, without "
        "%.4f\n",
        with_history / 8.0, without / 8.0);
    EXPECT_LT(with_history, 1.20 * without);
}

// A cut (the host says so): the frame after it must be exactly a first frame.
TEST_F(FroxelTemporal, ACameraCutBlendsNoHistory) {
    Scene s = lamp_fog_scene();
    HostScene host(ctx(), s, s.output.width, s.output.height);
    for (std::uint32_t f = 0; f < 8; ++f) render(host, f);
    host.reset_history();
    const io::ImageRGBA32F after_cut = render(host, 8);
    HostScene fresh(ctx(), s, s.output.width, s.output.height);
    test::submit_and_wait([&](VkCommandBuffer cmd) { fresh.record_frame(cmd, 8, nullptr); });
    const io::ImageRGBA32F want = test::read_radiance(fresh);
    EXPECT_EQ(after_cut.pixels, want.pixels);
}

// Inf and NaN light (through the library's own light list, which a host fills; the scene
// file refuses them) must not reach the history: every frame stays finite, during and
// after, and once the light is sane again the history recovers.
TEST_F(FroxelTemporal, NonFiniteInputNeverReachesTheHistory) {
    Scene s = lamp_fog_scene();
    HostScene host(ctx(), s, s.output.width, s.output.height);
    for (std::uint32_t f = 0; f < 4; ++f) render(host, f);
    std::vector<shd::GpuPointLight> lights = host.state().data.lights;
    const std::vector<shd::GpuPointLight> sane = lights;
    lights[0].intensity = glm::vec4(INFINITY, NAN, 3e38f, 0.0f);
    lights.push_back(sane[0]);
    lights[1].position_range = glm::vec4(NAN, 2.0f, -6.0f, 5.0f);
    host.state().volumetrics->state().froxels->set_point_lights(lights);
    for (std::uint32_t f = 4; f < 8; ++f) {
        const io::ImageRGBA32F img = render(host, f);
        for (float v : img.pixels) ASSERT_TRUE(std::isfinite(v)) << "frame " << f;
    }
    host.state().volumetrics->state().froxels->set_point_lights(sane);
    for (std::uint32_t f = 8; f < 12; ++f) {
        const io::ImageRGBA32F img = render(host, f);
        for (float v : img.pixels) ASSERT_TRUE(std::isfinite(v)) << "frame " << f;
    }
}

}  // namespace
}  // namespace brume
