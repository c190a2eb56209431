// A fog model's source at its own (fine) resolution, whatever it came from (an OpenVDB grid,
// a procedural recipe): a set of axis-aligned boxes of constant density, visited in
// batches. The down-sampling (fog_downsample.h) needs nothing else: the mean of the density
// over a coarse voxel is the boxes' overlap with it, and the fog's interface is the boundary
// of the boxes with density above zero.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include <glm/glm.hpp>

namespace brume::assets {

struct FineBox {
    glm::dvec3 lo{0.0}, hi{0.0};  // model space, metres
    float density = 0.0f;         // > 0 (boxes without fog are not visited)
};

using FineBoxSink = std::function<void(const FineBox* boxes, std::size_t count)>;

struct FineVolume {
    std::string description;        // for the summary: what was read, and how
    double voxel_size = 0.0;        // the source's own resolution, metres
    glm::dvec3 lo{0.0}, hi{0.0};    // every box lies inside
    std::uint64_t voxel_count = 0;  // fine voxels with fog (tiles counted by their voxels)
    // Visits every box with density above zero, in batches; throws brume::Error on bad data.
    std::function<void(const FineBoxSink&)> visit;
};

}  // namespace brume::assets
