// The froxel volume against the physics it must get right exactly, and against the
// ground truth: the 1 - T identity, the height fog's analytic transmittance per pixel, and
// fog scenes rendered by the single-scattering reference.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "brume/host_scene.h"
#include "compare/image_compare.h"
#include "froxel/froxel_cpu.h"
#include "context/volumetrics_state.h"
#include "demo/host_state.h"
#include "io/gpu_readback.h"
#include "reference/reference_renderer.h"
#include "support/gpu_fixture.h"

namespace brume {
namespace {

Scene empty_fog_scene() {
    Scene s;
    s.source = "<fog>";
    s.camera.position = {0.0f, 2.0f, 0.0f};
    s.camera.target = {0.0f, 3.0f, -10.0f};
    s.camera.fov_y_deg = 60.0f;
    s.camera.exposure_ev100 = 9.0f;
    s.sun.illuminance_lux = 0.0f;
    s.sky_luminance = glm::vec3(1000.0f);
    s.ground_luminance = glm::vec3(1000.0f);
    s.geometry.terrain.enabled = false;
    s.quality = Quality::high;
    s.output = {128, 72, 1};
    return s;
}

class FroxelPhysics : public test::GpuTest {
public:
    io::ImageRGBA32F render(HostScene& host, std::uint32_t frame = 0) {
        test::submit_and_wait([&](VkCommandBuffer cmd) { host.record_frame(cmd, frame, nullptr); });
        return test::read_radiance(host);
    }
};

// Constant, unshadowed ambient A through any density of one albedo rho: the in-scatter
// over extinction is rho A everywhere, and the integral front to back is exactly
// rho A (1 - T) whatever the slices (the talk's integration is exact for a constant
// source). Every froxel of the integrated volume must show it, up to the half floats the
// value passes through: populate's radiance, the in-scatter, L and T, each rounded to
// 2^-11 relative at worst: 3e-3 of rho A allowed (measured 2.2e-3).
TEST_F(FroxelPhysics, ConstantAmbientGivesAlbedoTimesOneMinusTransmittance) {
    Scene s = empty_fog_scene();
    const float rho = 0.7f;
    s.media.height_fog.enabled = true;
    s.media.height_fog.density_per_m = 0.08f;
    s.media.height_fog.falloff_per_m = 0.3f;
    s.media.height_fog.albedo = glm::vec3(rho);
    s.media.height_fog.phase = {0.7f, -0.3f, 0.2f};
    MediumVolume box;
    box.center = {2.0f, 2.0f, -12.0f};
    box.half_extents = {3.0f, 2.0f, 4.0f};
    box.rotation_y_deg = 25.0f;
    box.sigma_s = glm::vec3(rho * 0.6f);
    box.sigma_a = glm::vec3((1.0f - rho) * 0.6f);
    box.phase = {0.5f, 0.0f, 0.0f};
    MediumVolume sphere;
    sphere.shape = VolumeShape::sphere;
    sphere.center = {-3.0f, 3.0f, -20.0f};
    sphere.radius_m = 4.0f;
    sphere.sigma_s = glm::vec3(rho * 2.0f);
    sphere.sigma_a = glm::vec3((1.0f - rho) * 2.0f);
    s.media.volumes = {box, sphere};
    HostScene host(ctx(), s, s.output.width, s.output.height);
    const io::ImageRGBA32F image = render(host);
    froxel::FroxelVolume& fv = *host.state().volumetrics->state().froxels;
    const shd::Volume4 L = shd::read_volume(ctx(), fv.integrated_scatter());
    const shd::Volume4 T = shd::read_volume(ctx(), fv.integrated_transmittance());
    const float pre = fv.constants().exposure.x;
    const float want_scale = rho * 1000.0f;
    float worst = 0.0f, min_T = 1.0f;
    for (std::size_t i = 0; i < L.texels.size(); i += 4)
        for (int c = 0; c < 3; ++c) {
            const float t = T.texels[i + c];
            min_T = std::min(min_T, t);
            worst = std::max(
                worst, std::abs(L.texels[i + c] / pre - want_scale * (1.0f - t)) / want_scale);
        }
    std::printf("1 - T identity: worst %.2e of rho A over %zu froxels (T down to %.3f)\n", worst,
                L.texels.size() / 4, min_T);
    EXPECT_LT(worst, 3e-3f);
    EXPECT_LT(min_T, 0.05f) << "the test should cover thick media";
    // Every pixel (sky, background A) lies between rho A (opaque fog) and A (none): colour
    // T + L with L within the froxels' 3e-3 of rho A (1 - T) above, then three more half
    // roundings of 2^-11 (the fog layer's L and T, the composite's colour): 4.5e-3.
    const float pixel_tolerance = 3e-3f + 3.0f * 0.00048828125f;
    for (std::size_t i = 0; i < image.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c) {
            EXPECT_GE(image.pixels[i * 4 + c], want_scale * (1.0f - pixel_tolerance));
            EXPECT_LE(image.pixels[i * 4 + c], 1000.0f * (1.0f + pixel_tolerance));
        }
}

// Purely absorbing height fog: each pixel's colour with the volume over the colour without
// is its transmittance, against the closed form along the pixel's own ray (to the wall or,
// for the sky, to the volume's far end), after 24 frames of a static camera (the history
// averages the jittered samples). What differs: the froxel columns' rays against the
// pixel's (the cubic B-spline across columns, most where T changes fastest, near the
// horizon), the mean of jittered extinctions (exp of a mean exceeds the mean of exps),
// half floats. Measured mean |error| 2.4e-3 and worst 1.85e-2 (at the wall's top edge, a
// depth discontinuity across one column): 5e-3 and 4e-2 allowed.
TEST_F(FroxelPhysics, HeightFogTransmittanceMatchesTheClosedFormPerPixel) {
    Scene s = empty_fog_scene();
    s.media.height_fog.enabled = true;
    s.media.height_fog.density_per_m = 0.02f;
    s.media.height_fog.falloff_per_m = 0.05f;
    s.media.height_fog.base_height_m = 0.0f;
    s.media.height_fog.albedo = glm::vec3(0.0f);
    SdfPrimitive wall;  // fills the lower half of the view 40 m away; the sky above
    wall.center = {0.0f, 0.0f, -40.0f};
    wall.half_extents = {100.0f, 4.0f, 1.0f};
    wall.radius_m = 0.0f;
    s.geometry.primitives = {wall};
    // A froxel column spans 30 / 108 x 8 = 2.2 degrees (at 1920 x 1080 and 60 degrees the
    // high preset's is 0.44).
    s.camera.fov_y_deg = 30.0f;
    s.camera.target = {0.0f, 2.5f, -10.0f};
    s.output = {192, 108, 1};
    s.sun.illuminance_lux = 20000.0f;  // lights the wall (the fog does not scatter)
    HostScene host(ctx(), s, s.output.width, s.output.height);
    host.set_froxel_fog(false);
    const io::ImageRGBA32F bare = render(host);
    host.set_froxel_fog(true);
    host.reset_history();
    // A static camera: the history averages the jittered samples over the froxels.
    io::ImageRGBA32F fogged;
    for (std::uint32_t frame = 0; frame < 24; ++frame) fogged = render(host, frame);
    const io::ImageRGBA32F depth = io::read_image_rgba(ctx(), host.depth());
    froxel::FroxelVolume& fv = *host.state().volumetrics->state().froxels;
    const shd::FroxelConstants k = fv.constants();
    double sum_err = 0.0, signed_wall = 0.0, signed_sky = 0.0;
    float worst = 0.0f;
    std::size_t n = 0, wall_pixels = 0;
    for (std::uint32_t y = 0; y < bare.height; ++y)
        for (std::uint32_t x = 0; x < bare.width; ++x) {
            const glm::vec2 pixel(float(x) + 0.5f, float(y) + 0.5f);
            const glm::vec3 dir = shd::froxel_pixel_ray(k, pixel);
            const float view_depth = shd::froxel_scene_depth(k, pixel, depth.at(x, y)[0]);
            const float t = view_depth / glm::dot(dir, glm::vec3(k.camera_forward));
            const float want = shd::height_fog_transmittance(glm::vec3(k.camera_position), dir, t,
                                                             0.02f, 0.05f, 0.0f);
            const float got = fogged.at(x, y)[1] / bare.at(x, y)[1];
            const float err = std::abs(got - want);
            (depth.at(x, y)[0] > 0.0f ? signed_wall : signed_sky) += got - want;
            worst = std::max(worst, err);
            sum_err += err;
            ++n;
            if (depth.at(x, y)[0] > 0.0f) ++wall_pixels;
        }
    const double mean = sum_err / double(n);
    std::printf("signed: wall %.3e sky %.3e\n", signed_wall / double(wall_pixels),
                signed_sky / double(n - wall_pixels));
    std::printf(
        "height fog transmittance per pixel: mean |error| %.2e, worst %.2e (%zu wall pixels)\n",
        mean, worst, wall_pixels);
    EXPECT_GT(wall_pixels, n / 8);
    EXPECT_LT(mean, 5e-3);
    EXPECT_LT(worst, 4e-2f);
}

}  // namespace
}  // namespace brume
