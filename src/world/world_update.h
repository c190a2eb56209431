// The contract between the world volume's CPU side (instances, the model tile cache, the
// tile allocator and the indirection: world_grid.h, model_tile_cache.h) and its GPU side
// (the model tile atlas, the tile composite and its runtime compression: world_atlas.h,
// tile_update_pass.h). Each frame the CPU side produces one WorldFrameUpdate; the GPU side
// records it.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "brume/fog_world.h"
#include "voxel/fog_model_file.h"

namespace brume::world {

// The indirection's texel (talk: "R16_uint: 15 bit tile address, 1 bit empty flag").
inline constexpr std::uint16_t indirection_empty_bit = 0x8000u;
inline constexpr std::uint16_t indirection_address_mask = 0x7fffu;
inline constexpr std::uint16_t indirection_empty = indirection_empty_bit;  // no fog, no tile

// A model as the GPU side needs it: its header and tile table (shared, immutable once
// loaded), identified by a small index that stays valid while any instance uses it.
struct ModelRecord {
    std::uint32_t index = 0;
    const voxel::FogModelHeader* header = nullptr;
    const std::vector<voxel::TileEntry>* tiles = nullptr;
    // Changes each time the index is given to another model (header null while free): a GPU
    // cache keyed by (index, tile) drops what it holds of an index whose generation changed.
    std::uint32_t generation = 0;
};

// A compressed model tile the GPU model atlas must hold before a tile write that needs it.
struct ModelTileLoad {
    std::uint32_t model = 0;                      // ModelRecord::index
    std::uint64_t tile = 0;                       // index in the model's tile table
    const voxel::TilePayload* payload = nullptr;  // resident in the CPU cache this frame
};

// A live instance as the GPU composite reads it.
struct InstanceRecord {
    std::uint32_t model = 0;         // ModelRecord::index
    glm::mat4 world_to_model{1.0f};  // world metres -> model metres (inverse of T R S)
    float scale = 1.0f;              // model metres -> world metres (distances)
    FogMaterial material;
};

// One world tile to (re)write: the cell it covers, the atlas slot, and the instances whose
// bounds touch the cell (indices into WorldFrameUpdate::instances).
struct TileWrite {
    glm::uvec3 cell{0u};
    std::uint16_t atlas_tile = 0;
    std::vector<std::uint32_t> instances;
};

struct WorldFrameUpdate {
    std::span<const ModelRecord> models;
    std::span<const InstanceRecord> instances;
    // Every compressed model tile this frame's writes read, each once (a GPU atlas that holds
    // one already skips it), before the writes: at most model_tile_loads_per_frame, except
    // that the frame's first write may need more alone. Payloads live until the next update.
    std::vector<ModelTileLoad> loads;
    std::vector<TileWrite> writes;  // at most tile_updates_per_frame, nearest the camera first
    // The whole indirection (cells.x * cells.y * cells.z texels, x fastest, then y, then z),
    // to upload when `indirection_changed`.
    std::span<const std::uint16_t> indirection;
    bool indirection_changed = false;
};

}  // namespace brume::world
