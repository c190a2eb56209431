#version 460
// A descriptor array of sampled images: out = layers[0] + 10 layers[1] + 100 layers[2] at
// each texel (constant indices: dynamic indexing is a device feature Brume does not need).
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D layers[3];
layout(rgba32f, set = 0, binding = 1) writeonly uniform image2D sum;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(p, imageSize(sum)))) return;
    imageStore(sum, p, texelFetch(layers[0], p, 0) + 10.0 * texelFetch(layers[1], p, 0) +
                           100.0 * texelFetch(layers[2], p, 0));
}
