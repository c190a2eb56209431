#version 460
#extension GL_GOOGLE_include_directive : require
// Barrier classify: the world volume's voxel fog as the barrier seed's classification source,
// one texel per voxel of the box: the density of dangerous and of deadly fog at the voxel's
// centre, through the one sampling function (shared/world_volume_body.h), its filter done by
// hand, and the danger class the material layer holds (world_barrier_classification,
// shared/world_volume.h).
#include "shared/barrier.h"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(push_constant) uniform Push { BarrierClassifyParams classify; };
layout(set = 0, binding = 0) uniform usampler3D world_indirection;
layout(set = 0, binding = 1) uniform sampler3D world_density;
layout(set = 0, binding = 2) uniform sampler3D world_material;
layout(rg16f, set = 0, binding = 3) writeonly uniform image3D classification;

uint world_indirection_texel(ivec3 cell) { return texelFetch(world_indirection, cell, 0).r; }
// The trilinear filter by hand, over the decoded texels (texelFetch), with the weights in
// float and in the order the CPU's field (src/world/world_volume_field.cpp) sums them: the
// classes are a threshold of this density, and a sampler's 8-bit weights and rounded lerps
// (up to 1.5 8-bit steps on lavapipe, otherwise on other devices) would move the interface
// wherever the density lies near the threshold. The distance layer is not needed.
void world_layers_filtered(vec3 uvw, out vec4 field, out vec4 material) {
    ivec3 size = textureSize(world_density, 0);
    vec3 x = uvw * vec3(size) - 0.5f;
    vec3 base = floor(x);
    vec3 f = x - base;
    field = vec4(0.0f);
    material = vec4(0.0f);
    for (uint c = 0u; c < 8u; ++c) {
        ivec3 o = ivec3(int(c & 1u), int((c >> 1u) & 1u), int((c >> 2u) & 1u));
        ivec3 t = clamp(ivec3(base) + o, ivec3(0), size - ivec3(1));
        float w = (o.x != 0 ? f.x : 1.0f - f.x) * (o.y != 0 ? f.y : 1.0f - f.y) *
                  (o.z != 0 ? f.z : 1.0f - f.z);
        field += w * vec4(0.0f, texelFetch(world_density, t, 0).rg, 0.0f);
        material += w * texelFetch(world_material, t, 0);
    }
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
