// A lattice cut into the model's sparse tiles (talk: "sparse 16^3 tiles with half voxel
// border", "tiles with uniform density stored as single value") and block-compressed:
//
// - distances are clamped to +-range (FOG_DISTANCE_RANGE_VOXELS voxels) and mapped to [0, 1]
//   (shaders/shared/fog_tile.h), then BC1-encoded with the scalar encoding, at_most: every
//   decoded texel is <= its source, so the stored distance stays a lower bound;
// - densities are divided by the model's largest (the density scale) and BC4-encoded;
// - a tile is empty when its density is 0 and its distance is +range everywhere (fog is at
//   least a range away), uniform when both layers are constant, compressed otherwise;
//   identical compressed tiles are stored once (a content hash, then a byte compare).
#pragma once

#include <vector>

#include "assets/bake_progress.h"
#include "assets/fog_downsample.h"
#include "voxel/fog_model_file.h"

namespace brume::assets {

struct BakedModel {
    voxel::FogModelHeader header;  // counts, offsets and stats filled
    std::vector<voxel::TileEntry> entries;
    std::vector<voxel::TilePayload> payloads;
};

// Tiles and encodes `lattice` (points == grid.lattice_points()).
BakedModel tile_lattice(const Lattice& lattice, Progress* progress);

// The texels of tile `tile` of `lattice` (16^3, x fastest): density and clamped distance.
void gather_tile(const Lattice& lattice, glm::uvec3 tile, float range, float* density,
                 float* distance);

}  // namespace brume::assets
