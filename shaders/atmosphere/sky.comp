#version 460
#extension GL_GOOGLE_include_directive : require
// The sky and aerial perspective: pixels where the host's depth is 0 (nothing opaque) get
// the atmosphere's sky radiance of all orders for the sun and the moon, with their disks,
// and below the horizon the planet's ground seen through the air; opaque pixels are seen
// through the air in front of them, the sun's in-scatter shadowed by the host's cascades
// and the volumetric shadow volume.
#include "atmosphere/atmosphere_common.glsl"
#include "shared/sky_pass.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 1) uniform sampler2D transmittance_lut;
layout(set = 0, binding = 2) uniform sampler3D rayleigh_lut;
layout(set = 0, binding = 3) uniform sampler3D mie_lut;
layout(set = 0, binding = 4) uniform sampler3D multiple_lut;
layout(r32f, set = 0, binding = 5) readonly uniform image2D depth;
// The sky layer the composite applies behind the fog: per pixel the light the air beyond
// the froxel volume adds (pre-exposed; the sky itself where no surface is) and the
// transmittance through that air (0 over the sky, which replaces the engine's background).
layout(rgba16f, set = 0, binding = 6) writeonly uniform image2D sky_in_scatter;
layout(std140, set = 0, binding = 7) uniform Sky { SkyConstants sky; };
layout(set = 0, binding = 8) uniform sampler2D sky_irradiance_lut;
layout(set = 0, binding = 9) uniform sampler2D multiple_scattering_lut;
layout(set = 0, binding = 10) uniform sampler2DArray cascades;  // the host's, any depth or float format
layout(rgba16f, set = 0, binding = 11) writeonly uniform image2D sky_transmittance;

vec3 br_transmittance_lut(vec2 uv) { return textureLod(transmittance_lut, uv, 0.0f).rgb; }
#define BR_ATMOSPHERE_SCATTERING_LUT
void br_scattering_lut(vec3 uvw, out vec3 rayleigh, out vec3 mie, out vec3 multiple) {
    rayleigh = textureLod(rayleigh_lut, uvw, 0.0f).rgb;
    mie = textureLod(mie_lut, uvw, 0.0f).rgb;
    multiple = textureLod(multiple_lut, uvw, 0.0f).rgb;
}
vec3 br_sky_irradiance_lut(vec2 uv) { return textureLod(sky_irradiance_lut, uv, 0.0f).rgb; }
#define BR_ATMOSPHERE_MULTIPLE_SCATTERING_LUT
vec3 br_multiple_scattering_lut(vec2 uv) { return textureLod(multiple_scattering_lut, uv, 0.0f).rgb; }
float br_cascade_texel(ivec3 texel) { return texelFetch(cascades, texel, 0).r; }
#include "shared/sky_pass_body.h"
#define BR_ATMOSPHERE_AERIAL_PERSPECTIVE
// The cascades' light in the air is shadowed by the scene (the cascades) and by the media
// (the volumetric shadow volume: fog volumes near the camera, the height fog's closed form).
#include "shared/shadow_volume.h"
layout(std140, set = 0, binding = 12) uniform ShadowVolume { ShadowVolumeConstants shadow_volume; };
layout(set = 0, binding = 13) uniform sampler3D shadow_optical_depth;
float br_shadow_volume_fetch(vec3 uvw) { return textureLod(shadow_optical_depth, uvw, 0.0f).r; }
#include "shared/shadow_volume_sample_body.h"
float br_light_visibility(vec3 p) {
    float v = sky_cascade_visibility(p);
    return v > 0.0f ? v * shadow_volume_transmittance(shadow_volume, p) : 0.0f;
}
#include "shared/atmosphere_lut_body.h"

