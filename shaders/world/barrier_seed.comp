#version 460
#extension GL_GOOGLE_include_directive : require
// Barrier seed: the class of each voxel of the camera-centred box (dangerous fog, deadly fog,
// geometry) from the classification source and the scene's occupancy (shared/barrier_seed_body.h).
#include "shared/barrier.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(push_constant) uniform Push { BarrierSeedParams seed; };
layout(set = 0, binding = 0) uniform sampler3D classification;  // rg: dangerous, deadly density
layout(set = 0, binding = 1) uniform sampler3D occupancy;       // r: geometry in [0, 1]
layout(r8ui, set = 0, binding = 2) writeonly uniform uimage3D classes;

vec2 br_barrier_classification_texel(ivec3 t) { return texelFetch(classification, t, 0).rg; }
float br_barrier_occupancy_texel(ivec3 t) { return texelFetch(occupancy, t, 0).r; }

#include "shared/barrier_seed_body.h"

void main() {
    uvec3 v = gl_GlobalInvocationID;
    if (any(greaterThanEqual(v, uvec3(uint(seed.box_origin.w))))) return;
    imageStore(classes, ivec3(v), uvec4(barrier_seed_class(v)));
}
