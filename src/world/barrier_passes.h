// The barrier field's passes, one file each (shaders/world/barrier_*.comp), recorded by the
// frame graph passes BarrierField::declare adds, in this order.
#pragma once

#include <span>

#include "gpu/recorder.h"
#include "shared/barrier.h"

namespace brume::world {

// The transform of a frame: the seed's classes (r8ui, N^3), level 0's neighbour masks
// (rg32ui, N^3: barrier_neighbours_voxel), the site pyramid (rgba32ui; sites[k - 1] is level
// k, k = 1 .. levels, barrier_level_edge(N, k) along an edge) and the nearest sites found at
// each level (rgba32ui; nearest[k], k = 0 .. levels), for the box of N voxels whose voxel 0
// is world voxel `origin`.
struct BarrierTransformImages {
    gpu::Image& classes;
    gpu::Image& neighbours;
    std::span<gpu::Image* const> sites;
    std::span<gpu::Image* const> nearest;
    std::uint32_t resolution = 0;
    glm::ivec3 origin{0};
};

// The push constants of level k's passes.
shd::BarrierLevelParams barrier_level_params(const BarrierTransformImages& t, std::uint32_t k);
// Throws brume::Error naming the image whose extent or format is not what its level needs
// (a wrong size would silently drop writes and read zeros, which are sites).
void check_barrier_transform_images(const BarrierTransformImages& t);

// barrier_seed.comp: the classes of the box's voxels.
void record_barrier_seed_pass(gpu::Recorder& rec, const shd::BarrierSeedParams& params,
                              gpu::Image& classification, gpu::Image& occupancy,
                              gpu::Image& classes);
// barrier_neighbours.comp (level 0's neighbour masks), barrier_reduce_seed.comp, then
// barrier_reduce.comp per level: the site pyramid.
void record_barrier_reduce_pass(gpu::Recorder& rec, const BarrierTransformImages& images);
// barrier_coarse.comp at the top, then barrier_refine.comp down to level 1 and
// barrier_refine_seed.comp at level 0.
void record_barrier_propagate_pass(gpu::Recorder& rec, const BarrierTransformImages& images);
// barrier_jump_flood.comp: one step-1 pass and the SNORM field (`snorm_per_voxel`: voxel
// size / range).
void record_barrier_jump_flood_pass(gpu::Recorder& rec, const BarrierTransformImages& images,
                                    float snorm_per_voxel, gpu::Image& field);
// barrier_query.comp: params.count.x points of `points` into `distances`, made visible to
// the host.
void record_barrier_query_pass(gpu::Recorder& rec, gpu::Image& field,
                               const shd::BarrierQueryParams& params, gpu::Buffer& points,
                               gpu::Buffer& distances);

}  // namespace brume::world
