// A fog model's field as the tile composite reads it from the model tile atlas: the mapping
// and the filtering of src/voxel/fog_model_field.h (the one CPU definition, which the
// composite's CPU twin uses), here through the model's tile table and the atlas slots.
// Empty and uniform tiles sample as their one value; a compressed tile is filtered
// trilinearly from its 8 texels inside the tile (texelFetch, weights in float, so that the
// arithmetic is the CPU's, not a sampler's fixed-point weights). Outside the lattice the
// density is 0 and the distance the larger of the clamped sample's and the distance to the
// lattice's box.
//
// A function *body* header (see scene_sdf_body.h). Before including it (after
// world_volume.h), each side defines:
//   uvec4 world_model_tile_entry(uint index);   an entry of the tile table
//   vec2 world_model_atlas_texel(ivec3 texel);  (distance scalar, density) of a model atlas
//                                                texel, each in [0, 1] as stored

// (distance in model metres, density) at a model-space position; `slots` the model atlas's
// tiles per axis.
vec2 world_model_sample(GpuWorldModel m, vec3 position, uvec3 slots) {
    float voxel = m.origin_voxel.w;
    vec3 lattice = (position - vec3(m.origin_voxel)) / voxel;
    uvec3 tiles = uvec3(m.tiles.x, m.tiles.y, m.tiles.z);
    vec3 extent = vec3(tiles) * float(FOG_TILE_SPAN);
    vec3 clamped = clamp(lattice, vec3(0.0f), extent);
    float outside = length(lattice - clamped) * voxel;
    uvec3 tile = min(fog_tile_of(clamped), tiles - uvec3(1u));
    vec3 local = clamp(clamped - vec3(tile) * float(FOG_TILE_SPAN), vec3(0.0f), vec3(float(FOG_TILE_SPAN)));
    uvec4 e = world_model_tile_entry(m.tiles.w + (tile.z * tiles.y + tile.y) * tiles.x + tile.x);
    if (e.x != WORLD_MODEL_TILE_RESIDENT) {
        // An absent tile cannot be read: the pass refuses a write that needs one. Should one
        // slip through, it holds no fog and allows no step.
        if (e.x == WORLD_MODEL_TILE_ABSENT) return vec2(0.0f, 0.0f);
        float density = uintBitsToFloat(e.z), distance = uintBitsToFloat(e.w);
        return outside > 0.0f ? vec2(max(distance, outside), 0.0f) : vec2(distance, density);
    }
    vec3 base = min(floor(local), vec3(float(FOG_TILE_TEXELS - 2u)));
    vec3 f = local - base;
    ivec3 at = ivec3(world_atlas_tile(e.y, slots) * FOG_TILE_TEXELS) + ivec3(base);
    float distance = 0.0f, density = 0.0f;
    for (uint c = 0u; c < 8u; ++c) {
        uvec3 o = uvec3(c & 1u, (c >> 1u) & 1u, (c >> 2u) & 1u);
        float wx = o.x != 0u ? f.x : 1.0f - f.x;
        float wy = o.y != 0u ? f.y : 1.0f - f.y;
        float wz = o.z != 0u ? f.z : 1.0f - f.z;
        float weight = wx * wy * wz;
        vec2 t = world_model_atlas_texel(at + ivec3(o));
        distance += weight * fog_distance_from_unorm(t.x, m.encoding.x);
        density += weight * t.y * m.encoding.y;
    }
    return outside > 0.0f ? vec2(max(distance, outside), 0.0f) : vec2(distance, density);
}
