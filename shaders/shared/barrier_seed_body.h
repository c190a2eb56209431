// The barrier's seed: the class of each voxel of the box (shared/barrier.h) from a
// classification source and an optional occupancy volume of the scene's geometry, each a 3D
// image with its own world mapping, filtered trilinearly by hand so that the GPU and the CPU
// twin interpolate identically. Texels outside a source read as 0 (no fog, no geometry): a
// source says nothing beyond its box.
//
// The classification is a small stage of its own so that the world volume can take its
// place: barrier_classification_at is all the seed reads of the fog.
//
// A function *body* header (no include guard, no namespace): GLSL includes it at global
// scope, C++ inside a class whose members are the accessors. Before including it, each side
// defines:
//   BarrierSeedParams seed;                              the pass's parameters
//   vec2 br_barrier_classification_texel(ivec3 texel);   dangerous and deadly density
//   float br_barrier_occupancy_texel(ivec3 texel);       geometry occupancy in [0, 1]

// Trilinear weights and the base texel of a world position in a source mapped by `map`
// (xyz: texel 0's corner, w: 1 / texel size).
ivec3 barrier_source_base(vec4 map, vec3 world, BR_OUT(vec3) f) {
    vec3 t = (world - vec3(map.x, map.y, map.z)) * map.w - 0.5f;
    vec3 base = floor(t);
    f = t - base;
    return ivec3(base);
}

bool barrier_texel_inside(ivec3 t, ivec4 extent) {
    return t.x >= 0 && t.y >= 0 && t.z >= 0 && t.x < extent.x && t.y < extent.y && t.z < extent.z;
}

float barrier_corner_weight(vec3 f, int corner) {
    float wx = (corner & 1) != 0 ? f.x : 1.0f - f.x;
    float wy = (corner & 2) != 0 ? f.y : 1.0f - f.y;
    float wz = (corner & 4) != 0 ? f.z : 1.0f - f.z;
    return wx * wy * wz;
}

// Dangerous (x) and deadly (y) fog density at a world position.
vec2 barrier_classification_at(vec3 world) {
    vec3 f;
    ivec3 base = barrier_source_base(seed.classification_map, world, f);
    vec2 sum = vec2(0.0f);
    for (int corner = 0; corner < 8; ++corner) {
        ivec3 t = base + ivec3(corner & 1, (corner >> 1) & 1, (corner >> 2) & 1);
        if (barrier_texel_inside(t, seed.classification_extent))
            sum += barrier_corner_weight(f, corner) * br_barrier_classification_texel(t);
    }
    return sum;
}

float barrier_occupancy_at(vec3 world) {
    if (seed.occupancy_extent.w == 0) return 0.0f;
    vec3 f;
    ivec3 base = barrier_source_base(seed.occupancy_map, world, f);
    float sum = 0.0f;
    for (int corner = 0; corner < 8; ++corner) {
        ivec3 t = base + ivec3(corner & 1, (corner >> 1) & 1, (corner >> 2) & 1);
        if (barrier_texel_inside(t, seed.occupancy_extent))
            sum += barrier_corner_weight(f, corner) * br_barrier_occupancy_texel(t);
    }
    return sum;
}

// The world position of voxel v's centre.
vec3 barrier_voxel_world(uvec3 v) {
    return barrier_voxel_centre(ivec3(seed.box_origin.x, seed.box_origin.y, seed.box_origin.z), v,
                                seed.thresholds.z);
}

// The class of voxel v: geometry holds no fog; deadly fog is dangerous fog too.
uint barrier_seed_class(uvec3 v) {
    vec3 world = barrier_voxel_world(v);
    if (barrier_occupancy_at(world) >= seed.thresholds.y) return BARRIER_GEOMETRY;
    vec2 density = barrier_classification_at(world);
    uint cls = 0u;
    if (max(density.x, density.y) >= seed.thresholds.x) cls |= BARRIER_DANGEROUS;
    if (density.y >= seed.thresholds.x) cls |= BARRIER_DEADLY;
    return cls;
}
