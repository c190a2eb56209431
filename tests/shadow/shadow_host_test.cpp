// Fog that shadows the ground: the demo host lights its surfaces through the volumetric
// shadow volume (VolumetricsContext::record_volumetric_shadow), so a fog box under the sun
// darkens the ground beneath it by its transmittance, and the height fog dims the sun by its
// closed form. Measured on the host's sun-visibility AOV (the cascades' visibility times the
// media's transmittance) against the exact transmittance along the light.
#include <cmath>
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include "brume/host_scene.h"
#include "context/volumetrics_state.h"
#include "demo/host_reference.h"
#include "io/gpu_readback.h"
#include "reference/media.h"
#include "support/gpu_fixture.h"

namespace brume {

namespace {

// Flat ground seen straight down from 250 m; a fog box 20 to 30 m up under a high sun; a
// thin height fog.
Scene ground_shadow_scene() {
    Scene s;
    s.source = "<ground shadow>";
    s.geometry.terrain.enabled = false;
    SdfPrimitive ground;
    ground.center = {0.0f, -1.0f, 0.0f};
    ground.half_extents = {400.0f, 1.0f, 400.0f};
    ground.radius_m = 0.0f;
    ground.albedo = {0.5f, 0.5f, 0.5f};
    s.geometry.primitives = {ground};
    s.camera.position = {0.0f, 250.0f, 0.001f};
    s.camera.target = {0.0f, 0.0f, 0.0f};
    s.camera.fov_y_deg = 40.0f;
    s.sun.direction = glm::normalize(glm::vec3(0.3f, 0.8f, 0.2f));
    s.sky_luminance = glm::vec3(0.0f);
    MediumVolume box;
    box.center = {0.0f, 25.0f, 0.0f};
    box.half_extents = {30.0f, 5.0f, 25.0f};
    box.rotation_y_deg = 30.0f;
    box.sigma_s = glm::vec3(0.03f);
    s.media.volumes = {box};
    s.media.height_fog.enabled = true;
    s.media.height_fog.density_per_m = 0.001f;
    s.media.height_fog.falloff_per_m = 0.01f;
    s.quality = Quality::low;
    return s;
}

}  // namespace

class ShadowHostTest : public test::GpuTest {};

// After 8 frames the sweep's box faces are integrated to sigma_t x step / (8 x samples) each
// (see shadow_volume_test.cpp): at quality low, 1 sample per 4 m step (128 voxels over
// 512 m), 2 x 0.03 x 4 m / 8 = 0.03 in tau. Away from the shadow's edges (where the trilinear fetch
// blends lit and shadowed voxels: pixels whose exact tau changes by more than 0.01 within a voxel
// across the light, diagonals included, are left out) the AOV must match exp(-exact tau) within
// that, plus its half float (2^-11). And the shadow must be there: the darkest ground lies under
// the box.
TEST_F(ShadowHostTest, FogVolumeShadowsTheGround) {
    const Scene scene = ground_shadow_scene();
    const reference::MediaSet media = reference::MediaSet::from_scene(scene);
    HostScene host(ctx(), scene, 64, 64);
    for (std::uint32_t i = 0; i < 8; ++i)
        test::submit_and_wait([&](VkCommandBuffer cmd) { host.record_frame(cmd, i, nullptr); });
    const io::ImageR32F vis = io::read_image_channel(ctx(), host.sun_visibility());
    const io::ImageRGBA32F depth = io::read_image_rgba(ctx(), host.depth());
    shd::HostCpuEvaluator e;
    e.frame = host.state().constants;
    const glm::dvec3 l(scene.sun.direction);
    // Across the light: two unit vectors perpendicular to it.
    const glm::dvec3 a = glm::normalize(glm::cross(l, glm::dvec3(0.0, 1.0, 0.0)));
    const glm::dvec3 b = glm::cross(l, a);
    const shd::ShadowVolumeConstants& sv =
        host.state().volumetrics->state().shadow_volume->constants();
    const double voxel = sv.axis_u.w;
    const double strata = 8.0 * double(sv.size.w);
    auto tau_at = [&](const glm::dvec3& p) {
        return media.optical_depth({p, l}, 0.0, std::numeric_limits<double>::infinity(), 1);
    };
    const double bound = 2.0 * 0.03 * voxel / strata;
    double worst = 0.0, darkest_tau = 0.0;
    std::size_t compared = 0, shadowed = 0;
    for (std::uint32_t y = 0; y < 64; ++y)
        for (std::uint32_t x = 0; x < 64; ++x) {
            const float d = depth.at(x, y)[0];
            ASSERT_GT(d, 0.0f);
            glm::vec3 o, dir;
            e.camera_ray(glm::vec2(x, y), o, dir);
            const float view_depth = e.frame.camera_position.w / d;
            const glm::dvec3 p = glm::dvec3(
                o + dir * (view_depth / glm::dot(dir, glm::vec3(e.frame.camera_forward))));
            const double tau = tau_at(p);
            bool edge = false;
            for (const glm::dvec3& off : {a, -a, b, -b, a + b, a - b, b - a, -a - b})
                edge = edge || std::abs(tau_at(p + off * voxel) - tau) > 0.01;
            if (edge) continue;
            const double want = std::exp(-tau);
            worst =
                std::max(worst, std::abs(double(vis.at(x, y)) - want) / (bound * want + 4.9e-4));
            ++compared;
            if (tau > 0.2) {
                ++shadowed;
                darkest_tau = std::max(darkest_tau, tau);
            }
        }
    EXPECT_GT(compared, 2000u);
    EXPECT_GT(shadowed, 100u) << "the box must shadow part of the view";
    EXPECT_GT(darkest_tau, 0.25);  // through the 10 m thick box at 0.03 /m, and more
    EXPECT_LT(worst, 1.0);
}

// With the volumetric shadow off only the height fog's closed form dims the sun: the same
// ground is lit by exp(-height fog tau) everywhere, the box's shadow gone.
TEST_F(ShadowHostTest, WithoutTheShadowVolumeOnlyTheHeightFogDims) {
    const Scene scene = ground_shadow_scene();
    Scene fog_only = scene;
    fog_only.media.volumes.clear();
    const reference::MediaSet media = reference::MediaSet::from_scene(fog_only);
    HostScene host(ctx(), scene, 32, 32);
    host.set_volumetric_shadow(false);
    test::submit_and_wait([&](VkCommandBuffer cmd) { host.record_frame(cmd, 0, nullptr); });
    const io::ImageR32F vis = io::read_image_channel(ctx(), host.sun_visibility());
    // At ground level the height fog's tau along the light is a / (b l.y) = 0.125 / 0.8.
    const double want =
        std::exp(-media.optical_depth({glm::dvec3(0.0), glm::dvec3(scene.sun.direction)}, 0.0,
                                      std::numeric_limits<double>::infinity(), 1));
    for (float v : vis.pixels) ASSERT_NEAR(v, want, 1e-3);
}

}  // namespace brume
