#version 460
#extension GL_GOOGLE_include_directive : require

// Detail noise probe: reads the detail noise texture back, and evaluates the shared detail
// noise maths (shaders/shared/detail_noise.h) on the GPU, so that tests can compare both with
// the CPU. For each i < count:
//   mode 0: outputs[i] = texelFetch(noise, texel i, 0), texel i = (i % w, i / w % h, i / (w h))
//   mode 1: outputs[i] = textureLod(noise, inputs[i].xyz, 0) (with the bound sampler)
//   mode 2: outputs[i].x = detail_noise_fbm(channel, inputs[i].xyz),
//           outputs[i].y = detail_noise_remap(channel, outputs[i].x)

#include "shared/detail_noise.h"

layout(local_size_x = 64) in;

layout(set = 0, binding = 0) uniform sampler3D noise;
layout(std430, set = 0, binding = 1) readonly buffer Inputs { vec4 inputs[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Outputs { vec4 outputs[]; };

layout(push_constant) uniform Push {
    DetailNoiseChannel channel;
    uint mode;
    uint count;
    uint pad0;
    uint pad1;
};

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    if (mode == 0u) {
        ivec3 size = textureSize(noise, 0);
        ivec3 p = ivec3(int(i) % size.x, (int(i) / size.x) % size.y, int(i) / (size.x * size.y));
        outputs[i] = texelFetch(noise, p, 0);
    } else if (mode == 1u) {
        outputs[i] = textureLod(noise, inputs[i].xyz, 0.0);
    } else {
        float fbm = detail_noise_fbm(channel, inputs[i].xyz);
        outputs[i] = vec4(fbm, detail_noise_remap(channel, fbm), 0.0, 0.0);
    }
}
