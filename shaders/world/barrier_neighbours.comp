#version 460
#extension GL_GOOGLE_include_directive : require
// Barrier neighbours: per voxel, which of its 27 neighbours lie in dangerous and in deadly
// fog, from the classes; level 0's refine reads its sites through them
// (shared/barrier_transform_body.h).
#include "shared/barrier.h"

layout(local_size_x = 8, local_size_y = 4, local_size_z = 4) in;
layout(push_constant) uniform Push { BarrierLevelParams params; };
layout(r8ui, set = 0, binding = 0) readonly uniform uimage3D classes;
layout(rg32ui, set = 0, binding = 1) writeonly uniform uimage3D neighbours;

uint class_at(ivec3 v) {
    int n = int(params.level.w);
    bool inside = all(greaterThanEqual(v, ivec3(0))) && all(lessThan(v, ivec3(n)));
    return inside ? imageLoad(classes, v).r : 0u;
}

uvec4 br_barrier_sites_in(ivec3 q) { return uvec4(BARRIER_NO_SITE); }    // read as classes
uvec4 br_barrier_nearest_in(ivec3 q) { return uvec4(BARRIER_NO_SITE); }  // none yet
uvec4 br_barrier_neighbours_in(ivec3 v) { return uvec4(0u); }            // what this pass makes
uint br_barrier_class_row_in(ivec3 v) {
    ivec3 x = ivec3(1, 0, 0);
    return class_at(v - x) | (class_at(v) << 8u) | (class_at(v + x) << 16u);
}

#include "shared/barrier_transform_body.h"

void main() {
    uvec3 v = gl_GlobalInvocationID;
    if (any(greaterThanEqual(v, uvec3(params.level.w)))) return;
    imageStore(neighbours, ivec3(v), uvec4(barrier_neighbours_voxel(ivec3(v)), 0u, 0u));
}
