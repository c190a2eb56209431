// The volumetric shadow volume (talk: "Volumetric shadow Volume"): the primary directional
// light's transmittance through the media around the camera, shared by the sweep, every
// pass that reads it and their CPU twins.
//
// Space: light-aligned. The volume is a box of size.x x size.y x size.z voxels whose w axis
// is the light's propagation direction (away from the light) and whose u, v axes span the
// plane across it; each column (i, j) is one ray of light, marched once from the face
// nearest the light (w = 0) to the far face. Why not world-aligned with the talk's wrapping
// sweep: there a ray that leaves through a side face restarts on the opposite one with only
// the cloud shadow, so voxels near the side faces miss the media between them and the box's
// edge along the light; a light-aligned column always starts at the face the light enters
// and accumulates everything inside the box in front of each voxel, exactly once. The box is
// centred on the camera and its origin snapped to whole voxels along u, v and w, so that as
// the camera moves every voxel keeps its world position (no swimming) and last frame's
// values are found by an integer shift.
//
// What it stores: the optical depth, along the light from each voxel centre to the face
// nearest the light, of the media that have no closed form (the injected fog volumes with
// their density textures; the world volume's voxel fog, through its one sampling function
// shared/world_volume_body.h), plus the cloud
// shadow's at the restart (the face nearest the light; 0 until clouds exist). The analytic
// height fog is not swept: its optical depth from any point to the light has a closed form
// (shared/height_fog.h), which shadow_volume_optical_depth adds exactly at each point, so
// the height fog's shadow is exact at any resolution and beyond the box. Optical depth (not
// transmittance, as the talk blends) is what the temporal accumulation averages: the mean of
// jittered estimates of tau is unbiased, while the mean of exp(-tau) estimates is biased
// high (Jensen's inequality).
#ifndef BRUME_SHARED_SHADOW_VOLUME_H
#define BRUME_SHARED_SHADOW_VOLUME_H

#include "shared/common.h"
#include "shared/height_fog.h"
#include "shared/world_volume.h"

BR_NAMESPACE_BEGIN

struct ShadowVolumeConstants {
    vec4 origin;      // xyz world position of the corner of voxel (0, 0, 0) nearest the light;
                      // w 1 when the volume holds this frame's sweep, 0 when there is none
                      // (then only the closed forms are read)
    vec4 axis_u;      // xyz unit, across the light; w voxel size along it (m)
    vec4 axis_v;      // xyz unit, across the light; w voxel size along it (m)
    vec4 axis_w;      // xyz unit, the light's propagation direction; w voxel size along it (m)
    uvec4 size;       // voxels along u, v, w; w sub-samples per voxel step (the sweep)
    vec4 sweep;       // x the sample offset within each sub-step in [0, 1) (per-frame jitter);
                      // y this frame's blend weight (1: no history); z 1 when the history
                      // may be read; w the volume's half-width (m)
    ivec4 history;    // xyz this voxel's index in last frame's volume minus its index now
                      // (the camera's snapped motion); w unused
    uvec4 bins;       // fog volume culling: x bin size (columns), y bins along u, z along v,
                      // w fog volumes this frame
    vec4 height_fog;  // x extinction at base (1/m), y falloff (1/m), z base height (m),
                      // w 1 when enabled: its closed form is added by the sampling function
    uvec4 sources;    // x 1 when the world volume's voxel fog is swept (world, below); yzw unused
    GpuWorldVolume world;  // the world volume's layout (shared/world_volume.h)
};
BR_STATIC_ASSERT_SIZE(ShadowVolumeConstants, 10 * 16 + 64);

// Position of p in voxels (0 at the corner nearest the light; voxel centres at i + 0.5).
BR_INLINE vec3 shadow_volume_voxel_coord(ShadowVolumeConstants k, vec3 p) {
    vec3 d = p - vec3(k.origin);
    return vec3(dot(d, vec3(k.axis_u)) / k.axis_u.w, dot(d, vec3(k.axis_v)) / k.axis_v.w,
                dot(d, vec3(k.axis_w)) / k.axis_w.w);
}

// World position of a voxel coordinate.
BR_INLINE vec3 shadow_volume_world(ShadowVolumeConstants k, vec3 c) {
    return vec3(k.origin) + vec3(k.axis_u) * (c.x * k.axis_u.w) + vec3(k.axis_v) * (c.y * k.axis_v.w) +
           vec3(k.axis_w) * (c.z * k.axis_w.w);
}

// The analytic height fog's optical depth from p towards the light (directional: taken 100
// km away, as the froxel volume's closed form), 0 without height fog.
BR_INLINE float shadow_volume_height_fog_depth(ShadowVolumeConstants k, vec3 p) {
    if (!(k.height_fog.w > 0.5f)) return 0.0f;
    return height_fog_optical_depth(p, -vec3(k.axis_w), 1.0e5f, k.height_fog.x, k.height_fog.y, k.height_fog.z);
}

// The cloud shadow's optical depth where a column enters the volume (the talk's restart):
// the clouds' shadow map is read here once clouds exist; until then they cast none.
BR_INLINE float shadow_volume_restart_depth(ShadowVolumeConstants k, vec3 entry) {
    BR_UNUSED(k);
    BR_UNUSED(entry);
    return 0.0f;
}

// How much of the swept optical depth a point at voxel coordinate c takes: 1 inside, fading
// to 0 over the outermost voxel and a half across the light, so that a fog volume that
// crosses the volume's side does not end its shadow in a visible line.
BR_INLINE float shadow_volume_edge_weight(ShadowVolumeConstants k, vec3 c) {
    float from_side = min(min(c.x, float(k.size.x) - c.x), min(c.y, float(k.size.y) - c.y));
    return clamp((from_side - 0.5f) / 1.5f, 0.0f, 1.0f);
}

// The normalised texture coordinate at which a filtered fetch reads the swept optical depth
// for a point at voxel coordinate c, clamped to the voxel centres. Beyond the last centre
// along the light the last centre's value holds: the media between p and the box's far face
// lie behind p, not between p and the light.
BR_INLINE vec3 shadow_volume_fetch_uvw(ShadowVolumeConstants k, vec3 c) {
    vec3 n = vec3(float(k.size.x), float(k.size.y), float(k.size.z));
    return clamp(c, vec3(0.5f), n - vec3(0.5f)) / n;
}

// Between the face nearest the light (the restart's depth) and the first voxel centre the
// swept depth rises linearly; above the face only the restart's holds: the weight of the
// fetched value against the restart's.
BR_INLINE float shadow_volume_depth_weight(vec3 c) { return clamp(2.0f * c.z, 0.0f, 1.0f); }

BR_NAMESPACE_END

#endif
