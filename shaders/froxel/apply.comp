#version 460
#extension GL_GOOGLE_include_directive : require
// Froxel apply: each pixel of the host's colour seen through the integrated volume at its
// depth (the sky at the volume's far end): colour T + L. Filtered with a cubic B-spline
// across the screen (four trilinear taps), linear in depth, so froxel edges do not show.
#include "froxel/froxel_common.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 1) uniform sampler3D integrated_scatter;
layout(set = 0, binding = 2) uniform sampler3D integrated_transmittance;
layout(r32f, set = 0, binding = 3) readonly uniform image2D scene_depth;  // reverse-Z
layout(rgba16f, set = 0, binding = 4) uniform image2D color;

void br_integrated(vec3 uvw, out vec3 L, out vec3 T) {
    L = textureLod(integrated_scatter, uvw, 0.0f).rgb;
    T = textureLod(integrated_transmittance, uvw, 0.0f).rgb;
}
#include "shared/froxel_apply_body.h"

void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    if (pixel.x >= int(froxel.screen.x) || pixel.y >= int(froxel.screen.y)) return;
    vec3 L;
    vec3 T;
    froxel_lookup(vec2(pixel) + vec2(0.5f), imageLoad(scene_depth, pixel).r, L, T);
    vec3 c = imageLoad(color, pixel).rgb;
    imageStore(color, pixel, vec4(min(c * T + L / froxel.exposure.x, vec3(65504.0f)), 1.0f));
}
