#version 460
// A mip chain built level by level in one command buffer: each dispatch reads level k - 1
// (sampled, exact texel fetches) and writes level k (storage), so the barriers between
// them must be scoped to the two levels. mode 1 instead writes `value` into one layer of an
// array (bound as a 2D view of that layer); mode 2 copies the bound level out.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D finer;
layout(rgba32f, set = 0, binding = 1) writeonly uniform image2D coarser;
layout(push_constant) uniform Push { uint mode; float value; };

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(p, imageSize(coarser)))) return;
    if (mode == 1u) {
        imageStore(coarser, p, vec4(value));
        return;
    }
    if (mode == 2u) {  // a plain copy of the bound level
        imageStore(coarser, p, texelFetch(finer, p, 0));
        return;
    }
    vec4 sum = texelFetch(finer, 2 * p, 0) + texelFetch(finer, 2 * p + ivec2(1, 0), 0) +
               texelFetch(finer, 2 * p + ivec2(0, 1), 0) + texelFetch(finer, 2 * p + ivec2(1, 1), 0);
    imageStore(coarser, p, 0.25 * sum);
}
