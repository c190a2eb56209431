// The barrier's CPU side: the exact transform against brute force, the transform against its
// plain search, the box's snapping and its checks, the SNORM quantisation and the ground
// fog's shape.
#include <bit>
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "barrier/barrier_fixtures.h"
#include "brume/error.h"
#include "support/test_files.h"
#include "world/barrier_cpu.h"
#include "world/barrier_field.h"

namespace brume {
namespace shd {
namespace {

// The plain search over one level's inputs (barrier_plain_search_body.h).
struct PlainSearch {
    std::span<const std::uint8_t> classes;  // level 0's sites, when `from_classes`
    const std::vector<uvec4>* sites = nullptr;
    const std::vector<uvec4>* nearest = nullptr;
    std::uint32_t sites_edge = 0, nearest_edge = 0;
    bool from_classes = false;

    static std::size_t index(ivec3 q, std::uint32_t edge) {
        return (std::size_t(q.z) * edge + std::size_t(q.y)) * edge + std::size_t(q.x);
    }
    uvec4 br_barrier_sites_in(ivec3 q) const {
        if (from_classes) return barrier_own_sites(classes[index(q, sites_edge)], uvec3(q));
        return (*sites)[index(q, sites_edge)];
    }
    uvec4 br_barrier_nearest_in(ivec3 q) const {
        if (!nearest) return uvec4(BARRIER_NO_SITE);
        return (*nearest)[index(q, nearest_edge)];
    }
#include "barrier/barrier_plain_search_body.h"
};

template <class F>
void for_each(std::uint32_t edge, F&& f) {
    for (std::uint32_t z = 0; z < edge; ++z)
        for (std::uint32_t y = 0; y < edge; ++y)
            for (std::uint32_t x = 0; x < edge; ++x) f(uvec3(x, y, z));
}

// barrier_transform_cpu's passes with the plain search: the signed distances in voxels.
std::vector<vec2> plain_transform(std::span<const std::uint8_t> classes, std::uint32_t n,
                                  ivec3 origin) {
    const auto levels = std::uint32_t(std::countr_zero(n / BARRIER_COARSEST));
    auto params_of = [&](std::uint32_t k) {
        BarrierLevelParams p{};
        p.level = uvec4(k, barrier_level_edge(n, k), barrier_level_edge(n, k + 1), n);
        p.origin = ivec4(origin, 0);
        return p;
    };
    std::vector<std::vector<uvec4>> sites(levels), nearest(levels + 1);
    for (std::uint32_t k = 1; k <= levels; ++k) {
        PlainSearch e{classes, k == 1 ? nullptr : &sites[k - 2],
                      nullptr, barrier_level_edge(n, k - 1),
                      0,       k == 1};
        const std::uint32_t edge = barrier_level_edge(n, k);
        sites[k - 1].resize(std::size_t(edge) * edge * edge);
        for_each(edge, [&](uvec3 q) {
            sites[k - 1][PlainSearch::index(ivec3(q), edge)] =
                e.barrier_reduce_voxel(q, params_of(k));
        });
    }
    {
        const std::uint32_t edge = barrier_level_edge(n, levels);
        PlainSearch e{classes, &sites[levels - 1], nullptr, edge, 0, false};
        nearest[levels].resize(std::size_t(edge) * edge * edge);
        for_each(edge, [&](uvec3 q) {
            nearest[levels][PlainSearch::index(ivec3(q), edge)] =
                e.barrier_coarse_voxel(q, params_of(levels));
        });
    }
    for (std::uint32_t k = levels; k-- > 0;) {
        const std::uint32_t edge = barrier_level_edge(n, k);
        PlainSearch e{classes, k == 0 ? nullptr : &sites[k - 1], &nearest[k + 1],
                      edge,    barrier_level_edge(n, k + 1),     k == 0};
        nearest[k].resize(std::size_t(edge) * edge * edge);
        for_each(edge, [&](uvec3 q) {
            nearest[k][PlainSearch::index(ivec3(q), edge)] =
                e.barrier_refine_voxel(q, params_of(k));
        });
    }
    PlainSearch e{classes, nullptr, &nearest[0], 0, n, false};
    std::vector<vec2> out(std::size_t(n) * n * n);
    for_each(n, [&](uvec3 v) {
        vec4 d2;
        e.barrier_jump_flood_voxel(v, n, 1, d2);
        const std::size_t i = PlainSearch::index(ivec3(v), n);
        out[i] = barrier_signed_voxels(classes[i], d2);
    });
    return out;
}

}  // namespace
}  // namespace shd

namespace {

// What keeps the transform cheap (shared/barrier_transform_body.h: level 0's sites as masks,
// only the sets a voxel is not in, searches that leave out blocks which cannot hold a nearer
// site) must not change a site it chooses: its distances equal the plain search's bit for
// bit, on every seed, with the box at three placements against the world's blocks.
TEST(BarrierCpu, TransformEqualsItsPlainSearch) {
    auto check = [](std::uint32_t n, const test::NamedPattern& p, glm::ivec3 origin) {
        SCOPED_TRACE(p.name + " at " + std::to_string(n) + "^3");
        const auto classes = test::pattern_classes(p.pattern, n);
        const auto plain = shd::plain_transform(classes, n, origin);
        const auto fast = world::barrier_transform_cpu(classes, n, origin);
        ASSERT_EQ(plain.size(), fast.size());
        std::size_t differ = 0;
        for (std::size_t i = 0; i < plain.size(); ++i)
            differ += std::memcmp(&plain[i], &fast[i], sizeof(glm::vec2)) != 0;
        EXPECT_EQ(differ, 0u);
    };
    for (const auto& p : test::transform_patterns(32))
        for (glm::ivec3 origin : {glm::ivec3(0), glm::ivec3(-13, -7, 11), glm::ivec3(5, -13, 2)})
            check(32, p, origin);
    for (const auto& p : test::transform_patterns(64))
        if (p.name == "spheres" || p.name == "many small blobs")
            check(64, p, glm::ivec3(3, -7, 11));
}

// Felzenszwalb-Huttenlocher is exact: against a search over every voxel of a 16^3 box, the
// squared distances are integers in double, so the only difference is the float of the
// final value (relative 6e-8 of at most 28 voxels): 1e-5 voxel.
TEST(BarrierCpu, ExactTransformEqualsBruteForce) {
    const std::uint32_t n = 16;
    for (const auto& p : test::transform_patterns(n)) {
        SCOPED_TRACE(p.name);
        const auto classes = test::pattern_classes(p.pattern, n);
        const auto exact = world::barrier_exact_distances(classes, n);
        for (std::uint32_t i = 0; i < classes.size(); ++i) {
            const glm::ivec3 v(int(i % n), int(i / n % n), int(i / (n * n)));
            for (int c = 0; c < 2; ++c) {
                const std::uint32_t bit = c == 0 ? shd::BARRIER_DANGEROUS : shd::BARRIER_DEADLY;
                const bool inside = (classes[i] & bit) != 0;
                double best = INFINITY;
                for (std::uint32_t j = 0; j < classes.size(); ++j) {
                    if (((classes[j] & bit) != 0) == inside) continue;
                    const glm::ivec3 u(int(j % n), int(j / n % n), int(j / (n * n)));
                    const glm::ivec3 d = u - v;
                    best = std::min(best, double(d.x * d.x + d.y * d.y + d.z * d.z));
                }
                const double expected = inside ? 0.5 - std::sqrt(best) : std::sqrt(best) - 0.5;
                if (std::isinf(expected))
                    ASSERT_EQ(exact[i][c], float(expected));
                else
                    ASSERT_NEAR(exact[i][c], expected, 1e-5) << "voxel " << i << " channel " << c;
            }
        }
    }
}

// The box snaps to whole voxels: the camera lies in voxel N / 2, and sub-voxel motion moves
// nothing.
TEST(BarrierCpu, BoxSnapsToWholeVoxels) {
    world::BarrierSettings s;
    const world::BarrierBox a = world::barrier_box_around(s, {10.2f, -3.7f, 0.01f}, "barrier");
    EXPECT_EQ(a.origin_voxel, glm::ivec3(10 - 64, -4 - 64, 0 - 64));
    EXPECT_EQ(a.range_m, 64.0f);  // the talk's +-64 m
    const world::BarrierBox b = world::barrier_box_around(s, {10.9f, -3.01f, 0.99f}, "barrier");
    EXPECT_EQ(b.origin_voxel, a.origin_voxel);
    s.voxel_m = 2.0f;
    s.resolution = 32;
    const world::BarrierBox c = world::barrier_box_around(s, {-0.5f, 3.0f, 5.0f}, "barrier");
    EXPECT_EQ(c.origin_voxel, glm::ivec3(-1 - 16, 1 - 16, 2 - 16));
    EXPECT_EQ(c.range_m, 32.0f);
}

TEST(BarrierCpu, BadSettingsAndCameraNameTheField) {
    auto settings_error = [](world::BarrierSettings s) {
        try {
            world::check_barrier_settings(s, "barrier");
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    world::BarrierSettings s;
    s.resolution = 100;
    EXPECT_NE(settings_error(s).find("barrier.resolution: 100"), std::string::npos);
    s.resolution = 512;
    EXPECT_NE(settings_error(s).find("barrier.resolution: 512"), std::string::npos);
    s = {};
    s.voxel_m = NAN;
    EXPECT_NE(settings_error(s).find("barrier.voxel_m"), std::string::npos);
    s = {};
    s.inside_density = 0.0f;
    EXPECT_NE(settings_error(s).find("barrier.inside_density"), std::string::npos);
    s = {};
    s.solid_occupancy = 1.5f;
    EXPECT_NE(settings_error(s).find("barrier.solid_occupancy"), std::string::npos);
    s = {};
    for (glm::vec3 camera :
         {glm::vec3(NAN, 0, 0), glm::vec3(0, INFINITY, 0), glm::vec3(0, 0, 2.0e6f)}) {
        try {
            world::barrier_box_around(s, camera, "barrier");
            ADD_FAILURE() << "camera accepted";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("barrier.camera_position"), std::string::npos)
                << e.what();
        }
    }
}

// The quantisation: R16G16_SNORM over +-range, rounded to nearest, so the stored distance is
// within half a step (range / 32767 / 2: 0.98 mm for the talk's 64 m) of the computed one.
TEST(BarrierCpu, SnormQuantisation) {
    const float scale = 1.0f / 64.0f;  // 1 m voxels, 64 m range
    for (float voxels = -70.0f; voxels <= 70.0f; voxels += 0.137f) {
        const float stored = float(world::barrier_snorm16(voxels, scale)) / 32767.0f * 64.0f;
        const float expected = std::clamp(voxels, -64.0f, 64.0f);
        EXPECT_LE(std::abs(stored - expected), 0.5f * 64.0f / 32767.0f + 1e-6f) << voxels;
    }
    EXPECT_EQ(world::barrier_snorm16(1e15f, scale), 32767);
    EXPECT_EQ(world::barrier_snorm16(-1e15f, scale), -32767);
}

// Ground fog in the shroud: inside the fog over flat ground the field is the height above
// the ground (less half a voxel, negative), so the density falls as exp(-height / h); at
// the fog's top surface the nearest interface is above and it vanishes; outside it is 0.
TEST(BarrierCpu, GroundFogShape) {
    const std::uint32_t n = 32;
    // Ground for y < 4, fog from the ground up to y = 20, air above.
    const auto classes = test::pattern_classes(
        [](glm::ivec3 v) -> std::uint32_t {
            if (v.y < 4) return shd::BARRIER_GEOMETRY;
            return v.y < 20 ? shd::BARRIER_DANGEROUS : 0u;
        },
        n);
    const auto field = world::barrier_transform_cpu(classes, n, glm::ivec3(0));
    auto d = [&](int y) { return field[(16 * std::size_t(n) + std::size_t(y)) * n + 16].x; };
    const float h = 2.0f;
    float previous = 2.0f;
    for (int y = 4; y < 11; ++y) {  // the lower half of the fog: the ground is nearest
        const float density = shd::barrier_ground_fog(d(y), d(y + 1), 1.0f, h);
        const float height = float(y - 4) + 0.5f;  // above the ground's surface
        EXPECT_NEAR(density, std::exp(-height / h), 1e-5f) << y;
        EXPECT_LT(density, previous);
        previous = density;
    }
    // y = 11 is as far from the ground as from the top (d(12) = d(11)): the layer ends there.
    for (int y = 12; y < 20; ++y)  // the upper half: the fog's top is nearest, no ground fog
        EXPECT_EQ(shd::barrier_ground_fog(d(y), d(y + 1), 1.0f, h), 0.0f) << y;
    for (int y = 20; y < 31; ++y)  // outside the fog
        EXPECT_EQ(shd::barrier_ground_fog(d(y), d(y + 1), 1.0f, h), 0.0f) << y;
}

}  // namespace
}  // namespace brume
