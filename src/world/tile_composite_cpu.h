// The CPU twin of the tile composite (shaders/world/tile_composite.comp): the same world
// texel positions and the same combination of instances (shared/world_volume.h), each
// instance's model sampled through voxel::FogModelField, the one CPU definition of a
// model's field (the GPU reads the same tiles from the model atlas). Its output is what the
// staging volume holds before the runtime block compression.
#pragma once

#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "shared/world_volume.h"
#include "voxel/fog_model_field.h"
#include "world/world_update.h"

namespace brume::world {

// One tile's texels before encoding (16^3, x fastest): field = (distance u, density u,
// k u), material = (albedo, material id a), each in [0, 1] as the layers store them.
struct CompositeTile {
    std::vector<glm::vec3> field;
    std::vector<glm::vec4> material;
};

// The composite of `instances` (in the order the write lists them) into the tile of
// `cell`; fields[i] is the model of instances[i].
CompositeTile composite_tile_cpu(const shd::GpuWorldVolume& world, glm::uvec3 cell,
                                 std::span<const InstanceRecord* const> instances,
                                 std::span<const voxel::FogModelField* const> fields);

}  // namespace brume::world
