// The world volume's GPU resources (talk: "World Volume", "Models and Instances"):
//   - the indirection: an R16_UINT 3D image over the cells (15-bit tile address, 1-bit empty
//     flag), uploaded through the frames-in-flight ring when the CPU side changed it;
//   - the world tile atlas: a 3D arrangement of 16^3 tiles (settings.atlas_tiles slots) in
//     the talk's three block-compressed layers: BC1 distance (scalar encoding), BC5 density
//     and extinction, BC3 scatter albedo and a material id (noise type and danger class;
//     encodings: shared/world_volume.h);
//   - the fog model tile atlas: the runtime cache of the model tiles the instances need
//     (BC1 distance, BC4 density), slots assigned as ModelTileLoads arrive, the least
//     recently used slot reused when the atlas is full, and per-model tile tables (each
//     model tile's slot, or its one value when empty or uniform) in a storage buffer.
// Everything is a gpu::Image or gpu::Buffer, so it appears in Context::memory_report(); a
// buffer that grows retires its old self through the ring (a frame in flight may read it).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "brume/fog_world.h"
#include "brume/gpu_resources.h"
#include "core/frame_ring.h"
#include "gpu/recorder.h"
#include "shared/world_volume.h"
#include "world/world_update.h"

namespace brume::world {

// Model tile slots by default: 512 tiles of 16^3 texels at 1 B per texel (BC1 + BC4) is
// 2 MiB, the compressed tiles of some twenty models of a few hundred metres.
inline constexpr std::uint32_t default_model_atlas_tiles = 512;

// Tiles per axis of an atlas of `count` slots: a cube as near as whole tiles allow, so that
// no axis of the 3D image outgrows the device's limit before the others.
glm::uvec3 atlas_shape(std::uint32_t count);

// The sampling function's and the composite's constants of a world of these settings (what
// WorldAtlas::constants() holds), for a CPU build of the same world (the reference renderer).
shd::GpuWorldVolume world_volume_constants(const WorldVolumeSettings& settings);

// A model tile a tile write reads: which write and instance need it (for messages).
struct ModelTileNeed {
    std::uint32_t model = 0;  // ModelRecord::index
    std::uint64_t tile = 0;
    std::uint32_t write = 0;     // index into WorldFrameUpdate::writes
    std::uint32_t instance = 0;  // index into WorldFrameUpdate::instances
};

// Where this frame's new model tiles go, decided before anything is recorded.
struct ModelAtlasPlan {
    struct Placement {
        std::uint32_t load = 0;  // index into WorldFrameUpdate::loads
        std::uint32_t slot = 0;
    };
    std::vector<Placement> placements;
    std::vector<std::uint64_t> touched;  // keys of resident tiles this frame reads or loads
    std::uint64_t hits = 0;              // loads of tiles already resident
};

// Counters of the model tile atlas since it was created.
struct ModelAtlasStats {
    std::uint64_t hits = 0;       // loads of a tile already resident
    std::uint64_t loads = 0;      // tiles copied into a slot
    std::uint64_t evictions = 0;  // resident tiles whose slot a load took
    std::uint32_t resident = 0;   // slots in use now
};

class WorldAtlas {
public:
    // Throws brume::Error for settings check_world_settings refuses, a model atlas of 0 or
    // more than max_atlas_tiles slots, or an atlas larger than the device's 3D images.
    WorldAtlas(gpu::Context& context, core::FrameRing& ring, const WorldVolumeSettings& settings,
               std::uint32_t model_atlas_tiles = default_model_atlas_tiles);

    const WorldVolumeSettings& settings() const { return settings_; }
    // The sampling function's and the composite's constants (shared/world_volume.h).
    const shd::GpuWorldVolume& constants() const { return constants_; }
    glm::uvec3 atlas_tiles() const { return glm::uvec3(constants_.atlas_tiles); }
    glm::uvec3 model_atlas_tiles() const { return model_tiles_per_axis_; }
    std::uint32_t model_atlas_capacity() const { return std::uint32_t(slots_.size()); }

