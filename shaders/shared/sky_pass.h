// Layout of the sky pass's constants, shared by the shader and the C++ side.
#ifndef BRUME_SHARED_SKY_PASS_H
#define BRUME_SHARED_SKY_PASS_H

#include "shared/common.h"
#include "shared/shadow_cascades.h"

BR_NAMESPACE_BEGIN

struct SkyConstants {
    mat4 inv_view_proj;     // clip -> world of the host's camera (reverse-Z, Vulkan clip)
    vec4 camera_position;   // xyz
    vec4 resolution;        // width, height, 1/width, 1/height
    vec4 sun_direction;     // xyz unit towards the sun; w cos(angular radius)
    vec4 sun_illuminance;   // rgb at the top of the atmosphere (lux)
    vec4 moon_direction;    // xyz; w cos(angular radius)
    vec4 moon_illuminance;  // rgb at the top of the atmosphere (lux); 0 without a moon
    vec4 camera_forward;    // xyz unit view axis; w near plane distance (m)
    // The host's shadow cascades of the light they follow (cascade_light), as the host
    // made them: per cascade, world -> its clip space (x, y in [-1, 1] across the map in
    // Vulkan's orientation, z / w the depth it stores), and its texel footprint along the
    // light in stored-depth units, signed: + when a larger stored depth is nearer the
    // light (reverse-Z maps, Brume's light-axis heights), - when smaller (forward-Z).
    mat4 cascade_matrix[4];
    vec4 cascade_far;       // view-axis distance where each cascade ends (m); -1: unused
    vec4 cascade_bias;      // one texel along the light, signed as above (see cascade_matrix)
    vec4 cascade_params;    // x map width (texels); y aerial-perspective steps;
                            // z sky march steps (0: the sky from the 3D tables);
                            // w view-axis depth where the pass starts (m): the froxel
                            // volume's far end when it holds the air in front, else 0
    vec4 cascade_light;     // xyz the light the cascades follow; w 1 when the moon
    vec4 cascade_map;       // x width, y height (texels) of each cascade's map; z cascades;
                            // w the colour's pre-exposure (radiance x w is stored)
};
BR_STATIC_ASSERT_SIZE(SkyConstants, 5 * 64 + 12 * 16);

// The unit view direction through a pixel centre (the host's camera_ray convention: the
// near plane is NDC depth 1).
BR_INLINE vec3 sky_view_direction(SkyConstants k, vec2 pixel) {
    vec2 ndc = (pixel + vec2(0.5f)) * vec2(k.resolution.z, k.resolution.w) * 2.0f - vec2(1.0f);
    vec4 near_point = k.inv_view_proj * vec4(ndc.x, ndc.y, 1.0f, 1.0f);
    return normalize(vec3(near_point) / near_point.w - vec3(k.camera_position));
}

BR_NAMESPACE_END

#endif
