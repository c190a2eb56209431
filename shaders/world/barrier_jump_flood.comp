#version 460
#extension GL_GOOGLE_include_directive : require
// Barrier jump flood: one jump-flooding pass of step 1 over the level-0 nearest sites, then
// the signed distances to the dangerous and deadly interfaces as R16G16_SNORM over +-range
// (shared/barrier.h, shared/barrier_transform_body.h).
#include "shared/barrier.h"

layout(local_size_x = 8, local_size_y = 4, local_size_z = 4) in;
layout(push_constant) uniform Push { BarrierLevelParams params; };
layout(r8ui, set = 0, binding = 0) readonly uniform uimage3D classes;
layout(rgba32ui, set = 0, binding = 1) readonly uniform uimage3D nearest;
layout(rg16_snorm, set = 0, binding = 2) writeonly uniform image3D field;

uvec4 br_barrier_sites_in(ivec3 q) { return barrier_own_sites(imageLoad(classes, q).r, uvec3(q)); }
uvec4 br_barrier_nearest_in(ivec3 q) { return imageLoad(nearest, q); }
uvec4 br_barrier_neighbours_in(ivec3 v) { return uvec4(0u); }  // level 0's refine only
uint br_barrier_class_row_in(ivec3 v) { return 0u; }  // the neighbours pass only

#include "shared/barrier_transform_body.h"

void main() {
    uvec3 v = gl_GlobalInvocationID;
    uint n = params.level.w;
    if (any(greaterThanEqual(v, uvec3(n)))) return;
    uint cls = imageLoad(classes, ivec3(v)).r;
    vec4 d2 = barrier_jump_flood_voxel(v, n, 1, cls);
    vec2 snorm = barrier_snorm(barrier_signed_voxels(cls, d2), params.field.x);
    imageStore(field, ivec3(v), vec4(snorm, 0.0f, 0.0f));
}
