// The world volume's GPU tile update (talk: "World Volume": "content updated on the GPU,
// compute shader with runtime block compression"). Per frame, for the TileWrites of a
// WorldFrameUpdate:
//   1. `world tile composite` (shaders/world/tile_composite.comp): every listed instance
//      composited into its tile's 16^3 texels (each texel's world position through the
//      instance's world_to_model into the model's lattice, sampled from the fog model atlas
//      with FogModelField's filtering; distances by minimum, densities added, materials
//      weighted by density: shared/world_volume.h), into an uncompressed staging volume of
//      one 16^3 slab per write;
//   2. `block compress` x 3 (voxel::record_block_compress_pass): the staging volume into BC1
//      (scalar, conservative: the distance never grows), BC5 and BC3 blocks;
//   3. the blocks copied into each write's atlas slot.
// Everything is checked before anything is recorded: bad input is a brume::Error naming the
// write, instance, model or tile, and the frame records nothing of the world.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "brume/gpu_resources.h"
#include "core/frame_ring.h"
#include "gpu/recorder.h"
#include "shared/world_volume.h"
#include "world/world_atlas.h"
#include "world/world_update.h"

namespace brume::world {

// An instance as the composite reads it (shared/world_volume.h).
shd::GpuWorldInstance gpu_instance(const InstanceRecord& instance);

// The range of a model's tiles (inclusive, clamped to its grid) that the texels of `cell`
// can read through the instance's transform: the model-space box around the cell's eight
// corners, a little enlarged for the float rounding of the per-texel transform.
struct TileRange {
    glm::uvec3 lo{0u}, hi{0u};
};
TileRange model_tiles_for_cell(const shd::GpuWorldVolume& world, glm::uvec3 cell,
                               const InstanceRecord& instance, const voxel::FogModelHeader& model);

// Throws brume::Error naming `where` and the field when the composite cannot use the
// instance: a non-finite transform, a scale that is not finite and > 0, an albedo outside
// [0, 1], an extinction per unit density outside the density layer's [1e-4, 4] /m, a noise
// type beyond the detail noise's four channels, a danger class that is not one (the
// material layer's id holds three).
void check_instance_record(const InstanceRecord& instance, const std::string& where);

class TileUpdatePass {
public:
    TileUpdatePass(gpu::Context& context, core::FrameRing& ring, WorldAtlas& atlas);

    // Checks the whole update (the writes: at most settings.tile_updates_per_frame, each
    // cell inside the grid, each atlas slot inside the atlas and written once, each instance
    // listed and usable; the atlas's plan: loads, residency, indirection), then records the
    // model atlas's loads, the tables, the indirection, and the composite, compression and
    // copies of the writes. On bad input throws brume::Error and records nothing.
    void record(gpu::Recorder& rec, const WorldFrameUpdate& update);

    // The staging volume and blocks of the last recorded writes (16 x 16 x 16 n texels for
    // n writes, rounded up to a power of two; write w in z-slices 16 w .. 16 w + 15), for
    // tests and debug views: distance (r32f), density and k (rg16f), material (rgba8).
    struct Staging {
        std::uint32_t tiles = 0;
        gpu::Image distance, density, material;
        std::array<gpu::Buffer, 3> blocks;  // BC1, BC5, BC3 blocks, in the slab order
    };
    const Staging* last_staging() const { return last_; }
    std::uint32_t last_write_count() const { return last_writes_; }

private:
    Staging& staging_for(std::uint32_t writes);

    gpu::Context& context_;
    core::FrameRing& ring_;
    WorldAtlas& atlas_;
    // Staging sets of 1, 2, 4 .. tile_updates_per_frame tiles, made on first need and kept:
    // the smallest that holds a frame's writes is compressed, so a frame of one write
    // compresses one tile, and memory stays bounded by twice the budget.
    std::vector<std::unique_ptr<Staging>> staging_;
    Staging* last_ = nullptr;
    std::uint32_t last_writes_ = 0;
    gpu::Buffer write_buffer_, list_buffer_, instance_buffer_;
};

}  // namespace brume::world
