#version 460
// Reads every texel of a block-compressed image with texelFetch (no filtering, no
// conversion beyond the format's own decode), so the GPU's BC decoder can be compared with
// Brume's bit for bit.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D blocks;
layout(std430, set = 0, binding = 1) writeonly buffer Texels { vec4 texels[]; };

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = textureSize(blocks, 0);
    if (any(greaterThanEqual(p, size))) return;
    texels[p.y * size.x + p.x] = texelFetch(blocks, p, 0);
}
