// The barrier distance field (talk: "Voxel Fog - Barrier"): around the camera, a box of N^3
// voxels (the talk's 128^3 at 1 m) holding per voxel the signed distance to the dangerous
// fog's interface (R) and to the deadly fog's (G), negative inside, as R16G16_SNORM over
// +-range (half the box: 64 m for the talk's box).
//
// The transform works on four site sets at once, one per lane of a uvec4, in this order:
// the voxels inside dangerous fog, those outside it, the voxels inside deadly fog and those
// outside it. For each voxel it finds the nearest site of each set; a voxel inside a class
// then measures its distance to the nearest voxel outside, and the reverse. A site is a
// voxel's coordinates packed into 30 bits (10 per axis, so N <= 1024), BARRIER_NO_SITE when
// the set has none within reach.
//
// Distances are in voxels between voxel centres until barrier_signed_voxels turns them into
// the distance to the interface, which lies half a voxel short of the nearest voxel of the
// other class (exact for an interface along a voxel face; at most half a voxel off for any
// other, the field's resolution).
#ifndef BRUME_SHARED_BARRIER_H
#define BRUME_SHARED_BARRIER_H

#include "shared/common.h"
#include "shared/world_volume.h"

BR_NAMESPACE_BEGIN

// Seed classes, one bit each (the seed image is r8ui). Deadly fog is dangerous fog too: the
// dangerous distance is how far a player is from harm, and deadly fog harms; were it not,
// the dangerous interface would run between the two fogs, inside harmful fog.
BR_CONST uint BARRIER_DANGEROUS = 1u;
BR_CONST uint BARRIER_DEADLY = 2u;
// Solid geometry: holds no fog (fog inside rock is nowhere a player can be), so a voxel of
// geometry is outside both classes; it is marked for debugging and for later consumers.
BR_CONST uint BARRIER_GEOMETRY = 4u;

BR_CONST uint BARRIER_NO_SITE = 0xffffffffu;
// Squared distance of a missing site: larger than any in a 1024^3 box (3 * 1024^2 ~ 3e6),
// and its square root (3e7 voxels) saturates any field.
BR_CONST float BARRIER_FAR2 = 1.0e15f;
// The coarsest level of the hierarchy has this many voxels along an edge: an exact search
// there costs 8^3 sites per voxel.
BR_CONST uint BARRIER_COARSEST = 8u;
// The refinement looks at the sites within this many voxels of its level around the site
// found so far: 2 (5^3 voxels) above level 0, 1 (3^3) at level 0, where it costs the most
// (8x the voxels of level 1). Against the exact transform at 128^3 on spheres: 1 everywhere
// gives a mean error of 0.032 voxel, 2 everywhere 0.006 for 3x the level-0 cost.
BR_INLINE int barrier_site_reach(uint k) {
    return k > 0u ? 2 : 1;
}
// The field's smallest and largest edges (powers of two): the hierarchy needs at least one
// level above the coarsest, and the sites' 10-bit coordinates allow 1024; 256^3 is the
// largest whose level-0 site image (16 B a voxel, 256 MiB) is reasonable.
BR_CONST uint BARRIER_MIN_RESOLUTION = 16u;
BR_CONST uint BARRIER_MAX_RESOLUTION = 256u;
// SNORM16 steps per unit: a stored value v in [-32767, 32767] is v / 32767 of the range.
BR_CONST float BARRIER_SNORM_STEPS = 32767.0f;

// Push constants of the seed pass (std430, 96 bytes).
struct BarrierSeedParams {
    ivec4 box_origin;             // xyz: world voxel index of the box's voxel 0; w: N
    vec4 classification_map;      // xyz: world position (m) of texel 0's corner; w: 1 / texel size
    ivec4 classification_extent;  // xyz: texels; w: 0
    vec4 occupancy_map;           // as classification_map
    ivec4 occupancy_extent;       // xyz: texels; w: 1 when there is an occupancy volume
    vec4 thresholds;              // x: fog density that counts as inside; y: occupancy that
                                  // counts as solid; z: voxel size (m); w: 0
};
BR_STATIC_ASSERT_SIZE(BarrierSeedParams, 96);

// Push constants of the classify pass (std430, 96 bytes): the world volume's voxel fog as the
// seed's classification, one texel per voxel of the box (texel v's centre is voxel v's).
struct BarrierClassifyParams {
    GpuWorldVolume world;  // the one sampling function's constants (shared/world_volume.h)
    ivec4 box_origin;      // as BarrierSeedParams
    vec4 voxel;            // x: voxel size (m); yzw: 0
};
BR_STATIC_ASSERT_SIZE(BarrierClassifyParams, 96);

// The world position of voxel v's centre in the box whose voxel 0 is world voxel `origin`.
BR_INLINE vec3 barrier_voxel_centre(ivec3 origin, uvec3 v, float voxel_m) {
    return (vec3(origin + ivec3(v)) + 0.5f) * voxel_m;
}

// Push constants of the transform's passes (std430, 48 bytes).
struct BarrierLevelParams {
    uvec4 level;   // x: level k (0 = the field's voxels); y: edge at k; z: edge at k + 1; w: N
    ivec4 origin;  // xyz: the box's voxel 0 as a world voxel index; w: 0
    vec4 field;    // x: voxel size (m) / range (m), voxels -> SNORM units; yzw: 0
};
BR_STATIC_ASSERT_SIZE(BarrierLevelParams, 48);

