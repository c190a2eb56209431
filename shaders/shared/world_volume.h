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
//   material  BC3: RGB = the scattering albedo (weighted by density), A = noise type / 3
//             (the detail noise's four channels land on 0, 85, 170, 255 exactly).
// Precision (8-bit BC endpoints; one 8-bit step is 1/255): density 2/255 = 0.0078 per step
// plus BC4's in-block rounding (about 1/14 of a block's range); k to 4.2% per step (2.1%
// for a block of one material); albedo to BC1's colour error (a few steps); the noise type
// exactly (one type per block, or the nearest after filtering). Thin fog is a material of
// small k (down to 1e-4 /m, 30 km visibility), dense fog one of large k (up to 4 /m): the
// log scale keeps the same relative precision over the whole range, where a linear one
// would leave thin fog a fraction of one step.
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
// The detail noise's channels (types); the material layer's alpha holds type / 3.
BR_CONST uint WORLD_NOISE_TYPES = 4u;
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
    vec4 material;        // x: extinction per unit density (1/m); y: noise type; zw unused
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
BR_INLINE float world_noise_to_unorm(uint type) { return float(type) / float(WORLD_NOISE_TYPES - 1u); }
BR_INLINE uint world_noise_from_unorm(float a) {
    return uint(clamp(a * float(WORLD_NOISE_TYPES - 1u) + 0.5f, 0.0f, float(WORLD_NOISE_TYPES - 1u)));
}

// What the world volume holds at a point.
struct WorldFogSample {
    float distance;    // signed distance to the fog (m), a lower bound (see the sampler)
    float density;     // summed model density (dimensionless)
    float extinction;  // sigma_t (1/m) = density x k
    vec3 albedo;       // scattering albedo, sigma_s = albedo x sigma_t
    uint noise_type;   // detail noise channel
};

BR_INLINE WorldFogSample world_no_fog(float distance) {
    WorldFogSample s;
    s.distance = distance;
    s.density = 0.0f;
    s.extinction = 0.0f;
    s.albedo = vec3(0.0f);
    s.noise_type = 0u;
    return s;
}

// The three layers' filtered values decoded: field = (distance u, density u, k u, unused),
// material = (albedo rgb, noise a).
BR_INLINE WorldFogSample world_decode(vec4 field, vec4 material, float range) {
    WorldFogSample s;
    s.distance = fog_distance_from_unorm(field.x, range);
    s.density = field.y * WORLD_DENSITY_MAX;
    s.extinction = s.density * world_k_from_unorm(field.z);
    s.albedo = vec3(material);
    s.noise_type = world_noise_from_unorm(material.w);
    return s;
}

// ---- The composite's combination of instances ---------------------------------------------
// Distances by minimum (model metres x scale), densities added, the extinction per unit
// density and the albedo weighted by density, the noise type of the densest contributor.
// Where no instance has density the material of the nearest one (smallest distance) is kept,
// so that filtering towards a fog's edge blends its own material, not an arbitrary one.
struct WorldTexelAccum {
    float distance;     // m
    float density;      // summed
    float density_k;    // sum of density x k
    vec3 density_albedo;
    float densest;
    uint densest_noise;
    float nearest;  // the smallest distance so far, for the material where no density is
    float nearest_k;
    vec3 nearest_albedo;
    uint nearest_noise;
};

BR_INLINE WorldTexelAccum world_accum_begin(float range) {
    WorldTexelAccum a;
    a.distance = range;
    a.density = 0.0f;
    a.density_k = 0.0f;
    a.density_albedo = vec3(0.0f);
    a.densest = 0.0f;
    a.densest_noise = 0u;
    a.nearest = 3.0e38f;
    a.nearest_k = WORLD_K_MIN;
    a.nearest_albedo = vec3(0.0f);
    a.nearest_noise = 0u;
    return a;
}

// One instance's model sample (distance in model metres, density) into the texel.
BR_INLINE void world_accum_add(BR_INOUT(WorldTexelAccum) a, float model_distance, float density, GpuWorldInstance inst) {
    float d = model_distance * inst.albedo_scale.w;
    float k = inst.material.x;
    vec3 albedo = vec3(inst.albedo_scale);
    uint noise = uint(inst.material.y);
    a.distance = min(a.distance, d);
    if (density > 0.0f) {
        a.density += density;
        a.density_k += density * k;
        a.density_albedo += density * albedo;
        if (density > a.densest) {
            a.densest = density;
            a.densest_noise = noise;
        }
    }
    if (d < a.nearest) {
        a.nearest = d;
        a.nearest_k = k;
        a.nearest_albedo = albedo;
        a.nearest_noise = noise;
    }
}

// The texel's values in [0,1] for the three layers: field = (distance u, density u, k u),
// material = (albedo, noise a). The distance loses the filter margin (see above).
BR_INLINE void world_accum_encode(WorldTexelAccum a, float range, float voxel, BR_OUT(vec3) field, BR_OUT(vec4) material) {
    float d = a.distance - WORLD_FILTER_MARGIN_VOXELS * voxel;
    bool dense = a.density > 0.0f;
    float k = dense ? a.density_k / a.density : a.nearest_k;
    vec3 albedo = dense ? a.density_albedo / a.density : a.nearest_albedo;
    uint noise = dense ? a.densest_noise : a.nearest_noise;
    field = vec3(fog_distance_to_unorm(d, range), min(a.density / WORLD_DENSITY_MAX, 1.0f), world_k_to_unorm(k));
    material = vec4(clamp(albedo, vec3(0.0f), vec3(1.0f)), world_noise_to_unorm(noise));
}

BR_NAMESPACE_END

#endif
