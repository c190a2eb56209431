// The barrier field on the GPU (lavapipe) against its CPU twin and the exact Euclidean
// distance transform, on every seed of barrier_fixtures.h, both channels.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "barrier/barrier_gpu.h"
#include "world/barrier_cpu.h"

namespace brume {
namespace {

// The error bounds against the exact transform, in voxels. The hierarchy keeps one site per
// block and set; a refinement looks at its level's sites around the site the coarser level
// found (shared/barrier_transform_body.h), so a nearer site is missed only where two parts
// of the fog lie at nearly the same distance: the error is then the difference between two
// nearly equal distances. The CPU twin, over four placements of the box against the world's
// blocks: on surfaces (spheres, sheets, walls, terrain) at most 0.92 voxel at 64^3 and 0.97
// at 128^3: bound 1 voxel. Between isolated voxels a coarse level's representative can hide
// a blob from a whole block: at most 0.73 at 64^3 and 2.43 at 128^3: bound 3. Means at most
// 0.033 voxel (spheres at 128^3): bound 0.05. Jump flooding's own known failures (Rong and
// Tan 2006: a site's Voronoi cell cut off by a thinner one) are repaired here only between
// neighbours and are within these bounds.
float max_error_bound(const std::string& seed) {
    return seed == "many small blobs" ? 3.0f : 1.0f;
}
constexpr float mean_error_bound = 0.05f;

struct FieldErrors {
    double max_exact = 0.0, mean_exact = 0.0;
    int max_twin_lsb = 0;
    std::size_t wrong_sign = 0, below_exact = 0;
};

// Compares the stored field with the twin (in SNORM steps) and the exact transform (voxels).
FieldErrors compare_field(const std::vector<glm::i16vec2>& gpu,
                          const std::vector<std::uint8_t>& classes, std::uint32_t n,
                          glm::ivec3 origin) {
    const auto twin = world::barrier_transform_cpu(classes, n, origin);
    const auto exact = world::barrier_exact_distances(classes, n);
    const float scale = 2.0f / float(n);  // voxel / range
    const float range_voxels = float(n / 2);
    const float lsb_voxels = range_voxels / shd::BARRIER_SNORM_STEPS;
    FieldErrors e;
    double sum = 0.0;
    for (std::size_t i = 0; i < gpu.size(); ++i)
        for (int c = 0; c < 2; ++c) {
            const int stored = gpu[i][c];
            e.max_twin_lsb = std::max(e.max_twin_lsb,
                                      std::abs(stored - world::barrier_snorm16(twin[i][c], scale)));
            const float voxels =
                float(std::max(stored, -32767)) / shd::BARRIER_SNORM_STEPS * range_voxels;
            const float truth = std::clamp(exact[i][c], -range_voxels, range_voxels);
            const double err = std::abs(double(voxels) - truth);
            e.max_exact = std::max(e.max_exact, err);
            sum += err;
            const bool inside =
                (classes[i] & (c == 0 ? shd::BARRIER_DANGEROUS : shd::BARRIER_DEADLY)) != 0;
            if (inside != (stored < 0)) ++e.wrong_sign;
            // Every site the transform offers is a real voxel of its set: never nearer than
            // the exact distance, up to the quantisation.
            if (std::abs(voxels) < std::abs(truth) - lsb_voxels) ++e.below_exact;
        }
    e.mean_exact = sum / (2.0 * double(gpu.size()));
    return e;
}

class BarrierFieldGpu : public test::GpuTest {
protected:
    void check_seed(std::uint32_t n, const test::NamedPattern& p) {
        SCOPED_TRACE(p.name);
        world::BarrierSettings s;
        s.resolution = n;
        const glm::ivec3 origin(-int(n) / 2 + 3, -7, 11);
        const auto classes = test::pattern_classes(p.pattern, n);
        test::PatternSources sources(ctx(), classes, n, origin, s.voxel_m);
        test::BarrierRunner runner(ctx(), s);
        runner.frame(test::camera_for_box(origin, n, s.voxel_m), sources.classification_volume,
                     sources.occupancy_or_null());
        ASSERT_EQ(runner.field().box().origin_voxel, origin);
        ASSERT_EQ(runner.classes(), classes) << "the seed reproduces the pattern exactly";
        const FieldErrors e = compare_field(runner.field_texels(), classes, n, origin);
        std::printf("barrier %u^3 %-17s vs exact: max %.4f mean %.5f voxels; vs twin %d LSB\n", n,
                    p.name.c_str(), e.max_exact, e.mean_exact, e.max_twin_lsb);
        // The same sites are chosen (their distances are exact integers); the square root
        // (GLSL: 3 ulp) and the SNORM conversion may round the other way: 1 step.
        EXPECT_LE(e.max_twin_lsb, 1);
        EXPECT_EQ(e.wrong_sign, 0u);
        EXPECT_EQ(e.below_exact, 0u);
        const float lsb_voxels = float(n / 2) / shd::BARRIER_SNORM_STEPS;
        EXPECT_LE(e.max_exact, max_error_bound(p.name) + lsb_voxels);
        EXPECT_LE(e.mean_exact, mean_error_bound + lsb_voxels);
    }
};

TEST_F(BarrierFieldGpu, EverySeedAt64AgainstTwinAndExact) {
    for (const auto& p : test::transform_patterns(64)) check_seed(64, p);
}

// The talk's 128^3 on the seeds whose errors grow with the box: large surfaces and blobs.
TEST_F(BarrierFieldGpu, TalkSizeSpheresAndBlobs) {
    for (const auto& p : test::transform_patterns(128))
        if (p.name == "spheres" || p.name == "many small blobs") check_seed(128, p);
}

// Empty and full boxes saturate: no interface within the box means at least the range.
TEST_F(BarrierFieldGpu, EmptyAndFullSaturate) {
    const std::uint32_t n = 16;
    world::BarrierSettings s;
    s.resolution = n;
    for (const auto& p : test::transform_patterns(n)) {
        if (p.name != "empty" && p.name != "full") continue;
        const auto classes = test::pattern_classes(p.pattern, n);
        test::PatternSources sources(ctx(), classes, n, glm::ivec3(0), 1.0f);
        test::BarrierRunner runner(ctx(), s);
        runner.frame(test::camera_for_box(glm::ivec3(0), n, 1.0f), sources.classification_volume,
                     nullptr);
        const int expected = p.name == "empty" ? 32767 : -32767;
        for (const glm::i16vec2& t : runner.field_texels()) {
            ASSERT_EQ(std::max<int>(t.x, -32767), expected) << p.name;
            ASSERT_EQ(std::max<int>(t.y, -32767), expected) << p.name;
        }
    }
}

}  // namespace
}  // namespace brume
