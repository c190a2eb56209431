// The world volume (talk: "Voxel Fog - World Volume"): a grid of cells over the playable
// area, one R16_UINT indirection texel per cell (15-bit tile address, 1-bit empty flag),
// and an atlas of 16^3-texel tiles in three block-compressed layers. A tile spans its cell
// with 15 voxels along each axis and shares its border plane with the next cell's tile
// (texel 15 of cell c is texel 0 of cell c + 1, as fog model tiles do: fog_tile.h), so a
// trilinear fetch inside the tile's half-voxel border is seamless.
//
// This header holds the layout, the layers' encodings and the composite's combination of
// instances; world_volume_body.h holds the one sampling function and the model field the
// composite reads. Both compile as GLSL and C++ (common.h).
//
// Layers and encodings (what one filtered fetch returns, before decoding):
//   distance  BC1, scalar encoding (block_compression.h), conservative: u = (d / range + 1) / 2
//             with range = WORLD_DISTANCE_RANGE_VOXELS voxels, 0.5 at the fog's surface.
//   density   BC5: R = the summed model density / WORLD_DENSITY_MAX (linear, clamped);
//             G = the extinction per unit density k (1/m, the instances' materials weighted
//             by density) on a log scale over [WORLD_K_MIN, WORLD_K_MAX].
//             sigma_t = density x k.
//   material  BC3: RGB = the scattering albedo (weighted by density), A = the material id / 11,
//             id = danger class x 4 + noise type (12 ids, 23.2 8-bit steps apart): the
//             detail noise channel and the barrier's danger class (none, dangerous, deadly).
//             The danger class is the high part, so that filtering between fog of no danger
//             and deadly fog passes through dangerous fog, never back to none (monotone).
// Precision (8-bit BC endpoints; one 8-bit step is 1/255): density 2/255 = 0.0078 per step
// plus BC4's in-block rounding (about 1/14 of a block's range); k to 4.2% per step (2.1%
// for a block of one material); albedo to BC1's colour error (a few steps). Thin fog is a
// material of small k (down to 1e-4 /m, 30 km visibility), dense fog one of large k (up to
// 4 /m): the log scale keeps the same relative precision over the whole range, where a
// linear one would leave thin fog a fraction of one step.
// The material id decodes to the nearest id. BC3's alpha is BC4's: 8 levels evenly spaced
// between two 8-bit endpoints per 4x4 block. A block of one or two ids holds them exactly
// (the endpoints). With the endpoints at a block's extreme ids, a block whose ids span s ids
// has every id within s / 14 of a level, so up to s = 6 it decodes exactly too (the levels'
// 8-bit rounding is 0.04 of an id); the search minimises the block's squared error, so this
// is what it beats on the whole block, not a bound per texel. A block of 3+ ids spanning 7
// or more (far-apart ids meeting: fog of no danger against deadly fog) can put an id off by
// one either way, which changes the noise type and, at a class's first or last id, the danger
// class (to the next class up or down). Measured (tests/world/tile_composite_gpu_test.cpp,
// lavapipe): a composite of five materials (ids 0, 1, 4, 6, 11) has 4 of 98,304 texels off
// by one id, one of three overlapping spheres of the three classes (ids 1, 7, 8) 2; all in
// blocks spanning 7+ ids (70 and 35 of 6,144 blocks), none in another danger class, none in
// the 166 blocks of 3+ ids spanning at most 6. Filtering then rounds the blend to the
// nearest id (a blend between two classes passes through the class between them).
#ifndef BRUME_SHARED_WORLD_VOLUME_H
#define BRUME_SHARED_WORLD_VOLUME_H

#include "shared/common.h"
#include "shared/fog_tile.h"

BR_NAMESPACE_BEGIN

BR_CONST uint WORLD_INDIRECTION_EMPTY = 0x8000u;    // the talk's 1-bit empty flag
BR_CONST uint WORLD_INDIRECTION_ADDRESS = 0x7fffu;  // the 15-bit tile address

