#version 460
#extension GL_GOOGLE_include_directive : require
// Froxel depth, step 1: the farthest scene depth under each froxel column (the talk's
// "down-sample scene depth buffer, max depth"), as a slice coordinate in [0, 1]; pixels of
// the sky (device depth 0) count at the planet's ground where their ray meets it, else,
// like everything beyond the volume, at its far end.
#include "froxel/froxel_common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(r32f, set = 0, binding = 1) readonly uniform image2D scene_depth;  // reverse-Z
layout(r32f, set = 0, binding = 2) writeonly uniform image2D column_depth;

void main() {
    ivec2 column = ivec2(gl_GlobalInvocationID.xy);
    if (column.x >= int(froxel.grid.x) || column.y >= int(froxel.grid.y)) return;
    int tile = int(froxel.grid.w);
    ivec2 size = ivec2(froxel.screen.xy);
    float farthest = 0.0f;
    for (int y = 0; y < tile; ++y) {
        for (int x = 0; x < tile; ++x) {
            ivec2 p = column * tile + ivec2(x, y);
            if (p.x >= size.x || p.y >= size.y) continue;
            farthest = max(farthest, froxel_scene_depth(froxel, vec2(p) + vec2(0.5f), imageLoad(scene_depth, p).r));
        }
    }
    float z01 = clamp(froxel_z01_from_depth(froxel.depth, farthest), 0.0f, 1.0f);
    imageStore(column_depth, column, vec4(z01));
}
