// The engine's geometry in the barrier field, as the demo host gives it: its scene voxelised
// around the camera (shaders/host/barrier_occupancy.comp) against the CPU twin of the same
// signed distance, and the field inside a shroud that lies on the ground: there the nearest
// interface is the ground itself (geometry holds no fog), so the dangerous distance is the
// height above it, and the talk's ground fog follows from it.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "assets/fog_model_writer.h"
#include "brume/host_scene.h"
#include "context/volumetrics_state.h"
#include "demo/host_reference.h"
#include "demo/host_state.h"
#include "world/world_host.h"

namespace brume {
namespace {

class BarrierHostGpu : public test::GpuTest {};

TEST_F(BarrierHostGpu, GroundUnderAShroudIsItsNearestInterface) {
    const std::string model_path = test::write_sphere_model("barrier-host", 40.0, 4.0);
    Scene s;
    s.source = "<barrier host>";
    s.geometry.terrain.enabled = false;
    SdfPrimitive ground;  // its top face at y = 0, on a voxel face of the 1 m barrier
    ground.center = {0.0f, -2.0f, 0.0f};
    ground.half_extents = {300.0f, 2.0f, 300.0f};
    ground.radius_m = 0.0f;
    SdfPrimitive rock;  // a sphere half sunk into the ground, inside the shroud
    rock.shape = SdfShape::sphere;
    rock.center = {12.0f, 0.0f, 5.0f};
    rock.radius_m = 4.3f;
    s.geometry.primitives = {ground, rock};
    s.camera.position = {0.0f, 6.0f, 50.0f};
    s.camera.target = {0.0f, 0.0f, 0.0f};
    s.quality = Quality::low;
    FogInstanceDesc shroud;  // its centre 10 m up: the ground cuts it
    shroud.model = model_path;
    shroud.position = {0.0f, 10.0f, 0.0f};
    shroud.material.danger = DangerClass::dangerous;
    s.media.fog_instances = {shroud};
    HostScene host(ctx(), s, 32, 32);
    VolumetricsContext& vc = *host.state().volumetrics;
    const std::uint32_t frame = test::frames_until_world_written(host);
    ASSERT_LT(frame, 200u) << "the world was never written";

    // The occupancy against its twin: the same signed distance at the same texel centres,
    // stored as 8 bits (half a step of rounding, plus float differences between the GLSL and
    // C++ evaluation of the distance: 1e-5 m of a 1 m texel).
    HostSceneState& hs = host.state();
    ASSERT_TRUE(hs.barrier_occupancy);
    const shd::HostOccupancyParams& op = hs.occupancy_params;
    const auto n = std::uint32_t(op.origin.w);
    ASSERT_EQ(n, vc.desc().barrier.resolution + 2);
    const auto bytes = gpu::readback_image(ctx(), hs.barrier_occupancy);
    ASSERT_EQ(bytes.size(), std::size_t(n) * n * n);
    shd::HostCpuEvaluator e;
    e.frame = hs.constants;
    e.data = &hs.data;
    double worst = 0.0;
    std::size_t solid = 0;
    for (std::uint32_t z = 0; z < n; z += 3)
        for (std::uint32_t y = 0; y < n; ++y)
            for (std::uint32_t x = 0; x < n; x += 3) {
                const glm::vec3 p = shd::host_occupancy_texel_centre(op, glm::ivec3(x, y, z));
                const float want = shd::host_occupancy(e.scene_distance(p), op.texel.x);
                const float got =
                    float(std::uint8_t(bytes[(std::size_t(z) * n + y) * n + x])) / 255.0f;
                worst = std::max(worst, double(std::abs(got - want)));
                solid += got >= 0.5f;
            }
    std::printf("host occupancy: worst %.5f against its twin, %zu solid texels sampled\n", worst,
                solid);
    EXPECT_LE(worst, 0.5 / 255.0 + 1e-5);
    EXPECT_GT(solid, 1000u);

    // Points on the column x = -7.5, z = 0.5 (voxel centres, inside the shroud, away from the
    // rock): the ground's top face lies on a voxel face, so the nearest voxel outside the fog
    // below a point at height h is the ground voxel whose centre is h + 0.5 below, and the
    // distance is -(h + 0.5 - 0.5) = -h exactly, as long as the ground is nearer than the
    // shroud's own surface (over 20 m away here). The transform is exact for a flat interface
    // (its sites are a plane's voxels): bound one SNORM step of the 64 m range plus the
    // query's float rounding, 5e-3 m.
    std::vector<glm::vec3> points;
    for (float h : {0.5f, 1.5f, 2.5f, 4.5f, 8.5f}) points.push_back({-7.5f, h, 0.5f});
    points.push_back({12.5f, 4.8f, 5.5f});  // 0.5 m above the rock's top (y = 4.3)
    const BarrierTicket ticket = vc.request_barrier_distances(points);
    std::optional<std::vector<BarrierDistance>> answer;
    for (std::uint32_t i = 1; i <= 4 && !answer; ++i) {
        test::submit_and_wait(
            [&](VkCommandBuffer cmd) { host.record_frame(cmd, frame + i, nullptr); });
        answer = vc.take_barrier_distances(ticket);
    }
    ASSERT_TRUE(answer.has_value());
    const std::vector<BarrierDistance>& a = *answer;
    for (std::size_t i = 0; i + 1 < points.size(); ++i) {
        SCOPED_TRACE(i);
        ASSERT_EQ(a[i].reach, BarrierReach::within);
        EXPECT_NEAR(a[i].dangerous_m, -points[i].y, 5e-3f);
    }
    // Above the rock: its top is nearer than the ground; the voxelised sphere's nearest solid
    // voxel centre lies within a voxel of its surface (0.5 m below the point), so -0.5 to
    // -1.5 m... less than the ground's -4.8 m in magnitude.
    std::printf("barrier over the ground: %.3f %.3f %.3f %.3f %.3f m; over the rock %.3f m\n",
                a[0].dangerous_m, a[1].dangerous_m, a[2].dangerous_m, a[3].dangerous_m,
                a[4].dangerous_m, a[5].dangerous_m);
    EXPECT_LT(a[5].dangerous_m, 0.0f);
    EXPECT_GT(a[5].dangerous_m, -1.5f - 1e-3f);

    // The talk's ground fog from the field (shared/barrier.h): exp(-h / height) where the
    // ground is the nearest interface below, from the distance here and one voxel up.
    const float height = 2.0f;
    for (std::size_t i = 0; i + 2 < points.size(); ++i) {
        const float fog =
            shd::barrier_ground_fog(a[i].dangerous_m, a[i + 1].dangerous_m, 1.0f, height);
        if (points[i + 1].y - points[i].y == 1.0f) {
            EXPECT_NEAR(fog, std::exp(-points[i].y / height), 1e-3f) << i;
        }
    }
}

}  // namespace
}  // namespace brume