// Distances are stored within +-range: a march steps at least that far anyway, and four
// voxels keep the scalar encoding's four levels per block close together (as fog models).
BR_CONST float WORLD_DISTANCE_RANGE_VOXELS = 4.0f;
// The summed density the layer holds: two overlapping instances at their model's full
// density. More is clamped (the extinction beyond it is lost; documented).
BR_CONST float WORLD_DENSITY_MAX = 2.0f;
// The extinction per unit density the layer holds (1/m): materials outside are refused.
BR_CONST float WORLD_K_MIN = 1.0e-4f;
BR_CONST float WORLD_K_MAX = 4.0f;
// The detail noise's channels (types) and the barrier's danger classes (brume::DangerClass:
// none, dangerous, deadly); the material layer's alpha holds the material id / 11.
BR_CONST uint WORLD_NOISE_TYPES = 4u;
BR_CONST uint WORLD_DANGER_NONE = 0u;
BR_CONST uint WORLD_DANGER_DANGEROUS = 1u;
BR_CONST uint WORLD_DANGER_DEADLY = 2u;
BR_CONST uint WORLD_DANGER_CLASSES = 3u;
BR_CONST uint WORLD_MATERIAL_IDS = WORLD_DANGER_CLASSES * WORLD_NOISE_TYPES;
// sqrt(3) / 2 voxels: the most a trilinear blend of a 1-Lipschitz distance's samples can
// exceed the distance (at a cell's centre). Taken off every stored distance so that the
// world volume's *filtered* distance stays a lower bound, as the bake does for models.
BR_CONST float WORLD_FILTER_MARGIN_VOXELS = 0.8660254f;

// What the sampling function and the composite need of the world (std430; 64 bytes, a
// push constant block).
struct GpuWorldVolume {
    vec4 origin_cell;   // xyz: world position of cell (0,0,0)'s corner (m); w: cell size (m)
    uvec4 cells;        // xyz: cells along each axis; w: atlas tile slots
    uvec4 atlas_tiles;  // xyz: tiles along each axis of the atlas images; w unused
    vec4 encoding;      // x: distance range (m); y: voxel size (m); zw unused
};
BR_STATIC_ASSERT_SIZE(GpuWorldVolume, 64);

// One fog model the composite reads (std430).
struct GpuWorldModel {
    vec4 origin_voxel;  // xyz: model-space position of lattice point 0 (m); w: voxel size (m)
    uvec4 tiles;        // xyz: tiles along each axis; w: its first entry in the tile table
    vec4 encoding;      // x: distance range (m); y: density scale; zw unused
};
BR_STATIC_ASSERT_SIZE(GpuWorldModel, 48);

// A model tile's entry in the tile table: x its state, y its model atlas slot (resident),
// z and w the bits of its one density and distance (empty and uniform tiles).
BR_CONST uint WORLD_MODEL_TILE_EMPTY = 0u;
BR_CONST uint WORLD_MODEL_TILE_UNIFORM = 1u;
BR_CONST uint WORLD_MODEL_TILE_RESIDENT = 2u;
BR_CONST uint WORLD_MODEL_TILE_ABSENT = 3u;  // compressed, not in the model atlas

// One placed instance (std430).
struct GpuWorldInstance {
    mat4 world_to_model;  // world metres -> model metres
    vec4 albedo_scale;    // rgb: scattering albedo; w: model metres -> world metres
    vec4 material;        // x: extinction per unit density (1/m); y: noise type; z: danger
                          // class (WORLD_DANGER_*); w unused
    uvec4 model;          // x: index into the model list; yzw unused
};
BR_STATIC_ASSERT_SIZE(GpuWorldInstance, 112);

// One tile to write this frame (std430): its cell, its atlas slot and its instances (a
// range of the instance index list).
struct GpuTileWrite {
    uvec4 cell;       // xyz: the cell; w: atlas slot
    uvec4 instances;  // x: first entry in the instance index list; y: count; zw unused
};
BR_STATIC_ASSERT_SIZE(GpuTileWrite, 32);

