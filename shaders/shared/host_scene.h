// GPU layouts of the demo host scene (G-buffer, shadow cascades, lighting), shared by the
// shaders and the C++ side. std140-compatible: vec4 / mat4 / uvec4 members only.
#ifndef BRUME_SHARED_HOST_SCENE_H
#define BRUME_SHARED_HOST_SCENE_H

#include "shared/common.h"
#include "shared/shadow_cascades.h"

BR_NAMESPACE_BEGIN

BR_CONST uint BR_CASCADE_COUNT = 4u;
BR_CONST uint BR_SHAPE_BOX = 0u;
BR_CONST uint BR_SHAPE_SPHERE = 1u;
BR_CONST uint BR_SHAPE_CAPSULE = 2u;
BR_CONST uint BR_OP_UNION = 0u;
BR_CONST uint BR_OP_SUBTRACT = 1u;
// Distance reported by an empty scene term; larger than any trace distance.
BR_CONST float BR_FAR_DISTANCE = 1.0e9f;

struct HostFrameConstants {
    mat4 view_proj;            // world -> clip, jittered; reverse-Z infinite projection
    mat4 inv_view_proj;        // clip -> world, jittered
    mat4 view_proj_unjittered;
    mat4 prev_view_proj_unjittered;
    vec4 camera_position;      // xyz; w = near plane distance (m)
    vec4 camera_forward;       // xyz unit view axis; w unused
    vec4 resolution;           // width, height, 1/width, 1/height
    vec4 sun_direction;        // xyz unit vector towards the sun
    vec4 sun_illuminance;      // rgb illuminance at normal incidence (lux)
    vec4 sky_luminance;        // rgb constant luminance of the upper hemisphere (cd/m^2)
    vec4 ground_luminance;     // rgb constant luminance of the lower hemisphere (cd/m^2)
    vec4 terrain;              // metres per texel, Lipschitz factor 1/sqrt(1+s^2), origin x, z
    vec4 terrain_extent;       // width, height (texels), enabled (0/1), unused
    vec4 terrain_albedo;       // rgb
    uvec4 counts;              // primitives, point lights, view-ray steps, shadow-ray steps
    vec4 trace;                // max distance (m), hit epsilon per metre, hit epsilon min (m),
                               // the colour's pre-exposure (radiance x w is stored)
    vec4 cascade_center[4];    // xyz centre of each cascade's square; w half size (m)
    vec4 cascade_far;          // view-axis distance where each cascade ends (m)
    vec4 cascade_params;       // resolution (texels), top of the scene along the sun (m), unused x2
    vec4 scene_min;            // xyz: lower corner of the bounds of all solid geometry
    vec4 scene_max;            // xyz: upper corner
    vec4 moon_direction;       // xyz unit vector towards the moon
    vec4 moon_illuminance;     // rgb illuminance at normal incidence (lux); 0 without a moon
    // xyz: the light the cascades are cast along, the sun, or the moon while the sun is
    // below the horizon; w: 1 when that is the moon.
    vec4 cascade_light;
};
BR_STATIC_ASSERT_SIZE(HostFrameConstants, 4 * 64 + 23 * 16);

struct GpuPrimitive {
    vec4 center_radius;       // box/sphere centre; w radius (sphere, capsule) or rounding (box)
    vec4 half_extents;        // box half extents; w unused
    vec4 seg_a;               // capsule endpoint a; box: x = cos, y = sin of its +Y rotation
    vec4 seg_b;               // capsule endpoint b
    vec4 bound;               // bounding sphere: centre xyz, radius w
    vec4 albedo;              // rgb
    uvec4 kind;               // x shape, y op
};
BR_STATIC_ASSERT_SIZE(GpuPrimitive, 112);

struct GpuPointLight {
    vec4 position_range;  // xyz position; w range (m) where influence ends
    vec4 intensity;       // rgb luminous intensity (cd); w = 1 casts shadows
};
BR_STATIC_ASSERT_SIZE(GpuPointLight, 32);

struct GBufferSample {
    float t;       // distance along the view ray; negative: sky
    vec3 normal;   // unit world normal
    vec3 albedo;
};

// The host's geometry voxelised for the barrier field (brume/barrier.h, BarrierGeometry): an
// R8 volume of texels of `texel_m`, texel v's centre at (origin + v + 0.5) x texel_m.
struct HostOccupancyParams {
    ivec4 origin;  // xyz: texel 0 as a world index of texels; w: texels along an edge
    vec4 texel;    // x: texel edge (m); yzw: 0
};
BR_STATIC_ASSERT_SIZE(HostOccupancyParams, 32);

// A texel's occupancy from the scene's signed distance at its centre: 1 - (d / texel + 0.5),
// clamped, so that a trilinear fetch crosses 0.5 where a surface crosses the lattice, to the
// accuracy of the distance's linearity over a texel (its surface, not only its centres).
BR_INLINE float host_occupancy(float distance_m, float texel_m) {
    return clamp(0.5f - distance_m / texel_m, 0.0f, 1.0f);
}

BR_INLINE vec3 host_occupancy_texel_centre(HostOccupancyParams p, ivec3 v) {
    return (vec3(ivec3(p.origin.x, p.origin.y, p.origin.z) + v) + 0.5f) * p.texel.x;
}

BR_NAMESPACE_END

#endif
