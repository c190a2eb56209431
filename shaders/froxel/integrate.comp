#version 460
#extension GL_GOOGLE_include_directive : require
// Froxel integrate: front to back along each froxel column over the slices up to its
// froxel depth (the talk's loop), energy-conserving, in place: each froxel's in-scatter
// becomes the light gathered from the camera to its far end, its extinction the
// transmittance; the alphas hold the height fog's own share of it (1 - A and A, closed
// form), which the apply pass replaces by each pixel's own. Slices beyond the column's
// depth repeat the last value, so that filtered lookups there read a clamped, never a
// stale, result.
#include "froxel/froxel_common.glsl"
#include "shared/froxel_integrate_body.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(r32f, set = 0, binding = 1) readonly uniform image2D froxel_depth;
layout(rgba16f, set = 0, binding = 2) uniform image3D scatter;      // in: S / sigma_t; out: L, 1 - A
layout(rgba16f, set = 0, binding = 3) uniform image3D extinction;   // in: sigma_t; out: T, A

void main() {
    ivec2 column = ivec2(gl_GlobalInvocationID.xy);
    if (column.x >= int(froxel.grid.x) || column.y >= int(froxel.grid.y)) return;
    uint slices = froxel.grid.z;
    uint count = froxel_integration_slice_count(imageLoad(froxel_depth, column).r);
    float metres_per_depth = froxel_metres_per_depth(column);
    vec3 L = vec3(0.0f);
    vec3 T = vec3(1.0f);
    float A = 1.0f;
    float one_minus_A = 0.0f;
    for (uint i = 0u; i < slices; ++i) {
        ivec3 f = ivec3(column, int(i));
        if (i < count) {
            froxel_integrate_slice(i, metres_per_depth, imageLoad(scatter, f).rgb,
                                   imageLoad(extinction, f).rgb, L, T);
            froxel_column_height_fog(column, i, metres_per_depth, A, one_minus_A);
        }
        imageStore(scatter, f, vec4(L, one_minus_A));
        imageStore(extinction, f, vec4(T, A));
    }
}
