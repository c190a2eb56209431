// The froxel volume under an atmosphere holds the air up to 10 km (aerial perspective) and
// hands the rest of the view ray to the sky pass. Against the sky pass alone, which marches
// the whole ray per pixel with the same maths (tested against the CPU and the path-traced
// reference in tests/sky and tests/integration): a wall 3 km away and the sky above it,
// the sun 5 degrees up ahead (the wall 1.5 km away). What differs is the froxels' integration (64
// logarithmic slices against 32 uniform steps) and their filter across columns (2.2 degrees here).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "brume/host_scene.h"
#include "io/gpu_readback.h"
#include "scene/scene_file.h"
#include "support/gpu_fixture.h"

namespace brume {
namespace {

class FroxelAtmosphere : public test::GpuTest {};

// Measured: mean relative difference 0.47% on the wall, 0.63% in the sky, worst pixel 4.1% (at
// the wall's top edge, across one froxel column); 2%, 2% and 15% allowed.
TEST_F(FroxelAtmosphere, AerialPerspectiveAgreesWithThePerPixelMarch) {
    Scene s = scene::load_scene_file(test::test_scene_path("atmosphere_sunset.json"));
    s.output = {128, 72, 1};
    s.camera.fov_y_deg = 20.0f;
    s.camera.target = s.camera.position + glm::vec3(s.sun.direction.x, 0.05f, s.sun.direction.z);
    SdfPrimitive wall;  // across the view, 1.5 km ahead, 150 m tall
    const glm::vec3 ahead = glm::normalize(glm::vec3(s.sun.direction.x, 0.0f, s.sun.direction.z));
    wall.center = ahead * 1500.0f;
    wall.half_extents = {5.0f, 150.0f, 2000.0f};
    wall.rotation_y_deg = glm::degrees(std::atan2(-ahead.z, ahead.x));
    wall.radius_m = 0.0f;
    s.geometry.primitives = {wall};
    s.quality = Quality::high;
    auto render = [&](bool froxels) {
        HostScene host(ctx(), s, s.output.width, s.output.height);
        host.set_froxel_fog(froxels);
        for (std::uint32_t f = 0; f < (froxels ? 8u : 1u); ++f)
            test::submit_and_wait([&](VkCommandBuffer cmd) { host.record_frame(cmd, f, nullptr); });
        return std::make_pair(test::read_radiance(host), io::read_image_rgba(ctx(), host.depth()));
    };
    const auto [with, depth] = render(true);
    const auto [alone, unused] = render(false);
    double wall_sum = 0.0, sky_sum = 0.0;
    std::size_t wall_n = 0, sky_n = 0;
    float worst = 0.0f;
    for (std::uint32_t y = 0; y < with.height; ++y)
        for (std::uint32_t x = 0; x < with.width; ++x) {
            const float a = with.at(x, y)[1], b = alone.at(x, y)[1];
            const float rel = std::abs(a - b) / std::max(b, 1e-3f);
            worst = std::max(worst, rel);
            if (depth.at(x, y)[0] > 0.0f) {
                wall_sum += rel;
                ++wall_n;
            } else {
                sky_sum += rel;
                ++sky_n;
            }
        }
    std::printf(
        "froxel air vs per-pixel march: wall %.2e (%zu px), sky %.2e (%zu px), worst %.2e\n",
        wall_sum / double(wall_n), wall_n, sky_sum / double(sky_n), sky_n, worst);
    ASSERT_GT(wall_n, with.pixel_count() / 4);
    ASSERT_GT(sky_n, with.pixel_count() / 4);
    EXPECT_LT(wall_sum / double(wall_n), 0.02);
    EXPECT_LT(sky_sum / double(sky_n), 0.02);
    EXPECT_LT(worst, 0.15f);
}

}  // namespace
}  // namespace brume