// ---- Atlas layout ------------------------------------------------------------------------
// Slot a lies at tile (a % x, (a / x) % y, a / (x y)) of an atlas of `tiles` tiles per axis.
BR_INLINE uvec3 world_atlas_tile(uint address, uvec3 tiles) {
    return uvec3(address % tiles.x, (address / tiles.x) % tiles.y, address / (tiles.x * tiles.y));
}

// The world position of world texel g (integer: cell x 15 + texel), identical for texel 15 of
// a cell and texel 0 of the next, so both tiles composite the very same position.
BR_INLINE vec3 world_texel_position(GpuWorldVolume w, uvec3 g) {
    return vec3(w.origin_cell) + vec3(g) * w.encoding.y;
}

// ---- Encodings ---------------------------------------------------------------------------
BR_INLINE float world_k_to_unorm(float k) {
    return clamp(log(k / WORLD_K_MIN) / log(WORLD_K_MAX / WORLD_K_MIN), 0.0f, 1.0f);
}
BR_INLINE float world_k_from_unorm(float u) {
    return WORLD_K_MIN * exp(u * log(WORLD_K_MAX / WORLD_K_MIN));
}
// The material id of a noise type and a danger class, and back (the id's low and high part).
BR_INLINE uint world_material_id(uint noise_type, uint danger) { return danger * WORLD_NOISE_TYPES + noise_type; }
BR_INLINE uint world_material_noise(uint id) { return id % WORLD_NOISE_TYPES; }
BR_INLINE uint world_material_danger(uint id) { return id / WORLD_NOISE_TYPES; }
BR_INLINE float world_material_to_unorm(uint id) { return float(id) / float(WORLD_MATERIAL_IDS - 1u); }
// The nearest id to a (filtered) alpha.
BR_INLINE uint world_material_from_unorm(float a) {
    return uint(clamp(a * float(WORLD_MATERIAL_IDS - 1u) + 0.5f, 0.0f, float(WORLD_MATERIAL_IDS - 1u)));
}

// What the world volume holds at a point.
struct WorldFogSample {
    float distance;    // signed distance to the fog (m), a lower bound (see the sampler)
    float density;     // summed model density (dimensionless)
    float extinction;  // sigma_t (1/m) = density x k
    vec3 albedo;       // scattering albedo, sigma_s = albedo x sigma_t
    uint noise_type;   // detail noise channel
    uint danger;       // the barrier's danger class (WORLD_DANGER_*)
};

BR_INLINE WorldFogSample world_no_fog(float distance) {
    WorldFogSample s;
    s.distance = distance;
    s.density = 0.0f;
    s.extinction = 0.0f;
    s.albedo = vec3(0.0f);
    s.noise_type = 0u;
    s.danger = WORLD_DANGER_NONE;
    return s;
}

// The three layers' filtered values decoded: field = (distance u, density u, k u, unused),
// material = (albedo rgb, material id a).
BR_INLINE WorldFogSample world_decode(vec4 field, vec4 material, float range) {
    WorldFogSample s;
    s.distance = fog_distance_from_unorm(field.x, range);
    s.density = field.y * WORLD_DENSITY_MAX;
    s.extinction = s.density * world_k_from_unorm(field.z);
    s.albedo = vec3(material);
    uint id = world_material_from_unorm(material.w);
    s.noise_type = world_material_noise(id);
    s.danger = world_material_danger(id);
    return s;
}

// What the barrier's seed reads of the fog at a point (shared/barrier_seed_body.h,
// barrier_classification_at): x the density of harmful fog, that is of class dangerous *or*
// deadly, y the density of deadly fog. Deadly fog is dangerous fog too (shared/barrier.h), and
// x counts it so that the filtered classification stays right where dangerous fog meets
// deadly fog: x does not dip between them, so no dangerous interface runs through harmful
// fog. barrier_seed_class tests max(x, y) for dangerous, which is x here (x >= y), and y for
// deadly; fog of class none is in neither.
BR_INLINE vec2 world_barrier_classification(WorldFogSample s) {
    return vec2(s.danger >= WORLD_DANGER_DANGEROUS ? s.density : 0.0f,
                s.danger == WORLD_DANGER_DEADLY ? s.density : 0.0f);
}

