// The world volume's CPU management (talk: "World Volume: managed on the CPU; indirection
// texture updated once a frame; allocate and free tiles during the indirection update;
// schedule GPU update for dirty tiles; reuse identical uniform tiles"):
//
// - the indirection, one R16_UINT texel per cell: a 15-bit atlas tile address, or the empty
//   bit (no fog within the models' distance range: the cell has no tile);
// - the tile allocator: atlas slots handed out from a free list (a stack of slot numbers, so
//   any order of frees leaves every free slot usable: slots are all one size) and, per
//   distinct uniform value, one shared slot counted by the cells that read it;
// - a spatial index (the instances whose bounds touch each cell), which gives both the cells
//   an instance change makes dirty (its old and new bounds) and each TileWrite's instances;
// - each frame, the dirty cells nearest the camera first: classified, their slots changed,
//   and at most tile_updates_per_frame TileWrites for the GPU composite. A cell is written
//   only when every compressed model tile its instances read is resident in the model tile
//   cache (else its loads are asked for and it keeps its old content), and its tiles are in
//   that frame's loads (at most model_tile_loads_per_frame, except that the frame's first
//   write may need more alone, or a cell needing that many would never be written).
//
// What a cell holds, decided from its instances' model tiles (classify_cell):
// - empty: every instance touching it reads only empty model tiles there (no density, and
//   fog at least the model's distance range away), or none touches it;
// - uniform: all three layers provably hold one value everywhere in the cell: one instance's
//   lattice covers the whole cell with uniform model tiles of one (density, distance), and
//   every other instance touching it reads only empty tiles there, whose distance (at least
//   its range) does not go below that one. Then distance (the model's times the scale),
//   density and extinction (the density times the material's) and albedo, noise type and
//   danger class (the material's) are constant, and the key of the shared slot is those inputs
//   exactly (density, world distance, the whole material), so equal keys are equal tiles whatever
//   the GPU's encoding. Two instances overlapping in uniform tiles are composited, not shared.
// - composited: anything else: a tile of its own, written by the GPU composite.
//
// A full atlas: a cell that needs a slot takes the one of the allocated cell farthest from
// the camera (farther than itself) whose release frees one; that cell reads as empty and
// stays dirty, so it returns when room frees up. The warning is said once.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include <glm/glm.hpp>

#include "brume/fog_world.h"
#include "world/fog_instances.h"
#include "world/model_tile_cache.h"
#include "world/world_update.h"

namespace brume::world {

// The inputs of a uniform cell's composite, as bit patterns: density, world distance (m),
// albedo (3), extinction, noise type, noise scale, noise strength, danger class.
using UniformKey = std::array<std::uint32_t, 10>;

struct UniformKeyHash {
    std::size_t operator()(const UniformKey& k) const;
};

enum class CellContent : std::uint8_t { empty, uniform, composited };

struct CellClass {
    CellContent content = CellContent::empty;
    UniformKey key{};  // uniform
};

// What `cell` holds given the instances touching it (slots of `instances`). `needed` receives
// the compressed model tiles a composite reads (ModelTileCache::key), sorted, each once.
CellClass classify_cell(const WorldVolumeSettings& settings, glm::uvec3 cell,
                        std::span<const std::uint32_t> touching, const FogInstances& instances,
                        const ModelTileCache& cache, std::vector<std::uint64_t>& needed);

class WorldGrid {
public:
    using WarningSink = std::function<void(const std::string&)>;
    enum class Holds : std::uint8_t { nothing, own, shared };

    WorldGrid(const WorldVolumeSettings& settings, WarningSink warn);

    // An instance's cells changed (spawned, moved, re-materialed, removed): the spatial index
    // follows, and the cells of both boxes are dirty.
    void apply(const InstanceChange& change);
    // Everything dirty again (tests; a device lost by the GPU side).
    void mark_all_dirty();

    // The frame, after the cache's begin_frame(): fills `out`'s loads, writes and indirection
    // (models and instances are the caller's). Linear in the dirty cells to pick the nearest,
    // then in those examined (at most 8 per write of the budget); nothing when nothing changed.
    void update(glm::vec3 camera, const FogInstances& instances, ModelTileCache& cache,
                WorldFrameUpdate& out);

