#include "world/barrier_cpu.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <system_error>
#include <thread>

namespace brume::shd {
namespace {

std::size_t index_of(glm::ivec3 v, std::uint32_t n) {
    return (std::size_t(v.z) * n + std::size_t(v.y)) * n + std::size_t(v.x);
}

// The seed's body with its accessors as members.
struct SeedEvaluator {
    BarrierSeedParams seed{};
    world::BarrierCpuVolume<glm::vec2> classification;
    world::BarrierCpuVolume<float> occupancy;

    vec2 br_barrier_classification_texel(ivec3 t) const {
        const glm::ivec3 e = classification.extent;
        return classification
            .texels[(std::size_t(t.z) * std::size_t(e.y) + std::size_t(t.y)) * std::size_t(e.x) +
                    std::size_t(t.x)];
    }
    float br_barrier_occupancy_texel(ivec3 t) const {
        const glm::ivec3 e = occupancy.extent;
        return occupancy
            .texels[(std::size_t(t.z) * std::size_t(e.y) + std::size_t(t.y)) * std::size_t(e.x) +
                    std::size_t(t.x)];
    }

#include "shared/barrier_seed_body.h"
};

// The transform's body over one level's inputs, as each GPU pass binds them.
struct TransformEvaluator {
    std::span<const std::uint8_t> classes;  // when `from_classes`
    const std::vector<uvec4>* sites = nullptr;
    const std::vector<uvec4>* nearest = nullptr;
    const std::vector<uvec2>* neighbours = nullptr;  // level 0's refine
    std::uint32_t sites_edge = 0, nearest_edge = 0, resolution = 0;
    bool from_classes = false;

    uvec4 br_barrier_sites_in(ivec3 q) const {
        if (from_classes) return barrier_own_sites(classes[index_of(q, sites_edge)], uvec3(q));
        return (*sites)[index_of(q, sites_edge)];
    }
    uvec4 br_barrier_nearest_in(ivec3 q) const {
        if (!nearest) return uvec4(BARRIER_NO_SITE);
        return (*nearest)[index_of(q, nearest_edge)];
    }
    uint br_barrier_class_row_in(ivec3 v) const {
        uint row = 0u;
        for (int dx = 0; dx < 3; ++dx) {
            const ivec3 u = v + ivec3(dx - 1, 0, 0);
            const bool inside = glm::all(glm::greaterThanEqual(u, ivec3(0))) &&
                                glm::all(glm::lessThan(u, ivec3(int(sites_edge))));
            if (inside) row |= uint(classes[index_of(u, sites_edge)]) << (8 * dx);
        }
        return row;
    }
    // Not const: it calls a function of the body.
    uvec4 br_barrier_neighbours_in(ivec3 v) {
        return barrier_neighbour_sets((*neighbours)[index_of(v, resolution)], v, resolution);
    }

#include "shared/barrier_transform_body.h"
};

}  // namespace
}  // namespace brume::shd

