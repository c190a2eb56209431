// The barrier classified from the world volume (world/barrier_world.h): the classify pass
// against its CPU twin over the decoded field the GPU samples, the seed's classes that follow
// from it, and the field the transform makes of them against the exact transform.
#include <cmath>
#include <cstdio>
#include <cstring>

#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include "barrier/barrier_gpu.h"
#include "world/barrier_cpu.h"
#include "world/barrier_world.h"
#include "world/world_gpu_rig.h"

namespace brume {
namespace {

class BarrierWorldGpu : public test::GpuTest {};

// The composite scene of the world tests (five instances of four models over 4 x 2 x 3 cells
// of 60 m), its soft sphere dangerous and its carved box deadly, the rest harmless.
struct DangerScene : test::CompositeScene {
    explicit DangerScene(const WorldVolumeSettings& s) : CompositeScene(s) {
        instances[0].material.danger = DangerClass::dangerous;
        instances[1].material.danger = DangerClass::deadly;
        update.instances = instances;
    }
};

TEST_F(BarrierWorldGpu, ClassifiedWorldMatchesTwinAndExactTransform) {
    const WorldVolumeSettings settings = test::test_world_settings();
    test::WorldRig rig(ctx(), settings);
    DangerScene scene(settings);
    rig.record(scene.update);
    const world::WorldVolumeField field(rig.atlas.constants(), scene.indirection,
                                        rig.read_layers());

    // 64^3 voxels of 2 m around a camera between the two harmful instances: the box spans
    // most of the world, the sphere and the box's near half.
    world::BarrierSettings bs;
    bs.resolution = 64;
    bs.voxel_m = 2.0f;
    const std::uint32_t n = bs.resolution;
    core::FrameRing ring(ctx(), 2);
    core::FrameGraph graph(ctx(), ring, 1, 1);
    world::BarrierField barrier(ctx(), ring, bs);
    barrier.declare(graph, world::BarrierFogSource::world);
    world::BarrierWorldSource source;
    source.constants = rig.atlas.constants();
    source.indirection = &rig.atlas.indirection();
    source.density = &rig.atlas.density_layer();
    source.material = &rig.atlas.material_layer();
    const glm::vec3 camera(-5.0f, 2.0f, -6.0f);
    ring.begin_frame(1);
    barrier.prepare(camera, source, nullptr, true);
    graph.begin_frame();
    test::submit_and_wait([&](VkCommandBuffer cmd) {
        gpu::Recorder rec(ctx(), cmd);
        graph.execute(rec);
    });
    const world::BarrierBox box = barrier.box();
    const std::size_t voxels = std::size_t(n) * n * n;

    // The classification, as the GPU wrote it (RG16F) and as the twin samples it.
    const auto bytes = gpu::readback_image(ctx(), graph.image(barrier.classification()));
    ASSERT_EQ(bytes.size(), voxels * 4);
    std::vector<std::uint16_t> half(voxels * 2);
    std::memcpy(half.data(), bytes.data(), bytes.size());
    const shd::BarrierClassifyParams params =
        world::barrier_classify_params(source.constants, box.origin_voxel, n, box.voxel_m);
    const std::vector<glm::vec2> cpu = world::barrier_classify_cpu(params, field);

    // The classify pass filters by hand over the decoded texels, with the weights and the
    // order of the C++ field: the two agree to float rounding (1e-6 of the density) and the
    // half float the classification is stored in (lavapipe's conversion truncates: one step,
    // 2^-10 relative), danger classes included.
    std::size_t compared = 0, worse = 0, dangerous = 0, deadly = 0;
    for (std::uint32_t z = 0; z < n; ++z)
        for (std::uint32_t y = 0; y < n; ++y)
            for (std::uint32_t x = 0; x < n; ++x) {
                const std::size_t i = (std::size_t(z) * n + y) * n + x;
                const glm::vec2 g(glm::unpackHalf1x16(half[2 * i]),
                                  glm::unpackHalf1x16(half[2 * i + 1]));
                dangerous += cpu[i].x >= bs.inside_density;
                deadly += cpu[i].y >= bs.inside_density;
                for (int c = 0; c < 2; ++c) {
                    const bool bad = std::abs(double(g[c] - cpu[i][c])) >
                                     std::ldexp(1.0, -10) * std::abs(double(cpu[i][c])) + 1e-6;
                    worse += bad;
                }
                ++compared;
            }
    std::printf(
        "world classification: %zu voxels compared, %zu beyond float rounding; %zu dangerous, "
        "%zu deadly\n",
        compared, worse, dangerous, deadly);
    EXPECT_EQ(worse, 0u);
    // Both harmful fogs lie in the box.
    EXPECT_GT(dangerous, voxels / 100);
    EXPECT_GT(deadly, voxels / 200);

    // The seed of the GPU's classification (the twin of the seed pass over the classification
    // read back) must be the seed pass's classes exactly; the field must be the transform's
    // twin of those classes to one SNORM step (the square root and the conversion may round
    // the other way), and against the exact transform within the transform's own bounds
    // (tests/barrier/barrier_field_gpu_test.cpp): never below it, a mean of 0.05 voxel, and
    // at most 3 voxels, its bound for seeds with small islands (a coarse block's
    // representative can hide one), which a world's classes have where the density just
    // reaches the threshold (1.03 measured here, over the 1 of smooth surfaces).
    std::vector<glm::vec2> gpu_classification(voxels);
    for (std::size_t i = 0; i < voxels; ++i)
        gpu_classification[i] = {glm::unpackHalf1x16(half[2 * i]),
                                 glm::unpackHalf1x16(half[2 * i + 1])};
    const shd::BarrierSeedParams seed = world::barrier_seed_params_for(
        bs, box, box.min_m(), box.voxel_m, glm::ivec3(int(n)), nullptr);
    const std::vector<std::uint8_t> classes = world::barrier_seed_cpu(
        seed, {glm::ivec3(int(n)), gpu_classification}, {glm::ivec3(1), {}});
    const auto gpu_class_bytes = gpu::readback_image(ctx(), graph.image(barrier.classes()));
    ASSERT_EQ(gpu_class_bytes.size(), voxels);
    EXPECT_EQ(0, std::memcmp(gpu_class_bytes.data(), classes.data(), voxels))
        << "the seed pass read the classification differently from its twin";

    const auto field_bytes = gpu::readback_image(ctx(), graph.image(barrier.field()));
    std::vector<glm::i16vec2> snorm(voxels);
    std::memcpy(snorm.data(), field_bytes.data(), voxels * 4);
    const std::vector<glm::vec2> twin = world::barrier_transform_cpu(classes, n, box.origin_voxel);
    const std::vector<glm::vec2> exact = world::barrier_exact_distances(classes, n);
    const float scale = box.voxel_m / box.range_m;
    const float range_voxels = float(n / 2);
    const float lsb_voxels = range_voxels / shd::BARRIER_SNORM_STEPS;
    double worst = 0.0, sum = 0.0;
    int twin_lsb = 0;
    std::size_t below = 0;
    for (std::size_t i = 0; i < voxels; ++i)
        for (int c = 0; c < 2; ++c) {
            const int stored = snorm[i][c];
            twin_lsb =
                std::max(twin_lsb, std::abs(stored - world::barrier_snorm16(twin[i][c], scale)));
            const float got =
                float(std::max(stored, -32767)) / shd::BARRIER_SNORM_STEPS * range_voxels;
            const float truth = std::clamp(exact[i][c], -range_voxels, range_voxels);
            const double err = std::abs(double(got) - truth);
            below += std::abs(got) < std::abs(truth) - lsb_voxels;
            worst = std::max(worst, err);
            sum += err;
        }
    const double mean = sum / (2.0 * double(voxels));
    std::printf("world barrier field: vs twin %d LSB; vs exact worst %.3f voxel, mean %.4f voxel\n",
                twin_lsb, worst, mean);
    EXPECT_LE(twin_lsb, 1);
    EXPECT_EQ(below, 0u);
    EXPECT_LE(worst, 3.0 + lsb_voxels);
    EXPECT_LE(mean, 0.05 + lsb_voxels);

    // Both kinds of harm are in the box, apart: dangerous fog that is not deadly, and deadly.
    std::size_t only_dangerous = 0, in_deadly = 0;
    for (std::uint8_t c : classes) {
        only_dangerous += c == shd::BARRIER_DANGEROUS;
        in_deadly += (c & shd::BARRIER_DEADLY) != 0;
    }
    EXPECT_GT(only_dangerous, voxels / 200);
    EXPECT_GT(in_deadly, voxels / 200);

    // Generated again only when something it depends on changed: a camera move within its
    // voxel and an unchanged world keep last frame's field (the passes record nothing, and
    // the field reads back the same), a move across a voxel or a world write generate it.
    auto run = [&](std::uint64_t frame, glm::vec3 at, bool world_changed) {
        ring.begin_frame(frame);
        barrier.prepare(at, source, nullptr, world_changed);
        const bool generates = barrier.generates();
        graph.begin_frame();
        test::submit_and_wait([&](VkCommandBuffer cmd) {
            gpu::Recorder rec(ctx(), cmd);
            graph.execute(rec);
        });
        return generates;
    };
    const std::uint64_t before = barrier.generated_frames();
    EXPECT_FALSE(run(2, camera + glm::vec3(0.3f, 0.2f, 0.4f), false));
    EXPECT_EQ(gpu::readback_image(ctx(), graph.image(barrier.field())), field_bytes);
    EXPECT_TRUE(run(3, camera + glm::vec3(2.0f, 0.0f, 0.0f), false));
    EXPECT_TRUE(run(4, camera + glm::vec3(2.0f, 0.0f, 0.0f), true));
    EXPECT_FALSE(run(5, camera + glm::vec3(2.0f, 0.0f, 0.0f), false));
    EXPECT_EQ(barrier.generated_frames(), before + 2);
}

}  // namespace
}  // namespace brume
