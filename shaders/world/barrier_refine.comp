#version 460
#extension GL_GOOGLE_include_directive : require
// Barrier refine, level k >= 1: each voxel's nearest sites from its parent's neighbourhood
// at level k + 1 and its own level's sites (shared/barrier_transform_body.h).
#include "shared/barrier.h"

layout(local_size_x = 8, local_size_y = 4, local_size_z = 4) in;
layout(push_constant) uniform Push { BarrierLevelParams params; };
layout(rgba32ui, set = 0, binding = 0) readonly uniform uimage3D sites;
layout(rgba32ui, set = 0, binding = 1) readonly uniform uimage3D coarser;
layout(rgba32ui, set = 0, binding = 2) writeonly uniform uimage3D nearest;

uvec4 br_barrier_sites_in(ivec3 q) { return imageLoad(sites, q); }
uvec4 br_barrier_nearest_in(ivec3 q) { return imageLoad(coarser, q); }
uvec4 br_barrier_neighbours_in(ivec3 v) { return uvec4(0u); }  // level 0's refine only
uint br_barrier_class_row_in(ivec3 v) { return 0u; }  // the neighbours pass only

#include "shared/barrier_transform_body.h"

void main() {
    uvec3 q = gl_GlobalInvocationID;
    if (any(greaterThanEqual(q, uvec3(params.level.y)))) return;
    imageStore(nearest, ivec3(q),
               barrier_refine_voxel(q, params));
}