    gpu::Image& indirection() { return indirection_; }
    gpu::Image& distance_layer() { return distance_; }
    gpu::Image& density_layer() { return density_; }
    gpu::Image& material_layer() { return material_; }
    gpu::Image& model_distance() { return model_distance_; }
    gpu::Image& model_density() { return model_density_; }
    gpu::Buffer& model_buffer() { return model_buffer_; }
    gpu::Buffer& model_tile_table() { return table_buffer_; }

    // Checks the frame's models, loads and indirection and decides where each new model tile
    // goes: a free slot, else the least recently used one that no write of this frame reads.
    // `needs` are the model tiles this frame's writes read. Throws brume::Error naming the
    // load, tile, model, cell or write at fault (a load of a tile that is not compressed, a
    // tile a write needs that is neither resident nor loaded, more new tiles than free and
    // evictable slots, an indirection of the wrong size or pointing past the atlas); changes
    // nothing.
    ModelAtlasPlan plan(const WorldFrameUpdate& update, std::span<const ModelTileNeed> needs) const;
    // Applies a plan from plan() of the same update: records each load's copy into its slot,
    // the tile tables and model records when they changed, and the indirection when
    // update.indirection_changed.
    void record(gpu::Recorder& rec, const WorldFrameUpdate& update, const ModelAtlasPlan& plan);

    // The slot holding tile `tile` of model `model`, if resident.
    std::optional<std::uint32_t> model_slot(std::uint32_t model, std::uint64_t tile) const;
    const ModelAtlasStats& stats() const { return stats_; }

    // Bytes of the three layers and of the indirection (what memory_report lists for them).
    std::uint64_t layer_bytes() const;
    std::uint64_t indirection_bytes() const;

private:
    struct ModelState {
        const voxel::FogModelHeader* header = nullptr;
        const std::vector<voxel::TileEntry>* tiles = nullptr;
        std::uint32_t table_offset = 0;
    };
    struct Slot {
        std::uint64_t key = 0;  // model << 40 | tile, valid when `used`
        bool used = false;
        std::uint64_t last_used = 0;  // frame number
    };
    const ModelState* model_state(std::uint32_t index) const;
    bool models_changed(std::span<const ModelRecord> models) const;
    void rebuild_tables(std::span<const ModelRecord> models);

    gpu::Context& context_;
    core::FrameRing& ring_;
    WorldVolumeSettings settings_;
    shd::GpuWorldVolume constants_{};
    glm::uvec3 model_tiles_per_axis_{1u};

    gpu::Image indirection_;
    gpu::Buffer indirection_upload_;  // device copy source of the indirection, ring-filled
    gpu::Image distance_, density_, material_;
    gpu::Image model_distance_, model_density_;
    gpu::Buffer model_upload_;  // this frame's loaded payloads, distance then density
    gpu::Buffer model_buffer_;  // GpuWorldModel per model index
    gpu::Buffer table_buffer_;  // uvec4 per model tile (shared/world_volume.h)

    std::vector<ModelState> models_;  // by ModelRecord::index
    std::vector<glm::uvec4> table_;   // the tile table as uploaded
    std::vector<shd::GpuWorldModel> model_records_;
    bool tables_dirty_ = true;                  // the whole table and the records to upload
    std::vector<std::uint64_t> dirty_entries_;  // else only these entries
    std::vector<Slot> slots_;
    std::unordered_map<std::uint64_t, std::uint32_t> slot_of_;
    ModelAtlasStats stats_;
};

// Makes `buffer` hold at least `bytes` (twice its size when it grows, so that it settles at
// the largest frame's need); the old buffer is retired through the ring, since a frame in
// flight may still read it. Its contents are not kept.
void grow_buffer(gpu::Context& context, core::FrameRing& ring, gpu::Buffer& buffer,
                 std::uint64_t bytes, const char* name, VkBufferUsageFlags usage);

// The key of a model tile in the model atlas.
inline std::uint64_t model_tile_key(std::uint32_t model, std::uint64_t tile) {
    return (std::uint64_t(model) << 40) | tile;
}

}  // namespace brume::world
