#version 460
#extension GL_GOOGLE_include_directive : require
// Barrier classify: the world volume's voxel fog as the barrier seed's classification source,
// one texel per voxel of the box: the density of dangerous and of deadly fog at the voxel's
// centre, through the one sampling function (shared/world_volume_body.h) and the danger class
// the material layer holds (world_barrier_classification, shared/world_volume.h).
#include "shared/barrier.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(push_constant) uniform Push { BarrierClassifyParams classify; };
layout(set = 0, binding = 0) uniform usampler3D world_indirection;
layout(set = 0, binding = 1) uniform sampler3D world_density;
layout(set = 0, binding = 2) uniform sampler3D world_material;
layout(rg16f, set = 0, binding = 3) writeonly uniform image3D classification;

uint world_indirection_texel(ivec3 cell) { return texelFetch(world_indirection, cell, 0).r; }
// The distance layer is not needed: the classes come from the density and the material.
void world_layers_filtered(vec3 uvw, out vec4 field, out vec4 material) {
    field = vec4(0.5f, textureLod(world_density, uvw, 0.0f).rg, 0.0f);
    material = textureLod(world_material, uvw, 0.0f);
}
#include "shared/world_volume_body.h"

void main() {
    uvec3 v = gl_GlobalInvocationID;
    uint n = uint(classify.box_origin.w);
    if (any(greaterThanEqual(v, uvec3(n)))) return;
    vec3 p = barrier_voxel_centre(classify.box_origin.xyz, v, classify.voxel.x);
    vec2 c = world_barrier_classification(world_volume_sample(classify.world, p));
    imageStore(classification, ivec3(v), vec4(c, 0.0f, 0.0f));
}
