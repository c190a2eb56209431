#version 460
#extension GL_GOOGLE_include_directive : require
// Barrier jump flood: one jump-flooding pass of step 1 over the level-0 nearest sites, then
// the signed distances to the dangerous and deadly interfaces as R16G16_SNORM over +-range
// (shared/barrier.h, shared/barrier_transform_body.h). A workgroup reads the nearest sites
// of its voxels and their one-voxel border once into shared memory (10^3 texels for 8^3
// voxels, where each voxel would read 27).
#include "shared/barrier.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 8) in;
layout(push_constant) uniform Push { BarrierLevelParams params; };
layout(r8ui, set = 0, binding = 0) readonly uniform uimage3D classes;
layout(rgba32ui, set = 0, binding = 1) readonly uniform uimage3D nearest;
layout(rg16_snorm, set = 0, binding = 2) writeonly uniform image3D field;

const int TILE = 10;  // the workgroup's 8 voxels and one on each side (step 1)
shared uvec4 tile_nearest[TILE * TILE * TILE];

ivec3 tile_origin() { return ivec3(gl_WorkGroupID * gl_WorkGroupSize) - ivec3(1); }
int tile_index(ivec3 t) { return (t.z * TILE + t.y) * TILE + t.x; }

uvec4 br_barrier_sites_in(ivec3 q) { return barrier_own_sites(imageLoad(classes, q).r, uvec3(q)); }
uvec4 br_barrier_nearest_in(ivec3 q) { return tile_nearest[tile_index(q - tile_origin())]; }
uvec4 br_barrier_neighbours_in(ivec3 v) { return uvec4(0u); }  // level 0's refine only
uint br_barrier_class_row_in(ivec3 v) { return 0u; }  // the neighbours pass only

#include "shared/barrier_transform_body.h"

void main() {
    uint n = params.level.w;
    for (uint i = gl_LocalInvocationIndex; i < uint(TILE * TILE * TILE); i += 512u) {
        ivec3 t = ivec3(int(i) % TILE, (int(i) / TILE) % TILE, int(i) / (TILE * TILE));
        ivec3 v = tile_origin() + t;
        tile_nearest[i] = barrier_inside_level(v, n) ? imageLoad(nearest, v) : uvec4(BARRIER_NO_SITE);
    }
    barrier();
    uvec3 v = gl_GlobalInvocationID;
    if (any(greaterThanEqual(v, uvec3(n)))) return;
    uint cls = imageLoad(classes, ivec3(v)).r;
    vec4 d2 = barrier_jump_flood_voxel(v, n, 1, cls);
    vec2 snorm = barrier_snorm(barrier_signed_voxels(cls, d2), params.field.x);
    imageStore(field, ivec3(v), vec4(snorm, 0.0f, 0.0f));
}
