// Re-centring: the box follows the camera by whole voxels and is regenerated each frame;
// at fixed world points whose nearest interfaces lie inside every box, the field must not
// change from frame to frame beyond its quantisation, so nothing pops as the camera moves.
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "barrier/barrier_gpu.h"
#include "world/barrier_cpu.h"

namespace brume {
namespace {

// Fog fixed in the world (world voxel coordinates, 1 m): a dangerous sphere, a deadly one
// half inside it, and a handful of small blobs.
std::uint32_t world_fog(glm::ivec3 w) {
    const glm::vec3 p = glm::vec3(w) + 0.5f;
    if (glm::length(p - glm::vec3(-5.0f, 0.0f, 4.0f)) < 5.0f) return test::deadly_fog;
    if (glm::length(p - glm::vec3(3.0f, 2.0f, -4.0f)) < 9.0f) return shd::BARRIER_DANGEROUS;
    if ((w.x * 7 + w.y * 13 + w.z * 3) % 97 == 0 && glm::length(p) < 18.0f && std::abs(w.y) < 3)
        return shd::BARRIER_DANGEROUS;
    return 0u;
}

class BarrierRecentreGpu : public test::GpuTest {};

TEST_F(BarrierRecentreGpu, FieldAtFixedWorldPointsIsStable) {
    const std::uint32_t n = 64;
    world::BarrierSettings s;
    s.resolution = n;
    // The source covers the world from -64 to 64 m at 1 m, aligned with the world's voxels.
    const int half = 64;
    std::vector<std::uint8_t> classes(std::size_t(2 * half) * 2 * half * 2 * half);
    for (int z = 0; z < 2 * half; ++z)
        for (int y = 0; y < 2 * half; ++y)
            for (int x = 0; x < 2 * half; ++x)
                classes[(std::size_t(z) * 2 * half + y) * 2 * half + x] =
                    std::uint8_t(world_fog(glm::ivec3(x, y, z) - half));
    test::PatternSources sources(ctx(), classes, 2 * half, glm::ivec3(-half), 1.0f);
    test::BarrierRunner runner(ctx(), s);

    // The points: world voxels within 20 m of the fog, inside every box along the path, whose
    // nearest interfaces are inside every box too (checked: their exact distances agree).
    struct Frame {
        glm::ivec3 origin;
        std::vector<glm::i16vec2> field;
        std::vector<glm::vec2> exact;
    };
    std::vector<Frame> frames;
    std::set<std::array<int, 3>> origins;
    for (int f = 0; f < 12; ++f) {
        const glm::vec3 camera =
            glm::vec3(0.2f, 0.1f, -0.3f) + float(f) * glm::vec3(0.7f, 0.3f, -0.45f);
        runner.frame(camera, sources.classification_volume, nullptr);
        Frame fr;
        fr.origin = runner.field().box().origin_voxel;
        fr.field = runner.field_texels();
        fr.exact = world::barrier_exact_distances(runner.classes(), n);
        origins.insert({fr.origin.x, fr.origin.y, fr.origin.z});
        frames.push_back(std::move(fr));
    }
    ASSERT_GE(origins.size(), 6u) << "the path must move the box";

    const float range = float(n / 2);
    const float lsb = range / shd::BARRIER_SNORM_STEPS;
    std::size_t compared = 0, changed = 0;
    int max_change = 0;
    for (std::size_t f = 1; f < frames.size(); ++f) {
        const Frame &a = frames[f - 1], &b = frames[f];
        for (int z = -20; z <= 20; ++z)
            for (int y = -20; y <= 20; ++y)
                for (int x = -20; x <= 20; ++x) {
                    const glm::ivec3 w(x, y, z);
                    if (glm::length(glm::vec3(w)) > 20.0f) continue;
                    const glm::ivec3 va = w - a.origin, vb = w - b.origin;
                    const std::size_t ia = (std::size_t(va.z) * n + va.y) * n + va.x;
                    const std::size_t ib = (std::size_t(vb.z) * n + vb.y) * n + vb.x;
                    for (int c = 0; c < 2; ++c) {
                        // The exact distances do not depend on the box here.
                        ASSERT_EQ(a.exact[ia][c], b.exact[ib][c])
                            << "world voxel " << x << "," << y << "," << z;
                        const int change = std::abs(int(a.field[ia][c]) - int(b.field[ib][c]));
                        ++compared;
                        changed += change > 1;
                        max_change = std::max(max_change, change);
                    }
                }
    }
    std::printf(
        "barrier re-centring: %zu values at fixed world points over 11 moves; %zu changed "
        "by more than 1 step (max %d steps = %.4f m)\n",
        compared, changed, max_change, double(max_change) * lsb);
    // The pyramid's blocks are aligned to the world (shared/barrier.h), so the transform
    // makes the same choices in every box that holds the same fog around a point: the stored
    // values agree up to the SNORM conversion's rounding (1 step, 1 mm), approximate or not.
    EXPECT_LE(max_change, 1);
    EXPECT_EQ(changed, 0u);
}

}  // namespace
}  // namespace brume
