#version 460
#extension GL_GOOGLE_include_directive : require
// Barrier reduce, level k >= 2: each voxel's sites from its 8 children's at level k - 1
// (shared/barrier_transform_body.h).
#include "shared/barrier.h"

layout(local_size_x = 8, local_size_y = 4, local_size_z = 4) in;
layout(push_constant) uniform Push { BarrierLevelParams params; };
layout(rgba32ui, set = 0, binding = 0) readonly uniform uimage3D finer;
layout(rgba32ui, set = 0, binding = 1) writeonly uniform uimage3D sites;

uvec4 br_barrier_sites_in(ivec3 q) { return imageLoad(finer, q); }
uvec4 br_barrier_nearest_in(ivec3 q) { return uvec4(BARRIER_NO_SITE); }  // reduce finds none
uvec4 br_barrier_neighbours_in(ivec3 v) { return uvec4(0u); }  // level 0's refine only
uint br_barrier_class_row_in(ivec3 v) { return 0u; }  // the neighbours pass only

#include "shared/barrier_transform_body.h"

void main() {
    uvec3 q = gl_GlobalInvocationID;
    if (any(greaterThanEqual(q, uvec3(params.level.y)))) return;
    imageStore(sites, ivec3(q), barrier_reduce_voxel(q, params));
}