// ---- The composite's combination of instances ---------------------------------------------
// Distances by minimum (model metres x scale), densities added, the extinction per unit
// density and the albedo weighted by density, the noise type of the densest contributor, the
// danger class the highest of those that give density (> 0): a texel holding any harmful fog
// is harmful, so the barrier errs towards warning. Where no instance has density the
// material of the nearest one (smallest distance), its danger class included, is kept, so
// that filtering towards a fog's edge blends its own material, not an arbitrary one.
struct WorldTexelAccum {
    float distance;     // m
    float density;      // summed
    float density_k;    // sum of density x k
    vec3 density_albedo;
    float densest;
    uint densest_noise;
    uint danger;    // the highest class among the instances with density
    float nearest;  // the smallest distance so far, for the material where no density is
    float nearest_k;
    vec3 nearest_albedo;
    uint nearest_noise;
    uint nearest_danger;
};

BR_INLINE WorldTexelAccum world_accum_begin(float range) {
    WorldTexelAccum a;
    a.distance = range;
    a.density = 0.0f;
    a.density_k = 0.0f;
    a.density_albedo = vec3(0.0f);
    a.densest = 0.0f;
    a.densest_noise = 0u;
    a.danger = WORLD_DANGER_NONE;
    a.nearest = 3.0e38f;
    a.nearest_k = WORLD_K_MIN;
    a.nearest_albedo = vec3(0.0f);
    a.nearest_noise = 0u;
    a.nearest_danger = WORLD_DANGER_NONE;
    return a;
}

// One instance's model sample (distance in model metres, density) into the texel.
BR_INLINE void world_accum_add(BR_INOUT(WorldTexelAccum) a, float model_distance, float density, GpuWorldInstance inst) {
    float d = model_distance * inst.albedo_scale.w;
    float k = inst.material.x;
    vec3 albedo = vec3(inst.albedo_scale);
    uint noise = uint(inst.material.y);
    uint danger = uint(inst.material.z);
    a.distance = min(a.distance, d);
    if (density > 0.0f) {
        a.density += density;
        a.density_k += density * k;
        a.density_albedo += density * albedo;
        if (density > a.densest) {
            a.densest = density;
            a.densest_noise = noise;
        }
        a.danger = max(a.danger, danger);
    }
    if (d < a.nearest) {
        a.nearest = d;
        a.nearest_k = k;
        a.nearest_albedo = albedo;
        a.nearest_noise = noise;
        a.nearest_danger = danger;
    }
}

// The texel's values in [0,1] for the three layers: field = (distance u, density u, k u),
// material = (albedo, material id a). The distance loses the filter margin (see above).
BR_INLINE void world_accum_encode(WorldTexelAccum a, float range, float voxel, BR_OUT(vec3) field, BR_OUT(vec4) material) {
    float d = a.distance - WORLD_FILTER_MARGIN_VOXELS * voxel;
    bool dense = a.density > 0.0f;
    float k = dense ? a.density_k / a.density : a.nearest_k;
    vec3 albedo = dense ? a.density_albedo / a.density : a.nearest_albedo;
    uint noise = dense ? a.densest_noise : a.nearest_noise;
    uint danger = dense ? a.danger : a.nearest_danger;
    field = vec3(fog_distance_to_unorm(d, range), min(a.density / WORLD_DENSITY_MAX, 1.0f), world_k_to_unorm(k));
    material = vec4(clamp(albedo, vec3(0.0f), vec3(1.0f)), world_material_to_unorm(world_material_id(noise, danger)));
}

BR_NAMESPACE_END

#endif
