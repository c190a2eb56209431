// Reading the barrier field at a world position: trilinear between voxel centres (by hand,
// so that the GPU and the CPU agree to float rounding), clamped to the outermost centres
// inside the box; a position outside the box is beyond the field's reach.
//
// A function *body* header (no include guard, no namespace). Before including it, each side
// defines:
//   vec2 br_barrier_field_texel(ivec3 voxel);      the stored SNORM pair, in [-1, 1]
// and passes the box and the field's range (`box`: its box_origin and field) to each function.

bool barrier_within_box(BarrierQueryParams box, vec3 world) {
    vec3 t = world / box.field.x -
             vec3(ivec3(box.box_origin.x, box.box_origin.y, box.box_origin.z));
    float n = float(box.box_origin.w);
    return t.x >= 0.0f && t.y >= 0.0f && t.z >= 0.0f && t.x < n && t.y < n && t.z < n;
}

// Dangerous (x) and deadly (y) signed distance in metres at a position within the box.
vec2 barrier_distance_at(BarrierQueryParams box, vec3 world) {
    vec3 t = world / box.field.x -
             vec3(ivec3(box.box_origin.x, box.box_origin.y, box.box_origin.z)) - 0.5f;
    float last = float(box.box_origin.w - 1);
    t = clamp(t, vec3(0.0f), vec3(last));
    vec3 base = min(floor(t), vec3(last - 1.0f));
    vec3 f = t - base;
    ivec3 b = ivec3(base);
    vec2 v000 = br_barrier_field_texel(b);
    vec2 v100 = br_barrier_field_texel(b + ivec3(1, 0, 0));
    vec2 v010 = br_barrier_field_texel(b + ivec3(0, 1, 0));
    vec2 v110 = br_barrier_field_texel(b + ivec3(1, 1, 0));
    vec2 v001 = br_barrier_field_texel(b + ivec3(0, 0, 1));
    vec2 v101 = br_barrier_field_texel(b + ivec3(1, 0, 1));
    vec2 v011 = br_barrier_field_texel(b + ivec3(0, 1, 1));
    vec2 v111 = br_barrier_field_texel(b + ivec3(1, 1, 1));
    vec2 y0 = mix(mix(v000, v100, f.x), mix(v010, v110, f.x), f.y);
    vec2 y1 = mix(mix(v001, v101, f.x), mix(v011, v111, f.x), f.y);
    return mix(y0, y1, f.z) * box.field.y;
}
