#version 460
#extension GL_GOOGLE_include_directive : require
// Barrier refine, level 0: each voxel's nearest sites from its parent's neighbourhood at
// level 1 and level 0's own sites, read through the neighbour masks
// (shared/barrier_transform_body.h, barrier_refine_seed_voxel). A workgroup reads its
// voxels' parents and their one-voxel border at level 1 once into shared memory (at most
// 7^3 texels for 8^3 voxels, where each voxel would read 27).
#include "shared/barrier.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 8) in;
layout(push_constant) uniform Push { BarrierLevelParams params; };
layout(rg32ui, set = 0, binding = 0) readonly uniform uimage3D neighbours;
layout(rgba32ui, set = 0, binding = 1) readonly uniform uimage3D coarser;
layout(rgba32ui, set = 0, binding = 2) writeonly uniform uimage3D nearest;

// 8 voxels have 4 or 5 parents along an edge (5 when the box is not aligned to 2), and the
// refine reads one more on each side.
const int TILE = 7;
shared uvec4 tile_coarser[TILE * TILE * TILE];

ivec3 parent_of(ivec3 q) {
    ivec3 origin = ivec3(params.origin.xyz);
    return ((barrier_block_base(origin, 0u) + q) >> ivec3(1)) - barrier_block_base(origin, 1u);
}
ivec3 tile_origin() { return parent_of(ivec3(gl_WorkGroupID * gl_WorkGroupSize)) - ivec3(1); }
int tile_index(ivec3 t) { return (t.z * TILE + t.y) * TILE + t.x; }

uvec4 barrier_neighbour_sets(uvec2 masks, ivec3 v, uint n);  // the body's
uvec4 br_barrier_sites_in(ivec3 q) { return uvec4(BARRIER_NO_SITE); }  // read as masks
uvec4 br_barrier_nearest_in(ivec3 q) { return tile_coarser[tile_index(q - tile_origin())]; }
uvec4 br_barrier_neighbours_in(ivec3 v) {
    return barrier_neighbour_sets(imageLoad(neighbours, v).xy, v, params.level.w);
}
uint br_barrier_class_row_in(ivec3 v) { return 0u; }  // the neighbours pass only

#include "shared/barrier_transform_body.h"

void main() {
    uint coarser_edge = params.level.z;
    for (uint i = gl_LocalInvocationIndex; i < uint(TILE * TILE * TILE); i += 512u) {
        ivec3 t = ivec3(int(i) % TILE, (int(i) / TILE) % TILE, int(i) / (TILE * TILE));
        ivec3 p = tile_origin() + t;
        tile_coarser[i] = barrier_inside_level(p, coarser_edge) ? imageLoad(coarser, p)
                                                                 : uvec4(BARRIER_NO_SITE);
    }
    barrier();
    uvec3 q = gl_GlobalInvocationID;
    if (any(greaterThanEqual(q, uvec3(params.level.y)))) return;
    imageStore(nearest, ivec3(q), barrier_refine_seed_voxel(q, params));
}
