#version 460
// The world volume's sampling function (shared/world_volume_body.h) through samplers, at
// positions from a buffer (mode 0), or summed along rays by a fine midpoint march (mode 1:
// positions[2 i] the ray's start, positions[2 i + 1] its end, xyz; w of the end the steps),
// so that tests compare it with the C++ side over the decoded layers.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "shared/world_volume.h"

layout(local_size_x = 64) in;
layout(push_constant) uniform Push {
    GpuWorldVolume world;
    uvec4 probe;  // x: mode; y: count
};
layout(set = 0, binding = 0) uniform usampler3D indirection;
layout(set = 0, binding = 1) uniform sampler3D distance_layer;
layout(set = 0, binding = 2) uniform sampler3D density_layer;
layout(set = 0, binding = 3) uniform sampler3D material_layer;
layout(std430, set = 0, binding = 4) readonly buffer Positions { vec4 positions[]; };
// mode 0: (distance, density, extinction, noise type), (albedo, danger class) per position;
// mode 1: (optical depth, 0, 0, 0), 0 per ray
layout(std430, set = 0, binding = 5) writeonly buffer Samples { vec4 samples[]; };

#include "shared/block_compression.h"

uint world_indirection_texel(ivec3 cell) { return texelFetch(indirection, cell, 0).r; }
void world_layers_filtered(vec3 uvw, out vec4 field, out vec4 material) {
    field = vec4(dot(textureLod(distance_layer, uvw, 0.0f).rgb, BC1_SCALAR_WEIGHTS),
                 textureLod(density_layer, uvw, 0.0f).rg, 0.0f);
    material = textureLod(material_layer, uvw, 0.0f);
}
#include "shared/world_volume_body.h"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= probe.y) return;
    if (probe.x == 0u) {
        WorldFogSample s = world_volume_sample(world, positions[i].xyz);
        samples[2u * i] = vec4(s.distance, s.density, s.extinction, float(s.noise_type));
        samples[2u * i + 1u] = vec4(s.albedo, float(s.danger));
        return;
    }
    vec3 a = positions[2u * i].xyz, b = positions[2u * i + 1u].xyz;
    uint steps = uint(positions[2u * i + 1u].w);
    float dt = length(b - a) / float(steps);
    float tau = 0.0f;
    for (uint k = 0u; k < steps; ++k)
        tau += world_volume_sample(world, mix(a, b, (float(k) + 0.5f) / float(steps))).extinction * dt;
    samples[2u * i] = vec4(tau, 0.0f, 0.0f, 0.0f);
    samples[2u * i + 1u] = vec4(0.0f);
}
