// Down-sampling a fine fog source to a model's lattice (talk: "down sampled to 16 meter
// voxels"). Lattice point i stands for the coarse voxel centred on it (lattice units:
// model-space position minus the origin, over the voxel size):
//
// - density: the mean of the fine density over the coarse voxel, computed from the exact
//   overlap of every fine box with it, so the lattice's mass (sum of values times the voxel
//   volume, which is also the integral of its trilinear reconstruction) equals the source's
//   up to float rounding;
// - signed distance: recomputed at the coarse resolution from the fine interface. Each
//   coarse voxel is cut into s^3 sub-voxels (s odd, up to 5), each marked holding fog (some
//   fine box with density > 0 overlaps it) and solid (fog covers all of it); an exact
//   Euclidean distance transform of the sub-voxel centres (Felzenszwalb & Huttenlocher) gives
//   the distance to the nearest fog sub-voxel outside and to the nearest not-solid one inside.
//   Converting to a bound of the true distance costs at most sqrt(3)/s voxels, and a margin of
//   sqrt(3)/2 voxels (the farthest a trilinear blend of a 1-Lipschitz function's samples can
//   exceed it) makes the filtered field a lower bound of the true signed distance
//   everywhere: a march stepping by it never skips fog. It is at most
//   (sqrt(3)/2 + sqrt(3)/s) voxels below the truth (FogDownsample::distance_bound).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "assets/bake_progress.h"
#include "assets/fine_volume.h"
#include "voxel/fog_tile.h"

namespace brume::assets {

// Models larger than this are refused before anything is allocated: 2^23 lattice points
// (about 200^3, 3.2 km at the default 16 m) and 1024 along an axis; the sub-voxel grid of
// the distance transform is kept under 2^23 cells by lowering s.
struct DownsampleLimits {
    static constexpr std::uint64_t max_lattice_points = 1ull << 23;
    static constexpr std::uint32_t max_points_per_axis = 1024;
    static constexpr std::uint64_t max_subcells = 1ull << 23;
};

struct Lattice {
    voxel::TileGrid grid;
    glm::uvec3 points{0};  // grid.lattice_points()
    double voxel_size = 0.0;
    glm::dvec3 origin{0.0};       // model-space position of point 0
    std::vector<float> density;   // per point, x fastest
    std::vector<float> distance;  // metres, unclamped

    std::size_t index(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
        return (std::size_t(z) * points.y + y) * points.x + x;
    }
};

struct FogDownsample {
    Lattice lattice;
    double source_mass = 0.0;       // sum of fine density x box volume (m^3)
    double lattice_mass = 0.0;      // sum of lattice densities x voxel volume
    std::uint32_t subdivision = 1;  // s
    double distance_bound = 0.0;    // metres the stored distance may be below the truth
};

// The lattice a source needs at `voxel_size`, checked against DownsampleLimits (throws
// brume::Error naming the size and the limit).
Lattice plan_lattice(const FineVolume& source, double voxel_size);

FogDownsample downsample(const FineVolume& source, double voxel_size, Progress* progress);

}  // namespace brume::assets
