#version 460
#extension GL_GOOGLE_include_directive : require
// Barrier neighbours: per voxel, which of its 27 neighbours lie in dangerous and in deadly
// fog, from the classes; level 0's refine reads its sites through them
// (shared/barrier_transform_body.h). A workgroup reads the classes of its voxels and their
// one-voxel border once into shared memory (10^3 texels for 8^3 voxels, where each voxel
// would read 27), packs each voxel's row of three along x into one word, and a voxel reads
// nine of those.
#include "shared/barrier.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 8) in;
layout(push_constant) uniform Push { BarrierLevelParams params; };
layout(r8ui, set = 0, binding = 0) readonly uniform uimage3D classes;
layout(rg32ui, set = 0, binding = 1) writeonly uniform uimage3D neighbours;

const int TILE = 10;  // the workgroup's 8 voxels and one on each side; 0 outside the box
shared uint tile_classes[TILE * TILE * TILE];
// Per voxel x of the workgroup and every y, z of the tile: the classes of x - 1, x, x + 1.
shared uint tile_rows[8 * TILE * TILE];

ivec3 tile_origin() { return ivec3(gl_WorkGroupID * gl_WorkGroupSize) - ivec3(1); }

uvec4 br_barrier_sites_in(ivec3 q) { return uvec4(BARRIER_NO_SITE); }    // read as classes
uvec4 br_barrier_nearest_in(ivec3 q) { return uvec4(BARRIER_NO_SITE); }  // none yet
uvec4 br_barrier_neighbours_in(ivec3 v) { return uvec4(0u); }            // what this pass makes
uint br_barrier_class_row_in(ivec3 v) {
    ivec3 t = v - tile_origin();  // x in 1 .. 8: the row around the workgroup's voxel x - 1
    return tile_rows[(t.z * TILE + t.y) * 8 + t.x - 1];
}

#include "shared/barrier_transform_body.h"

void main() {
    uint n = params.level.w;
    for (uint i = gl_LocalInvocationIndex; i < uint(TILE * TILE * TILE); i += 512u) {
        ivec3 t = ivec3(int(i) % TILE, (int(i) / TILE) % TILE, int(i) / (TILE * TILE));
        ivec3 v = tile_origin() + t;
        tile_classes[i] = barrier_inside_level(v, n) ? imageLoad(classes, v).r : 0u;
    }
    barrier();
    for (uint i = gl_LocalInvocationIndex; i < uint(8 * TILE * TILE); i += 512u) {
        int x = int(i) % 8, yz = int(i) / 8;  // yz = z * TILE + y
        int first = yz * TILE + x;            // the tile's x .. x + 2 are voxel x - 1 .. x + 1
        tile_rows[i] = tile_classes[first] | (tile_classes[first + 1] << 8u) |
                       (tile_classes[first + 2] << 16u);
    }
    barrier();
    uvec3 v = gl_GlobalInvocationID;
    if (any(greaterThanEqual(v, uvec3(n)))) return;
    imageStore(neighbours, ivec3(v), uvec4(barrier_neighbours_voxel(ivec3(v)), 0u, 0u));
}
