#version 460
#extension GL_GOOGLE_include_directive : require
// The host's depth, in its convention and format, as Brume's reverse-Z infinite depth
// (shared/depth_convention.h): the one image every later pass reads.
#include "shared/depth_convention.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(std140, set = 0, binding = 0) uniform Conversion { DepthConversion conversion; };
layout(set = 0, binding = 1) uniform sampler2D host_depth;  // any depth or float format
layout(r32f, set = 0, binding = 2) writeonly uniform image2D brume_depth;

void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(uvec2(pixel), conversion.size.xy))) return;
    float d = texelFetch(host_depth, pixel, 0).r;
    imageStore(brume_depth, pixel, vec4(brume_depth_from_host(conversion, d), 0.0f, 0.0f, 0.0f));
}