void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    if (pixel.x >= int(sky.resolution.x) || pixel.y >= int(sky.resolution.y)) return;
    vec3 dir = sky_view_direction(sky, vec2(pixel));
    vec3 p = vec3(sky.camera_position);
    float device_depth = imageLoad(depth, pixel).r;
    bool moon = sky.moon_illuminance.x + sky.moon_illuminance.y + sky.moon_illuminance.z > 0.0f;
    bool moon_key = sky.cascade_light.w > 0.5f;  // the cascades follow the moon
    // With the froxel volume, the air up to its far end is the volume's: this pass starts
    // there (and adds nothing in front of nearer surfaces).
    float cos_view = dot(dir, vec3(sky.camera_forward));
    float t_start = sky.cascade_params.w / cos_view;
    if (device_depth > 0.0f) {
        // Opaque: the air in front of the surface, the in-scatter of the cascades' light
        // shadowed by the scene (so no Mie halo shows through mountains).
        float t_surface = sky.camera_forward.w / device_depth / cos_view;
        if (t_surface <= t_start) {
            imageStore(sky_in_scatter, pixel, vec4(0.0f));
            imageStore(sky_transmittance, pixel, vec4(1.0f));
            return;
        }
        vec3 start = p + dir * t_start;
        uint steps = uint(sky.cascade_params.y);
        vec3 transmittance;
        vec3 in_scatter = atmosphere_in_scatter_march(
            atm, start, dir, t_surface - t_start, vec3(sky.sun_direction), vec3(sky.sun_illuminance),
            steps, false, !moon_key, transmittance);
        if (moon)
            in_scatter += atmosphere_in_scatter_march(
                atm, start, dir, t_surface - t_start, vec3(sky.moon_direction),
                vec3(sky.moon_illuminance), steps, false, moon_key, transmittance);
        // The colour is pre-exposed (sky.cascade_map.w): so is the light added to it.
        imageStore(sky_in_scatter, pixel, vec4(min(in_scatter * sky.cascade_map.w, vec3(65504.0f)), 0.0f));
        imageStore(sky_transmittance, pixel, vec4(transmittance, 1.0f));
        return;
    }
    // Sky: scattered light of all orders, marched along the ray with the exact azimuth
    // (sky steps > 0) or from the azimuth-mean tables.
    uint sky_steps = uint(sky.cascade_params.z);
    if (t_start > 0.0f) {
        // The planet's ground may end the ray before the froxel volume does: start there
        // (the pass then sees the ground, lit, with no air in front: the volume's).
        float r;
        float mu;
        atmosphere_r_mu_of(atm, p, dir, r, mu);
        if (atmosphere_ray_intersects_ground(atm, r, mu))
            t_start = min(t_start, atmosphere_distance_to_ground(atm, r, mu));
    }
    p += dir * t_start;
    vec3 L;
    if (sky_steps > 0u) {
        L = atmosphere_sky_seen_from_marched(atm, p, dir, vec3(sky.sun_direction),
                                             vec3(sky.sun_illuminance), sky.sun_direction.w,
                                             sky_steps, !moon_key);
        if (moon)
            L += atmosphere_sky_seen_from_marched(atm, p, dir, vec3(sky.moon_direction),
                                                  vec3(sky.moon_illuminance),
                                                  sky.moon_direction.w, sky_steps, moon_key);
    } else {
        L = atmosphere_sky_seen_from(atm, p, dir, vec3(sky.sun_direction),
                                     vec3(sky.sun_illuminance), sky.sun_direction.w);
        if (moon)
            L += atmosphere_sky_seen_from(atm, p, dir, vec3(sky.moon_direction),
                                          vec3(sky.moon_illuminance), sky.moon_direction.w);
    }
    // The sun's disk is ~1e9 cd/m^2: pre-exposed (x ~5e-5 by day) it fits a half float; at a
    // brighter exposure it clamps at the largest (65504), so that it saturates, never Inf.
    imageStore(sky_in_scatter, pixel, vec4(min(L * sky.cascade_map.w, vec3(65504.0f)), 0.0f));
    imageStore(sky_transmittance, pixel, vec4(0.0f, 0.0f, 0.0f, 1.0f));
}
