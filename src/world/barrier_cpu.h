// The barrier field on the CPU: the twin of each GPU pass (the same shared code,
// shaders/shared/barrier*_body.h, over every voxel) and the ground truth, an exact Euclidean
// distance transform (Felzenszwalb and Huttenlocher 2012: separable lower envelopes of
// parabolas, exact for squared distances between voxel centres). Used by the tests and the
// benchmark; the transform's twin runs on all cores (its voxels are independent, so its
// result does not depend on the threads), the seed's twin and the exact transform on one.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "shared/barrier.h"

namespace brume::world {

// A source volume as the seed reads it: texels x fastest, then y, then z.
template <class T>
struct BarrierCpuVolume {
    glm::ivec3 extent{0};
    std::span<const T> texels;
};

// The seed pass's twin: the class of every voxel (x fastest), from the classification's
// densities (dangerous, deadly) and the occupancy (ignored when params say there is none).
std::vector<std::uint8_t> barrier_seed_cpu(const shd::BarrierSeedParams& params,
                                           BarrierCpuVolume<glm::vec2> classification,
                                           BarrierCpuVolume<float> occupancy);

// The transform's twin (reduce, propagate, jump flood) for the box whose voxel 0 is world
// voxel `origin` (the pyramid is aligned to the world): per voxel the signed distances in
// voxels (x dangerous, y deadly) the GPU stores, before clamping and quantisation.
std::vector<glm::vec2> barrier_transform_cpu(std::span<const std::uint8_t> classes, std::uint32_t n,
                                             glm::ivec3 origin);

// The exact signed distances in voxels by the same definition (inside: 0.5 - the distance to
// the nearest voxel outside; outside: the distance to the nearest voxel inside - 0.5), +-inf
// where the other set is empty.
std::vector<glm::vec2> barrier_exact_distances(std::span<const std::uint8_t> classes,
                                               std::uint32_t n);

// The SNORM16 value the field stores for a distance in voxels (`scale` = voxel / range):
// rounded to nearest, as the field's quantisation is defined.
std::int16_t barrier_snorm16(float voxels, float scale);

}  // namespace brume::world
