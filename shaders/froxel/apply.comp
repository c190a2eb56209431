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
// AOVs: the light the volume adds in front of the pixel (cd/m^2) and the slice its depth
// falls in; the transmittance to it.
layout(rgba16f, set = 0, binding = 5) writeonly uniform image2D aov_in_scatter;
layout(rgba16f, set = 0, binding = 6) writeonly uniform image2D aov_transmittance;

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
    vec2 centre = vec2(pixel) + vec2(0.5f);
    float device_depth = imageLoad(scene_depth, pixel).r;
    froxel_lookup(centre, device_depth, L, T);
    vec3 c = imageLoad(color, pixel).rgb;
    // The colour and L are both pre-exposed; the AOV holds the absolute light added.
    imageStore(color, pixel, vec4(min(c * T + L, vec3(65504.0f)), 1.0f));
    vec3 added = min(L / froxel.exposure.x, vec3(65504.0f));
    float slice = floor(clamp(froxel_z01_from_depth(froxel.depth, froxel_scene_depth(froxel, centre, device_depth)),
                              0.0f, 1.0f) * float(froxel.grid.z));
    imageStore(aov_in_scatter, pixel, vec4(added, min(slice, float(froxel.grid.z) - 1.0f)));
    imageStore(aov_transmittance, pixel, vec4(T, 1.0f));
}
