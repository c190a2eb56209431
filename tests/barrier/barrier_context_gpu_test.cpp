// The barrier field as an engine hosts it (VolumetricsContext): a scene's dangerous fog
// instance, placed by the demo host in the context's world volume, is classified every frame
// around the camera; gameplay's points are answered frames-in-flight frames after the request
// by that frame's field, without a wait, and the answers mean what they say (inside the fog
// negative, by about the depth into it; outside positive; beyond the box marked).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "assets/fog_model_writer.h"
#include "barrier/barrier_field_sampler.h"
#include "brume/host_scene.h"
#include "context/volumetrics_state.h"
#include "demo/host_state.h"
#include "world/barrier_cpu.h"
#include "world/barrier_field.h"
#include "world/world_gpu_rig.h"
#include "world/world_host.h"
#include "world/world_readback.h"

namespace brume {
namespace shd {
namespace {

// The query's sampling body over a field of exact distances (in voxels, scaled to SNORM units).
struct ExactSampler {
    BarrierQueryParams query{};
    const std::vector<glm::vec2>* voxels = nullptr;
    float scale = 1.0f;  // voxel / range
    vec2 br_barrier_field_texel(ivec3 v) const {
        const auto n = std::size_t(query.box_origin.w);
        const glm::vec2 d =
            (*voxels)[(std::size_t(v.z) * n + std::size_t(v.y)) * n + std::size_t(v.x)];
        return glm::clamp(d * scale, vec2(-1.0f), vec2(1.0f));
    }
#include "shared/barrier_sample_body.h"
};

}  // namespace
}  // namespace shd

namespace {

class BarrierContextGpu : public test::GpuTest {};

TEST_F(BarrierContextGpu, AScenesDangerousFogAnswersGameplaysPoints) {
    const std::string model_path = test::write_sphere_model("barrier-context", 30.0, 4.0);
    Scene s;
    s.source = "<barrier context>";
    s.geometry.terrain.enabled = false;
    s.camera.position = {0.0f, 10.0f, 45.0f};
    s.camera.target = {0.0f, 10.0f, 0.0f};
    s.quality = Quality::low;
    FogInstanceDesc shroud;
    shroud.model = model_path;
    shroud.position = {0.0f, 10.0f, 0.0f};
    shroud.material.extinction_per_m = 0.02f;
    shroud.material.danger = DangerClass::dangerous;
    s.media.fog_instances = {shroud};
    HostScene host(ctx(), s, 32, 32);
    VolumetricsContext& vc = *host.state().volumetrics;
    ASSERT_TRUE(vc.has_fog_world());
    std::uint32_t frame = test::frames_until_world_written(host);
    ASSERT_LT(frame, 200u) << "the world was never written";

    // The sphere's centre, 20 m in (10 m from its surface), the camera (15 m outside it), a
    // point 200 m away (beyond the 64 m box).
    const std::vector<glm::vec3> points = {
        {0.0f, 10.0f, 0.0f}, {0.0f, 10.0f, 20.0f}, s.camera.position, {200.0f, 10.0f, 0.0f}};
    const BarrierTicket ticket = vc.request_barrier_distances(points);
    EXPECT_EQ(vc.barrier_query_status(ticket), BarrierQueryStatus::pending);
    ++frame;
    test::submit_and_wait([&](VkCommandBuffer cmd) { host.record_frame(cmd, frame, nullptr); });
    // The field that answers: this frame's, read back now (the next frames keep the camera,
    // so it stays the same; the ticket is answered from this frame's copy).
    const VolumetricsContext::BarrierFieldImage f = vc.barrier_field();
    ASSERT_NE(f.field, nullptr);
    const auto bytes = gpu::readback_image(ctx(), *f.field);
    std::vector<glm::i16vec2> texels(bytes.size() / 4);
    std::memcpy(texels.data(), bytes.data(), bytes.size());
    const std::uint32_t fif = vc.desc().frames_in_flight;
    std::optional<std::vector<BarrierDistance>> answer;
    for (std::uint32_t i = 1; i <= fif && !answer; ++i) {
        EXPECT_EQ(vc.barrier_query_status(ticket), BarrierQueryStatus::pending) << i;
        test::submit_and_wait(
            [&](VkCommandBuffer cmd) { host.record_frame(cmd, frame + i, nullptr); });
        answer = vc.take_barrier_distances(ticket);
        // Answered exactly frames_in_flight frames after the request's frame.
        EXPECT_EQ(answer.has_value(), i == fif) << i;
    }
    ASSERT_TRUE(answer.has_value());
    ASSERT_EQ(answer->size(), points.size());
    EXPECT_EQ(vc.barrier_query_status(ticket), BarrierQueryStatus::gone);

    // The answers are the field sampled (the query pass's body, here on the read-back field):
    // within float rounding of seven lerps (5e-5 m, as the queries' own test).
    shd::FieldSampler sampler;
    sampler.query.box_origin =
        glm::ivec4(f.origin_voxel, int(std::cbrt(double(texels.size())) + 0.5));
    sampler.query.field = glm::vec4(f.voxel_m, f.range_m, 0.0f, 0.0f);
    sampler.texels = &texels;
    const std::vector<BarrierDistance>& a = *answer;
    for (std::size_t i = 0; i < 3; ++i) {
        SCOPED_TRACE(i);
        ASSERT_EQ(a[i].reach, BarrierReach::within);
        const glm::vec2 expected = sampler.barrier_distance_at(sampler.query, points[i]);
        EXPECT_NEAR(a[i].dangerous_m, expected.x, 5e-5f);
        EXPECT_NEAR(a[i].deadly_m, expected.y, 5e-5f);
        // No deadly fog anywhere: the deadly distance saturates at the range.
        EXPECT_NEAR(a[i].deadly_m, f.range_m, 1e-3f);
    }
    EXPECT_EQ(a[3].reach, BarrierReach::beyond);
    // What they mean: the exact Euclidean transform of the classes of the world volume's
    // field, read back and sampled on the CPU (the classify pass's twin, the seed's twin),
    // sampled at the points as the query samples the field. Allowed: the transform's worst
    // error on surfaces (0.97 voxel, tests/barrier/barrier_field_gpu_test.cpp), a voxel where
    // lavapipe's sampler puts a density near the threshold on the other side (the twin's
    // own bound, barrier_world_gpu_test.cpp), and the trilinear interpolation of a
    // 1-Lipschitz field between voxel centres (sqrt(3) / 2 voxel): 2.84 voxels of 1 m.
    const std::uint32_t n = std::uint32_t(sampler.query.box_origin.w);
    world::WorldAtlas& atlas = *vc.state().world_atlas;
    const auto& update = vc.fog_world().update(s.camera.position);
    const world::WorldVolumeField field = test::read_world_field(
        ctx(), atlas,
        std::vector<std::uint16_t>(update.indirection.begin(), update.indirection.end()));
    const world::BarrierSettings bs = vc.state().barrier->settings();
    const world::BarrierBox& box = vc.state().barrier->box();
    const std::vector<glm::vec2> classification = world::barrier_classify_cpu(
        world::barrier_classify_params(atlas.constants(), box.origin_voxel, n, box.voxel_m), field);
    const std::vector<std::uint8_t> classes =
        world::barrier_seed_cpu(world::barrier_seed_params_for(bs, box, box.min_m(), box.voxel_m,
                                                               glm::ivec3(int(n)), nullptr),
                                {glm::ivec3(int(n)), classification}, {glm::ivec3(1), {}});
    const std::vector<glm::vec2> exact = world::barrier_exact_distances(classes, n);
    shd::ExactSampler truth;
    truth.query = sampler.query;
    truth.voxels = &exact;
    truth.scale = box.voxel_m / box.range_m;
    std::printf("barrier answers: centre %.2f m, r = 20 m %.2f m, camera (r = 45 m) %.2f m\n",
                a[0].dangerous_m, a[1].dangerous_m, a[2].dangerous_m);
    for (std::size_t i = 0; i < 3; ++i) {
        const float want = truth.barrier_distance_at(truth.query, points[i]).x;
        std::printf("  point %zu: exact %.2f m\n", i, want);
        EXPECT_NEAR(a[i].dangerous_m, want, 2.84f * box.voxel_m) << i;
    }
    // The sphere (radius 30 m, its 0.5 crossing moved by the 16 m world voxels' blur) holds
    // the first two points and not the camera, 45 m from its centre.
    EXPECT_LT(a[0].dangerous_m, -10.0f);
    EXPECT_LT(a[0].dangerous_m, a[1].dangerous_m);
    EXPECT_GT(a[2].dangerous_m, 0.0f);
}

}  // namespace
}  // namespace brume
