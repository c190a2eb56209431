#version 460
#extension GL_GOOGLE_include_directive : require
// Barrier refine, level 0: each voxel's nearest sites from its parent's neighbourhood at
// level 1 and level 0's own sites, read through the neighbour masks
// (shared/barrier_transform_body.h, barrier_refine_seed_voxel).
#include "shared/barrier.h"

layout(local_size_x = 8, local_size_y = 4, local_size_z = 4) in;
layout(push_constant) uniform Push { BarrierLevelParams params; };
layout(rg32ui, set = 0, binding = 0) readonly uniform uimage3D neighbours;
layout(rgba32ui, set = 0, binding = 1) readonly uniform uimage3D coarser;
layout(rgba32ui, set = 0, binding = 2) writeonly uniform uimage3D nearest;

uvec4 barrier_neighbour_sets(uvec2 masks, ivec3 v, uint n);  // the body's
uvec4 br_barrier_sites_in(ivec3 q) { return uvec4(BARRIER_NO_SITE); }  // read as masks
uvec4 br_barrier_nearest_in(ivec3 q) { return imageLoad(coarser, q); }
uvec4 br_barrier_neighbours_in(ivec3 v) {
    return barrier_neighbour_sets(imageLoad(neighbours, v).xy, v, params.level.w);
}
uint br_barrier_class_row_in(ivec3 v) { return 0u; }  // the neighbours pass only

#include "shared/barrier_transform_body.h"

void main() {
    uvec3 q = gl_GlobalInvocationID;
    if (any(greaterThanEqual(q, uvec3(params.level.y)))) return;
    imageStore(nearest, ivec3(q), barrier_refine_seed_voxel(q, params));
}
