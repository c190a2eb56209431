#version 460
// The world volume's tile composite (talk: "World Volume": "content updated on the GPU"):
// every instance listed for a tile write, sampled from the model tile atlas through its
// world -> model transform and combined (shared/world_volume.h: distances by minimum,
// densities added, materials weighted by density, the danger class the highest among the
// instances with density), into an uncompressed staging volume
// that the runtime block compression then encodes into the three layers. Write w fills the
// staging volume's z-slices 16 w .. 16 w + 15; one invocation is one world texel.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "shared/block_compression.h"
#include "shared/world_volume.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(push_constant) uniform Push {
    GpuWorldVolume world;
    uvec4 model_atlas;  // xyz: the model atlas's tiles per axis; w: the writes this frame
};
layout(std430, set = 0, binding = 0) readonly buffer Writes { GpuTileWrite writes[]; };
layout(std430, set = 0, binding = 1) readonly buffer InstanceList { uint instance_list[]; };
layout(std430, set = 0, binding = 2) readonly buffer Instances { GpuWorldInstance instances[]; };
layout(std430, set = 0, binding = 3) readonly buffer Models { GpuWorldModel models[]; };
layout(std430, set = 0, binding = 4) readonly buffer ModelTiles { uvec4 model_tiles[]; };
layout(set = 0, binding = 5) uniform sampler3D model_distance;  // BC1, scalar encoding
layout(set = 0, binding = 6) uniform sampler3D model_density;   // BC4
layout(r32f, set = 0, binding = 7) writeonly uniform image3D staging_distance;
layout(rg16f, set = 0, binding = 8) writeonly uniform image3D staging_density;
layout(rgba8, set = 0, binding = 9) writeonly uniform image3D staging_material;

uvec4 world_model_tile_entry(uint index) { return model_tiles[index]; }
vec2 world_model_atlas_texel(ivec3 texel) {
    vec3 rgb = texelFetch(model_distance, texel, 0).rgb;
    return vec2(dot(rgb, BC1_SCALAR_WEIGHTS), texelFetch(model_density, texel, 0).r);
}
#include "shared/world_model_body.h"

void main() {
    uvec3 id = gl_GlobalInvocationID;
    uint w = id.z / FOG_TILE_TEXELS;
    if (id.x >= FOG_TILE_TEXELS || id.y >= FOG_TILE_TEXELS || w >= model_atlas.w) return;
    GpuTileWrite tw = writes[w];
    uvec3 g = tw.cell.xyz * FOG_TILE_SPAN + uvec3(id.x, id.y, id.z % FOG_TILE_TEXELS);
    vec3 p = world_texel_position(world, g);
    WorldTexelAccum a = world_accum_begin(world.encoding.x);
    for (uint i = 0u; i < tw.instances.y; ++i) {
        GpuWorldInstance inst = instances[instance_list[tw.instances.x + i]];
        vec3 q = (inst.world_to_model * vec4(p, 1.0f)).xyz;
        vec2 s = world_model_sample(models[inst.model.x], q, model_atlas.xyz);
        world_accum_add(a, s.x, s.y, inst);
    }
    vec3 field;
    vec4 material;
    world_accum_encode(a, world.encoding.x, world.encoding.y, field, material);
    imageStore(staging_distance, ivec3(id), vec4(field.x));
    imageStore(staging_density, ivec3(id), vec4(field.y, field.z, 0.0f, 0.0f));
    imageStore(staging_material, ivec3(id), material);
}
