#version 460
#extension GL_GOOGLE_include_directive : require
// Froxel depth, step 2: a max of the column depths over the apply pass's filter footprint,
// so that its lookups near a silhouette read neighbours integrated at least as deep as the
// pixel (the talk: linear filtering artefacts without this dilation). The talk's 3x3 suits
// a trilinear lookup; the cubic B-spline reads two columns either side: 5x5.
#include "froxel/froxel_common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(r32f, set = 0, binding = 1) readonly uniform image2D column_depth;
layout(r32f, set = 0, binding = 2) writeonly uniform image2D froxel_depth;

void main() {
    ivec2 column = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = ivec2(froxel.grid.xy);
    if (column.x >= size.x || column.y >= size.y) return;
    float z = 0.0f;
    for (int y = -2; y <= 2; ++y)
        for (int x = -2; x <= 2; ++x)
            z = max(z, imageLoad(column_depth, clamp(column + ivec2(x, y), ivec2(0), size - ivec2(1))).r);
    imageStore(froxel_depth, column, vec4(z));
}
