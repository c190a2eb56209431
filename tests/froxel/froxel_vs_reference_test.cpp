// Fog scenes through the froxel volume against the single-scattering reference (the same
// light model, exact: distances by inverting the closed-form optical depth, every light
// evaluated at each sample). What the froxel path approximates: media and light sampled
// per froxel (a 2.2-degree, logarithmically sliced grid here) and filtered, point lights
// and the sun not dimmed by the fog *volumes* on their way (the volumetric shadow volume's
// job; the height fog's own attenuation is exact), the ambient's phase-weighted hemisphere
// share in closed form, monochrome extinction. Each scene: 16 frames of a static camera
// (converged history), PSNR and relative luminance error with stated thresholds; heatmaps
// are written to $TMPDIR/brume-froxel-vs-reference/<case>/ for inspection.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "brume/host_scene.h"
#include "compare/image_compare.h"
#include "io/gpu_readback.h"
#include "reference/reference_renderer.h"
#include "froxel/fog_light.h"
#include "support/gpu_fixture.h"

namespace brume {
namespace {

struct FogCase {
    const char* name;
    Scene (*make)();
    double min_psnr_db;
    double max_mean_rel;
    double max_p99_rel;
    // Light the fog adds to the image (the sum of luminance over the fog-free backdrop's),
    // GPU over reference: the froxels' blur moves light across edges but must not create or
    // lose it.
    double min_light_ratio, max_light_ratio;
};

Scene base_scene() {
    Scene s;
    s.source = "<fog case>";
    s.camera.position = {0.0f, 2.0f, 8.0f};
    s.camera.target = {0.0f, 2.0f, -10.0f};
    s.camera.fov_y_deg = 30.0f;
    s.camera.exposure_ev100 = 4.0f;
    s.sun.illuminance_lux = 0.0f;
    s.sky_luminance = glm::vec3(2.0f, 2.5f, 3.0f);
    s.ground_luminance = glm::vec3(1.0f);
    s.geometry.terrain.enabled = false;
    SdfPrimitive back;  // a dark backdrop so every pixel has a depth
    back.center = {0.0f, 0.0f, -30.0f};
    back.half_extents = {40.0f, 40.0f, 1.0f};
    back.radius_m = 0.0f;
    back.albedo = glm::vec3(0.2f);
    s.geometry.primitives = {back};
    s.quality = Quality::high;
    s.output = {192, 108, 1};
    return s;
}

// A point light inside a box of fog, seen from outside.
Scene point_light_in_fog() {
    Scene s = base_scene();
    MediumVolume box;
    box.center = {0.0f, 2.0f, -6.0f};
    box.half_extents = {4.0f, 3.0f, 4.0f};
    box.sigma_s = glm::vec3(0.08f);
    box.sigma_a = glm::vec3(0.02f);
    box.phase = {0.4f, 0.0f, 0.0f};
    s.media.volumes = {box};
    PointLight lamp;
    lamp.position = {0.5f, 2.0f, -6.0f};
    lamp.intensity_cd = 400.0f;
    lamp.range_m = 10.0f;
    lamp.color = {1.0f, 0.8f, 0.6f};
    lamp.shadows = false;
    s.lights = {lamp};
    return s;
}

// An emissive sphere of glowing fog.
Scene emissive_sphere() {
    Scene s = base_scene();
    MediumVolume ball;
    ball.shape = VolumeShape::sphere;
    ball.center = {0.0f, 2.0f, -8.0f};
    ball.radius_m = 3.0f;
    ball.sigma_s = glm::vec3(0.05f);
    ball.sigma_a = glm::vec3(0.25f);
    ball.emission = {40.0f, 20.0f, 8.0f};
    s.media.volumes = {ball};
    return s;
}

// The camera inside a fog box, a second box beyond, lit by the ambient.
Scene camera_inside_volume() {
    Scene s = base_scene();
    MediumVolume room;
    room.center = {0.0f, 2.0f, 4.0f};
    room.half_extents = {6.0f, 4.0f, 8.0f};
    room.sigma_s = glm::vec3(0.04f);
    room.sigma_a = glm::vec3(0.01f);
    MediumVolume far_box;
    far_box.center = {-3.0f, 2.0f, -15.0f};
    far_box.half_extents = {3.0f, 3.0f, 3.0f};
    far_box.rotation_y_deg = 35.0f;
    far_box.sigma_s = glm::vec3(0.3f);
    far_box.sigma_a = glm::vec3(0.05f);
    far_box.phase = {0.6f, 0.0f, 0.0f};
    s.media.volumes = {room, far_box};
    s.sky_luminance = glm::vec3(20.0f, 25.0f, 30.0f);
    s.ground_luminance = glm::vec3(5.0f);
    return s;
}

// A box turned about all three axes with soft edges (1.5 m falloff) and twice its
// coefficients, glowing a little, lit by the ambient.
Scene rotated_soft_box() {
    Scene s = base_scene();
    MediumVolume box;
    box.center = {0.0f, 2.0f, -8.0f};
    box.half_extents = {3.0f, 2.0f, 2.5f};
    box.rotation_x_deg = 25.0f;
    box.rotation_y_deg = 40.0f;
    box.rotation_z_deg = -15.0f;
    box.density = 2.0f;
    box.falloff_m = 1.5f;
    box.sigma_s = glm::vec3(0.15f);
    box.sigma_a = glm::vec3(0.05f);
    box.emission = {20.0f, 30.0f, 40.0f};
    s.media.volumes = {box};
    s.sky_luminance = glm::vec3(10.0f, 12.0f, 15.0f);
    return s;
}

// A sunlit valley: height fog between two ridges, the sun low behind one of them, so that
// its shadow crosses the fog (the cascades), the ambient above.
Scene sunlit_valley() {
    Scene s = base_scene();
    s.camera.position = {0.0f, 6.0f, 30.0f};
    s.camera.target = {0.0f, 3.0f, -20.0f};
    s.camera.fov_y_deg = 40.0f;
    s.camera.exposure_ev100 = 12.0f;
    s.sun.direction = glm::normalize(glm::vec3(-0.8f, 0.35f, -0.3f));
    s.sun.illuminance_lux = 60000.0f;
    s.sky_luminance = glm::vec3(1500.0f, 2000.0f, 3000.0f);
    s.ground_luminance = glm::vec3(300.0f);
    SdfPrimitive floor;
    floor.center = {0.0f, -1.0f, 0.0f};
    floor.half_extents = {200.0f, 1.0f, 200.0f};
    floor.radius_m = 0.0f;
    SdfPrimitive ridge;  // on the sun's side: its shadow falls across the valley
    ridge.center = {-25.0f, 6.0f, -10.0f};
    ridge.half_extents = {4.0f, 12.0f, 60.0f};
    ridge.radius_m = 1.0f;
    SdfPrimitive far_ridge;
    far_ridge.center = {20.0f, 8.0f, -30.0f};
    far_ridge.half_extents = {6.0f, 10.0f, 60.0f};
    far_ridge.radius_m = 1.0f;
    // Black surfaces: the fog is measured, not the sun on the ground, which the reference
    // dims through the fog and the host does not (its surfaces see no media).
    for (SdfPrimitive* p : {&floor, &ridge, &far_ridge}) p->albedo = glm::vec3(0.0f);
    s.geometry.primitives = {floor, ridge, far_ridge};
    s.media.height_fog.enabled = true;
    s.media.height_fog.density_per_m = 0.02f;
    s.media.height_fog.falloff_per_m = 0.15f;
    s.media.height_fog.albedo = glm::vec3(0.9f);
    s.media.height_fog.phase = {0.6f, -0.3f, 0.25f};
    return s;
}

class FroxelVsReference : public test::GpuTest, public ::testing::WithParamInterface<FogCase> {};
class FroxelVsReferenceBruteForce : public test::GpuTest {};

TEST_P(FroxelVsReference, MatchesTheSingleScatteringReference) {
    const FogCase& k = GetParam();
    const Scene scene = k.make();
    HostScene host(ctx(), scene, scene.output.width, scene.output.height);
    for (std::uint32_t frame = 0; frame < 16; ++frame)
        test::submit_and_wait([&](VkCommandBuffer cmd) { host.record_frame(cmd, frame, nullptr); });
    const io::ImageRGBA32F gpu = test::read_radiance(host);
    reference::Options o;
    o.mode = reference::Mode::single;
    o.spp = 64;
    const reference::Result ref = reference::render(scene, o);
    compare::CompareOptions co;
    co.reference_stderr = &ref.standard_error;
    const compare::CompareResult c = compare::compare_images(gpu, ref.radiance, co);
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / "brume-froxel-vs-reference" / k.name;
    compare::write_compare_report(dir.string(), c, gpu, ref.radiance, "froxel volume", "reference");
    const std::string summary = compare::format_compare_summary(c);
    std::printf("%s (reference %.1f s):\n%s", k.name, ref.seconds, summary.c_str());
    const double ratio = test::fog_light_ratio(ctx(), scene, gpu, ref.radiance);
    std::printf("  light added by the fog, GPU / reference: %.3f\n", ratio);
    EXPECT_GT(ratio, k.min_light_ratio);
    EXPECT_LT(ratio, k.max_light_ratio);
    EXPECT_GT(c.psnr_db, k.min_psnr_db) << summary;
    EXPECT_LT(c.mean_rel_error, k.max_mean_rel) << summary;
    EXPECT_LT(c.p99_rel_error, k.max_p99_rel) << summary;
    EXPECT_EQ(c.nonfinite_a, 0u);
}

// Thresholds: measured on lavapipe (in brackets the allowed), with why each case differs.
//   point light in a fog box: the reference dims the lamp's light on its way through the
//     box (optical depth 0.2-0.4) where the froxel path leaves volumes' shadows to the
//     volumetric shadow volume: the same light model marched per pixel without a grid
//     (the brute-force march, 512 steps) is itself 10.8% off in the mean (PSNR 30.4 dB).
//     The froxels: 1.20x the light [1.05-1.4], PSNR 27.8 dB [27], mean relative error
//     16.5% [21%], p99 0.59 [0.8]. (Before each volume entered a froxel as its exact share
//     of the froxel's depth, the point samples' history measured 12.4%, allowed 16%; the
//     bound keeps that 1.3x margin over the measurement.)
//   emissive sphere: a sharp-edged glow; the froxels (2.2 degrees, B-spline across them)
//     spread it over ~12 pixels of the dark backdrop around it, where relative errors are
//     huge, but conserve it: light 1.012 [0.95-1.08], PSNR 18.6 dB [17], mean 68% [80%],
//     p99 12 [15]; inside, 2% off.
//   camera inside a fog box, a denser box beyond: light 0.997 [0.95-1.06], PSNR 40.6 dB
//     [36], mean 1.6% [3.5%], p99 0.15 [0.25].
//   sunlit valley (height fog, the sun's shadow of a ridge across it): the cascades' PCF
//     against exact shadow rays at the shadow's edges, the ambient's closed-form hemisphere
//     share: light 0.996 [0.88-1.05], PSNR 34.2 dB [31], mean 5.8% [8%], p99 0.19 [0.27].
//   a box turned about x, y and z with a 1.5 m falloff and a density of 2 (the reference
//     integrates its ramped density numerically): light 0.993 [0.95-1.05], PSNR 31.9 dB
//     [29], mean 4.2% [6%], p99 0.57 [0.8] (at its edges).
INSTANTIATE_TEST_SUITE_P(
    Fog, FroxelVsReference,
    ::testing::Values(FogCase{"point_light_in_fog", point_light_in_fog, 27.0, 0.21, 0.8, 1.05, 1.4},
                      FogCase{"emissive_sphere", emissive_sphere, 17.0, 0.8, 15.0, 0.95, 1.08},
                      FogCase{"camera_inside_volume", camera_inside_volume, 36.0, 0.035, 0.25, 0.95,
                              1.06},
                      FogCase{"sunlit_valley", sunlit_valley, 31.0, 0.08, 0.27, 0.88, 1.05},
                      FogCase{"rotated_soft_box", rotated_soft_box, 29.0, 0.06, 0.8, 0.95, 1.05}),
    [](const ::testing::TestParamInfo<FogCase>& param) { return std::string(param.param.name); });

// The brute-force per-pixel march (the benchmarks' yardstick) on the same scene as the
// camera-inside case: no grid, no filter, 256 steps; it must be at least as close to the
// reference as the froxel volume (measured PSNR 51.4 dB, mean 0.56%, each step holding the
// volumes' exact share of it, against the froxels' 40.6 dB, 1.6%): 38 dB and 2.5% allowed,
// the froxels' own bounds.
TEST_F(FroxelVsReferenceBruteForce, TheBruteForceMarchMatchesTheReference) {
    const Scene scene = camera_inside_volume();
    HostScene host(ctx(), scene, scene.output.width, scene.output.height);
    host.set_fog_brute_force(256);
    test::submit_and_wait([&](VkCommandBuffer cmd) { host.record_frame(cmd, 0, nullptr); });
    const io::ImageRGBA32F gpu = test::read_radiance(host);
    reference::Options o;
    o.spp = 64;
    const reference::Result ref = reference::render(scene, o);
    compare::CompareOptions co;
    co.reference_stderr = &ref.standard_error;
    const compare::CompareResult c = compare::compare_images(gpu, ref.radiance, co);
    const std::string summary = compare::format_compare_summary(c);
    std::printf("brute-force march:\n%s", summary.c_str());
    EXPECT_GT(c.psnr_db, 38.0) << summary;
    EXPECT_LT(c.mean_rel_error, 0.025) << summary;
}

// Switching between the march and the froxel volume re-declares the frame's passes; later
// frames of either (with and without history) record and stay finite.
TEST_F(FroxelVsReferenceBruteForce, SwitchingBetweenTheMarchAndTheVolumeKeepsRecording) {
    Scene scene = camera_inside_volume();
    scene.output = {48, 27, 1};
    HostScene host(ctx(), scene, scene.output.width, scene.output.height);
    const std::uint32_t steps[] = {64, 64, 0, 0, 64, 0};
    for (std::uint32_t frame = 0; frame < 6; ++frame) {
        host.set_fog_brute_force(steps[frame]);
        test::submit_and_wait([&](VkCommandBuffer cmd) { host.record_frame(cmd, frame, nullptr); });
        for (float v : test::read_radiance(host).pixels)
            ASSERT_TRUE(std::isfinite(v)) << "frame " << frame;
    }
}

}  // namespace
}  // namespace brume