// Push constants of the query pass (std430, 48 bytes).
struct BarrierQueryParams {
    ivec4 box_origin;  // as BarrierSeedParams
    vec4 field;        // x: voxel size (m); y: range (m); zw: 0
    uvec4 count;       // x: points; yzw: 0
};
BR_STATIC_ASSERT_SIZE(BarrierQueryParams, 48);

BR_INLINE uint barrier_pack_site(uvec3 voxel) {
    return voxel.x | (voxel.y << 10u) | (voxel.z << 20u);
}
BR_INLINE uvec3 barrier_unpack_site(uint site) {
    return uvec3(site & 1023u, (site >> 10u) & 1023u, site >> 20u);
}

// The sites a voxel of class `cls` is itself: one in each set it belongs to.
BR_INLINE uvec4 barrier_own_sites(uint cls, uvec3 voxel) {
    uint s = barrier_pack_site(voxel);
    bool dangerous = (cls & BARRIER_DANGEROUS) != 0u;
    bool deadly = (cls & BARRIER_DEADLY) != 0u;
    return uvec4(dangerous ? s : BARRIER_NO_SITE, dangerous ? BARRIER_NO_SITE : s,
                 deadly ? s : BARRIER_NO_SITE, deadly ? BARRIER_NO_SITE : s);
}

// Squared distance (voxels^2) from a point in level-0 voxel coordinates to a site. Points
// sit on integers or half-integers, so this is exact in float on both sides.
BR_INLINE float barrier_site_distance2(vec3 p, uint site) {
    if (site == BARRIER_NO_SITE) return BARRIER_FAR2;
    vec3 d = vec3(barrier_unpack_site(site)) - p;
    return dot(d, d);
}

// Keeps, lane by lane, the nearer of `best` and `candidate` to p; a tie keeps `best`, so the
// result depends only on the order candidates are offered (the same on GPU and CPU).
BR_INLINE void barrier_keep_nearest(vec3 p, uvec4 candidate, BR_INOUT(uvec4) best,
                                    BR_INOUT(vec4) best_d2) {
    for (int i = 0; i < 4; ++i) {
        float d2 = barrier_site_distance2(p, candidate[i]);
        if (d2 < best_d2[i]) {
            best_d2[i] = d2;
            best[i] = candidate[i];
        }
    }
}

// The pyramid's blocks are aligned to the world, not to the box: level k's block B covers
// world voxels [B 2^k, (B + 1) 2^k), and the box's level-k image starts at the block holding
// its voxel 0. The pyramid of a fog that stays inside the box is then the same wherever the
// box is, so the field does not change at a fixed world point as the box follows the
// camera. A box not aligned to 2^k straddles one block more than N / 2^k along each axis.
BR_INLINE uint barrier_level_edge(uint n, uint k) {
    return k == 0u ? n : (n >> k) + 1u;
}

// The world block of level k that the box's level-k voxel 0 is (floor division: >> of a
// negative int is arithmetic in GLSL and in C++20).
BR_INLINE ivec3 barrier_block_base(ivec3 origin, uint k) {
    return origin >> ivec3(int(k));
}

// The centre of voxel q of level k in the box's level-0 voxel coordinates (level-0 voxel v's
// centre is v), computed in integers first so that it is exact.
BR_INLINE vec3 barrier_level_centre(ivec3 q, uint k, ivec3 origin) {
    ivec3 first = (barrier_block_base(origin, k) + q) * int(1u << k) - origin;
    return vec3(first) + (0.5f * float(1u << k) - 0.5f);
}

// Signed distance (voxels) to the dangerous (x) and deadly (y) interfaces of a voxel of class
// `cls` whose nearest sites lie at squared distances d2: inside, minus the distance to the
// nearest voxel outside less half a voxel; outside, the distance to the nearest voxel inside
// less half a voxel. A missing set gives +-sqrt(BARRIER_FAR2), which saturates.
BR_INLINE vec2 barrier_signed_voxels(uint cls, vec4 d2) {
    float dangerous = (cls & BARRIER_DANGEROUS) != 0u ? 0.5f - sqrt(d2.y) : sqrt(d2.x) - 0.5f;
    float deadly = (cls & BARRIER_DEADLY) != 0u ? 0.5f - sqrt(d2.w) : sqrt(d2.z) - 0.5f;
    return vec2(dangerous, deadly);
}

// The stored SNORM value of a signed distance in voxels, `scale` = voxel size / range.
BR_INLINE vec2 barrier_snorm(vec2 voxels, float scale) {
    return clamp(voxels * scale, vec2(-1.0f), vec2(1.0f));
}

// ---- Ground fog in the shroud (the talk's bonus) ------------------------------------------
// Inside dangerous fog the field measures the distance to the nearest voxel that is not
// fog, and geometry is not fog: near the ground the nearest interface is the ground itself.
// Where it lies below (the field grows more negative upwards: d(y + 1) - d(y) < 0), a layer
// of denser fog hugs the ground with an exponential falloff of `height_m`:
//   density = exp(d / height_m) * saturate(-(d(y + 1) - d(y)) / voxel)     (d < 0, else 0)
// `d_m` the dangerous distance at the point and `d_up_m` one voxel (`voxel_m`) above it. A
// wall or the fog's top surface (the nearest interface beside or above) adds nothing.
BR_INLINE float barrier_ground_fog(float d_m, float d_up_m, float voxel_m, float height_m) {
    if (!(d_m < 0.0f)) return 0.0f;
    float below = br_saturate((d_m - d_up_m) / voxel_m);
    return exp(d_m / height_m) * below;
}

BR_NAMESPACE_END

#endif