    std::span<const std::uint16_t> indirection() const { return indirection_; }
    std::uint32_t cell_index(glm::uvec3 c) const {
        return (c.z * settings_.cells.y + c.y) * settings_.cells.x + c.x;
    }
    glm::uvec3 cell_at(std::uint32_t index) const;
    std::uint32_t cell_count() const { return std::uint32_t(cells_.size()); }
    std::span<const std::uint32_t> instances_of(std::uint32_t cell) const {
        return cells_[cell].instances;
    }
    Holds holds(std::uint32_t cell) const { return cells_[cell].holds; }
    bool dirty(std::uint32_t cell) const { return cells_[cell].dirty; }
    bool dropped(std::uint32_t cell) const { return cells_[cell].dropped; }
    const UniformKey& shared_key(std::uint16_t slot) const { return slot_key_[slot]; }

    std::uint32_t allocated_tiles() const {
        return settings_.atlas_tiles - std::uint32_t(free_.size());
    }
    std::uint32_t own_tiles() const { return own_tiles_; }
    std::uint32_t uniform_tiles() const { return std::uint32_t(shared_.size()); }
    std::uint32_t uniform_cells() const { return uniform_cells_; }
    std::uint32_t dirty_cells() const { return std::uint32_t(dirty_.size()); }
    std::uint32_t dropped_cells() const;
    std::uint64_t cpu_bytes() const;

    // ---- Tests ----
    // Problems with the allocator's books: a slot leaked, used twice, counted wrong; the free
    // list holding a used or a repeated slot; the indirection not what the cells hold.
    std::vector<std::string> check_invariants() const;
    // Problems against a rebuild from scratch: every cell classified from every instance
    // (no spatial index), compared with what the grid holds (the dirty queue drained).
    std::vector<std::string> compare_with_rebuild(const FogInstances& instances,
                                                  const ModelTileCache& cache) const;

private:
    struct Cell {
        std::vector<std::uint32_t> instances;  // slots whose bounds touch it
        std::uint16_t slot = 0;                // own or shared
        Holds holds = Holds::nothing;
        bool dirty = false;
        bool dropped = false;  // lost its slot to a nearer cell; reads as empty meanwhile
    };
    struct Shared {
        std::uint16_t slot = 0;
        std::uint32_t cells = 0;
    };
    enum class SlotUse : std::uint8_t { free, own, shared };

    void mark_dirty(std::uint32_t cell);
    void set_texel(std::uint32_t cell, std::uint16_t texel);
    void release(std::uint32_t cell);
    // A slot for `cell` to write into: its own, its shared slot if only it reads that, a free
    // one, or one taken from a farther cell; false when the atlas has none for it.
    bool slot_to_write(std::uint32_t cell, float distance, glm::vec3 camera, std::uint16_t& slot);
    bool take_far_slot(std::uint32_t cell, float distance, glm::vec3 camera, std::uint16_t& slot);
    float distance_to(std::uint32_t cell, glm::vec3 camera) const;
    void warn_full();  // the full atlas, said once

    WorldVolumeSettings settings_;
    WarningSink warn_;
    std::vector<Cell> cells_;
    std::vector<std::uint16_t> indirection_;
    bool indirection_changed_ = false;

    std::vector<std::uint16_t> free_;  // a stack of free slots
    std::vector<SlotUse> slot_use_;
    std::vector<UniformKey> slot_key_;  // shared slots: their key
    std::unordered_map<UniformKey, Shared, UniformKeyHash> shared_;
    std::uint32_t own_tiles_ = 0, uniform_cells_ = 0;
    bool warned_full_ = false, warned_oversize_ = false;

    std::vector<std::uint32_t> dirty_;  // each dirty cell once
    // Per-frame working space, reused.
    std::vector<std::pair<float, std::uint32_t>> order_;
    std::vector<std::pair<float, std::uint32_t>> far_;  // allocated cells, farthest last
    bool far_built_ = false;
    std::vector<std::uint64_t> needed_;
    std::vector<const voxel::TilePayload*> payloads_;
    std::vector<std::vector<std::uint32_t>> spare_lists_;  // last frame's TileWrite lists
};

}  // namespace brume::world