namespace brume::world {

namespace {

using shd::index_of;
using shd::SeedEvaluator;
using shd::TransformEvaluator;
using shd::uvec2;
using shd::uvec3;
using shd::uvec4;
using shd::vec4;

template <class F>
void for_each_voxel(std::uint32_t edge, F&& f) {
    for (std::uint32_t z = 0; z < edge; ++z)
        for (std::uint32_t y = 0; y < edge; ++y)
            for (std::uint32_t x = 0; x < edge; ++x) f(uvec3(x, y, z));
}

// for_each_voxel on all cores, a z slice at a time: the transform's voxels are independent
// and each writes only its own output, so the result does not depend on the thread count or
// the schedule.
template <class F>
void for_each_voxel_parallel(std::uint32_t edge, const F& f) {
    std::atomic<std::uint32_t> next{0};
    const auto work = [&] {
        for (std::uint32_t z = next.fetch_add(1); z < edge; z = next.fetch_add(1))
            for (std::uint32_t y = 0; y < edge; ++y)
                for (std::uint32_t x = 0; x < edge; ++x) f(uvec3(x, y, z));
    };
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    const unsigned extra = edge < 16 ? 0u : std::min(cores, 64u) - 1u;
    std::vector<std::thread> threads;
    try {
        for (unsigned i = 0; i < extra; ++i) threads.emplace_back(work);
    } catch (const std::system_error&) {
        // Fewer threads than asked for: the ones running and this one finish the slices.
    }
    work();
    for (std::thread& t : threads) t.join();
}

// One axis of Felzenszwalb-Huttenlocher: g[i] = min_j (f[j] + (i - j)^2), over the entries
// of f that are finite (none: all infinite).
void lower_envelope(const std::vector<double>& f, std::vector<double>& g, std::vector<int>& v,
                    std::vector<double>& z) {
    const int n = int(f.size());
    const double inf = std::numeric_limits<double>::infinity();
    int k = -1;
    for (int q = 0; q < n; ++q) {
        if (!std::isfinite(f[std::size_t(q)])) continue;
        double s = -inf;
        while (k >= 0) {
            const int p = v[std::size_t(k)];
            s = ((f[std::size_t(q)] + double(q) * q) - (f[std::size_t(p)] + double(p) * p)) /
                (2.0 * q - 2.0 * p);
            if (s > z[std::size_t(k)]) break;
            --k;
        }
        ++k;
        v[std::size_t(k)] = q;
        z[std::size_t(k)] = k == 0 ? -inf : s;
        z[std::size_t(k) + 1] = inf;
    }
    if (k < 0) {
        std::fill(g.begin(), g.end(), inf);
        return;
    }
    int j = 0;
    for (int q = 0; q < n; ++q) {
        while (z[std::size_t(j) + 1] < double(q)) ++j;
        const int p = v[std::size_t(j)];
        g[std::size_t(q)] = double(q - p) * (q - p) + f[std::size_t(p)];
    }
}

// Squared distance (voxels^2) from each voxel to the nearest member of a set.
std::vector<double> squared_edt(const std::vector<bool>& member, std::uint32_t n) {
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> d(member.size());
    for (std::size_t i = 0; i < member.size(); ++i) d[i] = member[i] ? 0.0 : inf;
    std::vector<double> f(n), g(n), z(n + 1);
    std::vector<int> v(n);
    const std::size_t strides[3] = {1, n, std::size_t(n) * n};
    for (int axis = 0; axis < 3; ++axis) {
        const std::size_t stride = strides[axis];
        for (std::uint32_t a = 0; a < n; ++a)
            for (std::uint32_t b = 0; b < n; ++b) {
                // The line's first voxel: the two other axes at (a, b).
                const std::size_t other1 = strides[(axis + 1) % 3],
                                  other2 = strides[(axis + 2) % 3];
                const std::size_t base = a * other1 + b * other2;
                for (std::uint32_t i = 0; i < n; ++i) f[i] = d[base + i * stride];
                lower_envelope(f, g, v, z);
                for (std::uint32_t i = 0; i < n; ++i) d[base + i * stride] = g[i];
            }
    }
    return d;
}

}  // namespace

std::vector<std::uint8_t> barrier_seed_cpu(const shd::BarrierSeedParams& params,
                                           BarrierCpuVolume<glm::vec2> classification,
                                           BarrierCpuVolume<float> occupancy) {
    SeedEvaluator e;
    e.seed = params;
    e.classification = classification;
    e.occupancy = occupancy;
    const auto n = std::uint32_t(params.box_origin.w);
    std::vector<std::uint8_t> classes(std::size_t(n) * n * n);
    for_each_voxel(n, [&](uvec3 v) {
        classes[index_of(glm::ivec3(v), n)] = std::uint8_t(e.barrier_seed_class(v));
    });
    return classes;
}

std::vector<glm::vec2> barrier_transform_cpu(std::span<const std::uint8_t> classes, std::uint32_t n,
                                             glm::ivec3 origin) {
    const auto levels = std::uint32_t(std::countr_zero(n / shd::BARRIER_COARSEST));
    auto params_of = [&](std::uint32_t k) {
        shd::BarrierLevelParams p{};
        p.level =
            glm::uvec4(k, shd::barrier_level_edge(n, k), shd::barrier_level_edge(n, k + 1), n);
        p.origin = glm::ivec4(origin, 0);
        return p;
    };
    // reduce: sites[k - 1] is level k.
    std::vector<std::vector<uvec4>> sites(levels);
    for (std::uint32_t k = 1; k <= levels; ++k) {
        const shd::BarrierLevelParams p = params_of(k);
        const std::uint32_t edge = p.level.y;
        TransformEvaluator e;
        e.from_classes = k == 1;
        e.classes = classes;
        e.sites = k == 1 ? nullptr : &sites[k - 2];
        e.sites_edge = shd::barrier_level_edge(n, k - 1);
        sites[k - 1].resize(std::size_t(edge) * edge * edge);
        for_each_voxel_parallel(edge, [&](uvec3 q) {
            sites[k - 1][index_of(glm::ivec3(q), edge)] = e.barrier_reduce_voxel(q, p);
        });
    }
    // level 0's neighbour masks.
    std::vector<uvec2> neighbours(std::size_t(n) * n * n);
    {
        TransformEvaluator e;
        e.from_classes = true;
        e.classes = classes;
        e.sites_edge = n;
        for_each_voxel_parallel(n, [&](uvec3 v) {
            neighbours[index_of(glm::ivec3(v), n)] = e.barrier_neighbours_voxel(glm::ivec3(v));
        });
    }
    // propagate: exact at the top, refined down.
    std::vector<std::vector<uvec4>> nearest(levels + 1);
    {
        const shd::BarrierLevelParams p = params_of(levels);
        const std::uint32_t edge = p.level.y;
        TransformEvaluator e;
        e.sites = &sites[levels - 1];
        e.sites_edge = edge;
        nearest[levels].resize(std::size_t(edge) * edge * edge);
        for_each_voxel_parallel(edge, [&](uvec3 q) {
            nearest[levels][index_of(glm::ivec3(q), edge)] = e.barrier_coarse_voxel(q, p);
        });
    }
    for (std::uint32_t k = levels; k-- > 0;) {
        const shd::BarrierLevelParams p = params_of(k);
        const std::uint32_t edge = p.level.y;
        TransformEvaluator e;
        e.from_classes = k == 0;
        e.classes = classes;
        e.sites = k == 0 ? nullptr : &sites[k - 1];
        e.sites_edge = edge;
        e.nearest = &nearest[k + 1];
        e.nearest_edge = p.level.z;
        e.neighbours = &neighbours;
        e.resolution = n;
        nearest[k].resize(std::size_t(edge) * edge * edge);
        for_each_voxel_parallel(edge, [&](uvec3 q) {
            nearest[k][index_of(glm::ivec3(q), edge)] =
                k == 0 ? e.barrier_refine_seed_voxel(q, p) : e.barrier_refine_voxel(q, p);
        });
    }
    // jump flood, then the signed distances.
    TransformEvaluator e;
    e.nearest = &nearest[0];
    e.nearest_edge = n;
    std::vector<glm::vec2> out(std::size_t(n) * n * n);
    for_each_voxel_parallel(n, [&](uvec3 v) {
        const std::size_t i = index_of(glm::ivec3(v), n);
        out[i] =
            shd::barrier_signed_voxels(classes[i], e.barrier_jump_flood_voxel(v, n, 1, classes[i]));
    });
    return out;
}

std::vector<glm::vec2> barrier_exact_distances(std::span<const std::uint8_t> classes,
                                               std::uint32_t n) {
    const std::size_t count = std::size_t(n) * n * n;
    std::vector<glm::vec2> out(count);
    const std::uint32_t bits[2] = {shd::BARRIER_DANGEROUS, shd::BARRIER_DEADLY};
    for (int c = 0; c < 2; ++c) {
        std::vector<bool> inside(count), outside(count);
        for (std::size_t i = 0; i < count; ++i) {
            inside[i] = (classes[i] & bits[c]) != 0;
            outside[i] = !inside[i];
        }
        const std::vector<double> to_inside = squared_edt(inside, n);
        const std::vector<double> to_outside = squared_edt(outside, n);
        for (std::size_t i = 0; i < count; ++i)
            out[i][c] = inside[i] ? float(0.5 - std::sqrt(to_outside[i]))
                                  : float(std::sqrt(to_inside[i]) - 0.5);
    }
    return out;
}

std::int16_t barrier_snorm16(float voxels, float scale) {
    const float u = std::clamp(voxels * scale, -1.0f, 1.0f);
    return std::int16_t(std::lround(u * shd::BARRIER_SNORM_STEPS));
}

}  // namespace brume::world
