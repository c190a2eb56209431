// The real-time host against the ground truth on a scene without media: both use the same
// light model, so what differs is only what the GPU path approximates (PCF-filtered shadow
// cascades against exact shadow rays, 8-bit albedo and half-float normals in the
// G-buffer). This is the yardstick the volumetric passes will be measured with.
#include <cstdio>

#include <gtest/gtest.h>

#include "brume/host_scene.h"
#include "compare/image_compare.h"
#include "io/gpu_readback.h"
#include "reference/reference_renderer.h"
#include "support/gpu_fixture.h"

namespace brume {
namespace {

Scene village() {
    Scene s;
    s.source = "<village>";
    s.camera.position = {-16.0f, 8.0f, 20.0f};
    s.camera.target = {0.0f, 1.5f, 0.0f};
    s.camera.fov_y_deg = 50.0f;
    s.sun.direction = glm::normalize(glm::vec3(0.4f, 0.8f, 0.3f));
    s.sun.illuminance_lux = 60000.0f;
    s.sky_luminance = {2000.0f, 3000.0f, 4500.0f};
    s.ground_luminance = {300.0f, 280.0f, 250.0f};
    auto& t = s.geometry.terrain;
    t.resolution = 64;
    t.metres_per_texel = 1.0f;
    t.height_max_m = 2.0f;
    t.feature_size_m = 30.0f;
    t.octaves = 3;
    SdfPrimitive house;
    house.center = {0.0f, 2.5f, 0.0f};
    house.half_extents = {3.0f, 2.5f, 2.5f};
    house.rotation_y_deg = 20.0f;
    house.radius_m = 0.1f;
    house.albedo = {0.71f, 0.63f, 0.52f};
    SdfPrimitive tower;
    tower.shape = SdfShape::capsule;
    tower.a = {6.0f, 0.0f, -4.0f};
    tower.b = {6.0f, 7.0f, -4.0f};
    tower.radius_m = 1.2f;
    tower.albedo = {0.44f, 0.46f, 0.51f};
    s.geometry.primitives = {house, tower};
    PointLight lamp;
    lamp.position = {-4.0f, 2.0f, 4.0f};
    lamp.intensity_cd = 30000.0f;
    lamp.range_m = 12.0f;
    lamp.color = {1.0f, 0.8f, 0.6f};
    s.lights = {lamp};
    s.quality = Quality::medium;
    s.output = {128, 80, 1};
    return s;
}

class GpuVsReference : public test::GpuTest {};

TEST_F(GpuVsReference, HostLightingMatchesTheGroundTruthAwayFromShadowEdges) {
    const Scene scene = village();
    HostScene host(ctx(), scene, scene.output.width, scene.output.height);
    test::submit_and_wait([&](VkCommandBuffer cmd) { host.record_frame(cmd, 0, nullptr); });
    const io::ImageRGBA32F gpu = test::read_radiance(host);
    reference::Options o;
    o.spp = 1;  // no media: every estimate is exact, there is no noise
    const reference::Result ref = reference::render(scene, o);
    const compare::CompareResult c = compare::compare_images(gpu, ref.radiance, {});
    // Where the two agree on visibility they differ by the G-buffer's quantisation: 8-bit
    // albedo rounds by up to 0.5/255 (0.7% of an albedo of 0.3), half normals by ~0.05%:
    // measured p99 0.81%, 1.5% allowed. Pixels above the 5% threshold are shadow penumbrae
    // (PCF over 4x4 cascade texels against exact hard shadows) and silhouettes: measured
    // 0.24% of pixels, 1% allowed; PSNR measured 39.6 dB, 36 allowed; the mean (0.76%,
    // pulled up by single penumbra pixels up to 17x off) 2% allowed.
    const std::string summary = compare::format_compare_summary(c);
    EXPECT_LT(c.p99_rel_error, 0.015) << summary;
    EXPECT_LT(c.fraction_above_threshold, 0.01) << summary;
    EXPECT_LT(c.mean_rel_error, 0.02) << summary;
    EXPECT_GT(c.psnr_db, 36.0) << summary;
    EXPECT_EQ(c.nonfinite_a + c.nonfinite_b, 0u);
    std::printf("%s", summary.c_str());
}

}  // namespace
}  // namespace brume
