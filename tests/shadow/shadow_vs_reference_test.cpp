// Sunlit fog that shadows itself and what lies behind it, through the froxel volume and the
// volumetric shadow volume, against the single-scattering reference (exact shadow rays
// through the same media). Each case is rendered twice: with the shadow volume (the
// thresholds) and without it (printed, to show what it corrects). 16 frames of a static
// camera (converged histories: the froxels' and the sweep's), PSNR, mean and 99th
// percentile relative luminance error, and the light the fog adds (GPU / reference);
// heatmaps are written to $TMPDIR/brume-shadow-vs-reference/<case>/.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "brume/host_scene.h"
#include "compare/image_compare.h"
#include "froxel/fog_light.h"
#include "io/gpu_readback.h"
#include "reference/reference_renderer.h"
#include "support/gpu_fixture.h"

namespace brume {
namespace {

struct ShadowCase {
    const char* name;
    Scene (*make)();
    double min_psnr_db;
    double max_mean_rel;
    double max_p99_rel;
    double min_light_ratio, max_light_ratio;
};

// A sunlit scene: a grey backdrop behind (a wall the fog shadows), a sun 40 degrees up from
// the side, a little sky ambient.
Scene sunlit_base() {
    Scene s;
    s.source = "<shadow case>";
    s.camera.position = {0.0f, 8.0f, 40.0f};
    s.camera.target = {0.0f, 6.0f, -10.0f};
    s.camera.fov_y_deg = 40.0f;
    s.camera.exposure_ev100 = 12.0f;
    s.sun.direction = glm::normalize(glm::vec3(-0.6f, 0.64f, 0.45f));
    s.sun.illuminance_lux = 60000.0f;
    s.sky_luminance = glm::vec3(400.0f, 500.0f, 700.0f);
    s.ground_luminance = glm::vec3(100.0f);
    s.geometry.terrain.enabled = false;
    SdfPrimitive back;
    back.center = {0.0f, 0.0f, -60.0f};
    back.half_extents = {120.0f, 120.0f, 1.0f};
    back.radius_m = 0.0f;
    back.albedo = glm::vec3(0.3f);  // lit, so that the fog's shadow on it shows
    s.geometry.primitives = {back};
    s.quality = Quality::high;
    s.output = {256, 144, 1};
    return s;
}

// A dense box of fog in the sun: without its own shadow its far side glows as brightly as
// its near side.
Scene sunlit_fog_box() {
    Scene s = sunlit_base();
    MediumVolume box;
    box.center = {0.0f, 8.0f, -5.0f};
    box.half_extents = {12.0f, 8.0f, 10.0f};
    box.rotation_y_deg = 20.0f;
    box.sigma_s = glm::vec3(0.09f);
    box.sigma_a = glm::vec3(0.01f);
    box.phase = {0.5f, -0.2f, 0.3f};
    s.media.volumes = {box};
    return s;
}

// A wide, thin slab under a sun 8 degrees up: light crosses it along tens of metres.
Scene thin_slab_low_sun() {
    Scene s = sunlit_base();
    s.sun.direction = glm::normalize(glm::vec3(-0.8f, 0.14f, 0.58f));
    s.camera.position = {0.0f, 14.0f, 45.0f};
    s.camera.target = {0.0f, 2.0f, -10.0f};
    MediumVolume slab;
    slab.center = {0.0f, 3.0f, -5.0f};
    slab.half_extents = {40.0f, 3.0f, 30.0f};
    slab.sigma_s = glm::vec3(0.06f);
    slab.sigma_a = glm::vec3(0.01f);
    s.media.volumes = {slab};
    return s;
}

// A fog box over lit ground: its shadow falls across the ground in view.
Scene fog_shadow_on_ground() {
    Scene s = sunlit_base();
    s.camera.position = {0.0f, 35.0f, 45.0f};
    s.camera.target = {0.0f, 0.0f, -5.0f};
    s.sun.direction = glm::normalize(glm::vec3(-0.5f, 0.8f, 0.3f));
    SdfPrimitive ground;
    ground.center = {0.0f, -1.0f, 0.0f};
    ground.half_extents = {150.0f, 1.0f, 150.0f};
    ground.radius_m = 0.0f;
    ground.albedo = glm::vec3(0.4f);
    s.geometry.primitives = {ground};
    MediumVolume box;
    box.center = {5.0f, 14.0f, -5.0f};
    box.half_extents = {10.0f, 4.0f, 8.0f};
    box.sigma_s = glm::vec3(0.12f);
    box.sigma_a = glm::vec3(0.03f);
    s.media.volumes = {box};
    return s;
}

// The camera inside a thin fog box that lies in the shadow of a dense one above it,
// towards the sun.
Scene camera_inside_shadowed_volume() {
    Scene s = sunlit_base();
    s.camera.position = {0.0f, 4.0f, 10.0f};
    s.camera.target = {0.0f, 4.0f, -20.0f};
    s.camera.fov_y_deg = 60.0f;
    s.sun.direction = glm::normalize(glm::vec3(0.0f, 0.9f, 0.3f));
    MediumVolume room;
    room.center = {0.0f, 5.0f, -5.0f};
    room.half_extents = {25.0f, 5.0f, 25.0f};
    room.sigma_s = glm::vec3(0.02f);
    room.sigma_a = glm::vec3(0.005f);
    MediumVolume roof;  // above the room, towards the sun
    roof.center = {0.0f, 20.0f, 0.0f};
    roof.half_extents = {14.0f, 4.0f, 14.0f};
    roof.sigma_s = glm::vec3(0.15f);
    roof.sigma_a = glm::vec3(0.05f);
    s.media.volumes = {room, roof};
    return s;
}

struct Rendered {
    compare::CompareResult compare;
    double light_ratio = 0.0;
    std::string summary;
};

Rendered render_case(gpu::Context& ctx, const Scene& scene, const reference::Result& ref,
                     bool shadow_volume, const char* name) {
    HostScene host(ctx, scene, scene.output.width, scene.output.height);
    host.set_volumetric_shadow(shadow_volume);
    for (std::uint32_t frame = 0; frame < 16; ++frame)
        test::submit_and_wait([&](VkCommandBuffer cmd) { host.record_frame(cmd, frame, nullptr); });
    const io::ImageRGBA32F gpu = test::read_radiance(host);
    compare::CompareOptions co;
    co.reference_stderr = &ref.standard_error;
    Rendered r;
    r.compare = compare::compare_images(gpu, ref.radiance, co);
    if (shadow_volume) {
        const std::filesystem::path dir =
            std::filesystem::temp_directory_path() / "brume-shadow-vs-reference" / name;
        compare::write_compare_report(dir.string(), r.compare, gpu, ref.radiance,
                                      "froxels + shadow volume", "reference");
    }
    r.summary = compare::format_compare_summary(r.compare);
    r.light_ratio = test::fog_light_ratio(ctx, scene, gpu, ref.radiance);
    return r;
}

class ShadowVsReference : public test::GpuTest, public ::testing::WithParamInterface<ShadowCase> {};

TEST_P(ShadowVsReference, MatchesTheSingleScatteringReference) {
    const ShadowCase& k = GetParam();
    const Scene scene = k.make();
    reference::Options o;
    o.mode = reference::Mode::single;
    o.spp = 32;
    const reference::Result ref = reference::render(scene, o);
    const Rendered with = render_case(ctx(), scene, ref, true, k.name);
    const Rendered without = render_case(ctx(), scene, ref, false, k.name);
    std::printf(
        "%s (reference %.1f s)\n  with the shadow volume:\n%s  light %.3f\n"
        "  without (the height fog's closed form only): PSNR %.1f dB, mean %.1f%%, "
        "light %.3f\n",
        k.name, ref.seconds, with.summary.c_str(), with.light_ratio, without.compare.psnr_db,
        100.0 * without.compare.mean_rel_error, without.light_ratio);
    EXPECT_GT(with.light_ratio, k.min_light_ratio);
    EXPECT_LT(with.light_ratio, k.max_light_ratio);
    EXPECT_GT(with.compare.psnr_db, k.min_psnr_db) << with.summary;
    EXPECT_LT(with.compare.mean_rel_error, k.max_mean_rel) << with.summary;
    EXPECT_LT(with.compare.p99_rel_error, k.max_p99_rel) << with.summary;
    EXPECT_EQ(with.compare.nonfinite_a, 0u);
    // The shadow volume must be what brings the fog to the reference.
    EXPECT_LT(with.compare.mean_rel_error, without.compare.mean_rel_error);
    EXPECT_LT(std::abs(with.light_ratio - 1.0), std::abs(without.light_ratio - 1.0));
}

// Thresholds: measured on lavapipe at 256 x 144, quality high (froxels of 8 pixels, shadow
// volume voxels of 4 m), in brackets the allowed. What is left is the froxels' filtering at
// the volumes' silhouettes (1.5 columns of 8 pixels), the shadow volume's trilinear voxels
// at the edges of each shadow (a shadow edge spreads over one voxel, 4 m), the host's PCF
// cascades against exact shadow rays on the walls, and the reference's noise (32 spp).
// Without the shadow volume every case adds 5-72% too much light.
//   sunlit fog box (24 x 16 x 20 m, sigma_t 0.1: optical depth 2 across): PSNR 39.3 dB
//     [34], mean 2.2% [4%], p99 0.16 [0.27], light 1.000 [0.97-1.05] (without: 1.084).
//   thin slab (6 m thick, 80 x 60 m) under a sun 8 degrees up: the slab's thickness is 1.5
//     voxels, so the light's path through it is resolved by two voxel centres across:
//     PSNR 33.3 dB [29], mean 4.4% [7%], p99 0.23 [0.4], light 0.992 [0.93-1.04]
//     (without: 1.254).
//   a fog box's shadow on lit ground: PSNR 37.2 dB [35], mean 2.0% [2.5%], p99 0.25 [0.35],
//     light 1.000 [0.96-1.04] (without: 1.051).
//   the camera inside a thin fog box shadowed by a dense one above: PSNR 33.3 dB [31],
//     mean 5.0% [7%], p99 0.19 [0.27], light 0.954 [0.92-1.03] (without: 1.719).
INSTANTIATE_TEST_SUITE_P(
    Shadows, ShadowVsReference,
    ::testing::Values(
        ShadowCase{"sunlit_fog_box", sunlit_fog_box, 34.0, 0.04, 0.27, 0.97, 1.05},
        ShadowCase{"thin_slab_low_sun", thin_slab_low_sun, 29.0, 0.07, 0.4, 0.93, 1.04},
        ShadowCase{"fog_shadow_on_ground", fog_shadow_on_ground, 35.0, 0.025, 0.35, 0.96, 1.04},
        ShadowCase{"camera_inside_shadowed_volume", camera_inside_shadowed_volume, 31.0, 0.07, 0.27,
                   0.92, 1.03}),
    [](const ::testing::TestParamInfo<ShadowCase>& param) {
        return std::string(param.param.name);
    });

}  // namespace
}  // namespace brume
