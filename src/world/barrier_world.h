// The world volume's voxel fog as the barrier's classification source (talk: "Barrier":
// "generated on the GPU from fog and scene voxel data"): the classify pass samples the world
// volume at every voxel centre of the box through the one sampling function and writes the
// density of dangerous and of deadly fog (shared/world_volume.h's world_barrier_classification,
// from the danger class of each instance's material) into a box-sized RG16F image, which the
// seed then reads as it reads any classification volume. The world voxel is far coarser
// (the talk's 16 m) than the barrier's 1 m: the interface is where the trilinear density
// crosses the threshold, placed to a fraction of a world voxel, not to the barrier's voxel.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "gpu/recorder.h"
#include "shared/barrier.h"
#include "world/barrier_cpu.h"
#include "world/world_volume_field.h"

namespace brume::world {

// The world volume's GPU side as the classify pass reads it (world/world_atlas.h's images).
struct BarrierWorldSource {
    shd::GpuWorldVolume constants{};
    gpu::Image* indirection = nullptr;  // R16_UINT over the cells
    gpu::Image* density = nullptr;      // the density layer (BC5)
    gpu::Image* material = nullptr;     // the material layer (BC3: albedo, material id)
    // False when no fog of the world is dangerous or deadly: then every voxel is outside both
    // classes, farther than the range, and the field is that constant (cleared, not
    // transformed).
    bool any_harmful = true;
};

// Throws brume::Error naming `where`.world for a missing image.
void check_barrier_world_source(const BarrierWorldSource& source, const char* where);

// The classify pass's parameters for a box of `resolution` voxels of `voxel_m` whose voxel 0
// is world voxel `origin`.
shd::BarrierClassifyParams barrier_classify_params(const shd::GpuWorldVolume& world,
                                                   glm::ivec3 origin, std::uint32_t resolution,
                                                   float voxel_m);

// barrier_classify.comp: per voxel of the box, (dangerous, deadly) density into
// `classification` (RG16F, N^3).
void record_barrier_classify_pass(gpu::Recorder& rec, const shd::BarrierClassifyParams& params,
                                  const BarrierWorldSource& source, gpu::Image& classification);

// The classify pass's twin over the CPU's world field (the same sampling function), x fastest.
std::vector<glm::vec2> barrier_classify_cpu(const shd::BarrierClassifyParams& params,
                                            const WorldVolumeField& field);

}  // namespace brume::world
