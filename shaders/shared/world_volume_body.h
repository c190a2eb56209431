// The world volume's one sampling function: a world position -> its cell -> the indirection
// texel (empty flag, 15-bit address) -> the tile's place in the atlas -> one trilinear fetch
// of the three layers inside the tile's half-voxel border -> the decoded field. The later
// ray march, the shadow volume and the reference renderer all call it, so all three read
// the same field.
//
// A function *body* header (see scene_sdf_body.h): GLSL includes it at global scope through
// samplers, C++ inside a class over the decoded layers (src/world/world_volume_field.h).
// Before including it (after world_volume.h), each side defines:
//   uint world_indirection_texel(ivec3 cell);   the indirection texel of a cell in the grid
//   void world_layers_filtered(vec3 uvw, BR_OUT(vec4) field, BR_OUT(vec4) material);
//        the trilinear fetch of the atlas at normalised coordinate uvw (texel centres at
//        (i + 0.5) / size, as a sampler with linear filtering and clamp to edge):
//        field = (distance layer's scalar, density layer's R, G, unused), material = RGBA.
//
// Outside the grid there is no fog and the distance is the distance to the grid's box; in an
// empty cell there is no fog and the distance is the distance to the cell's nearest face.
// Both are lower bounds of the distance to any fog (the fog lies inside the grid, outside
// the empty cell). A non-finite position samples as no fog at distance 0 (no step allowed).

WorldFogSample world_volume_sample(GpuWorldVolume w, vec3 p) {
    vec3 rel = p - vec3(w.origin_cell);
    if (any(isnan(rel)) || any(isinf(rel))) return world_no_fog(0.0f);
    float cell_size = w.origin_cell.w;
    vec3 extent = vec3(w.cells.x, w.cells.y, w.cells.z) * cell_size;
    vec3 inside = clamp(rel, vec3(0.0f), extent);
    float outside = length(rel - inside);
    if (outside > 0.0f) return world_no_fog(outside);
    // The world lattice (voxels from the grid's corner), as world_texel_position places it.
    float voxel = w.encoding.y;
    vec3 g = inside / voxel;
    uvec3 cell = min(fog_tile_of(g), uvec3(w.cells.x, w.cells.y, w.cells.z) - uvec3(1u));
    vec3 local = clamp(g - vec3(cell) * float(FOG_TILE_SPAN), vec3(0.0f), vec3(float(FOG_TILE_SPAN)));
    uint texel = world_indirection_texel(ivec3(cell));
    if ((texel & WORLD_INDIRECTION_EMPTY) != 0u) {
        vec3 f = local * voxel;
        vec3 to_far = vec3(cell_size) - f;
        return world_no_fog(max(min(min(f.x, min(f.y, f.z)), min(to_far.x, min(to_far.y, to_far.z))), 0.0f));
    }
    uvec3 tiles = uvec3(w.atlas_tiles.x, w.atlas_tiles.y, w.atlas_tiles.z);
    uvec3 tile = world_atlas_tile(texel & WORLD_INDIRECTION_ADDRESS, tiles);
    vec3 uvw = (vec3(tile) * float(FOG_TILE_TEXELS) + local + vec3(0.5f)) / (vec3(tiles) * float(FOG_TILE_TEXELS));
    vec4 field;
    vec4 material;
    world_layers_filtered(uvw, field, material);
    return world_decode(field, material, w.encoding.x);
}
