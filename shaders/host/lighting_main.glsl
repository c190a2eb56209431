// The host's lighting pass (see lighting.comp and lighting_atmosphere.comp).
// Host lighting: lit HDR colour of opaque pixels (sun + PCF cascaded shadows, constant sky
// ambient, point lights with shadow rays) and the constant sky where depth is 0.
#include "host/host_common.glsl"
#include "shared/host_camera_body.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(std430, set = 0, binding = 3) readonly buffer Lights { GpuPointLight lights[]; };
layout(r32f, set = 0, binding = 4) readonly uniform image2D in_depth;
layout(rgba16f, set = 0, binding = 5) readonly uniform image2D in_normal;
layout(rgba8, set = 0, binding = 6) readonly uniform image2D in_albedo;
layout(r32f, set = 0, binding = 7) readonly uniform image2DArray in_cascades;
layout(rgba16f, set = 0, binding = 8) writeonly uniform image2D out_color;
layout(r16f, set = 0, binding = 9) writeonly uniform image2D out_sun_visibility;  // AOV

#ifdef BR_HOST_ATMOSPHERE
#include "shared/atmosphere.h"
layout(std140, set = 0, binding = 10) uniform Atmosphere { AtmosphereParams atm; };
layout(set = 0, binding = 11) uniform sampler2D transmittance_lut;
layout(set = 0, binding = 12) uniform sampler2D sky_irradiance_lut;
vec3 br_transmittance_lut(vec2 uv) { return textureLod(transmittance_lut, uv, 0.0f).rgb; }
vec3 br_sky_irradiance_lut(vec2 uv) { return textureLod(sky_irradiance_lut, uv, 0.0f).rgb; }
AtmosphereParams br_atmosphere() { return atm; }
#include "shared/atmosphere_lut_body.h"
#endif

// The volumetric shadow volume of this frame (VolumetricsContext::record_volumetric_shadow).
#include "shared/shadow_volume.h"
layout(std140, set = 0, binding = 13) uniform ShadowVolume { ShadowVolumeConstants shadow_volume; };
layout(set = 0, binding = 14) uniform sampler3D shadow_optical_depth;
float br_shadow_volume_fetch(vec3 uvw) { return textureLod(shadow_optical_depth, uvw, 0.0f).r; }
#include "shared/shadow_volume_sample_body.h"
float br_volumetric_shadow(vec3 p) { return shadow_volume_transmittance(shadow_volume, p); }

float br_cascade_texel(ivec3 texel) { return imageLoad(in_cascades, texel).r; }
GpuPointLight br_point_light(uint index) { return lights[index]; }

#include "shared/host_lighting_body.h"

void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    if (pixel.x >= int(frame.resolution.x) || pixel.y >= int(frame.resolution.y)) return;
    float depth = imageLoad(in_depth, pixel).r;
    vec3 origin, dir;
    camera_ray(vec2(pixel), origin, dir);
    vec3 color = background_radiance(dir);
    float sun_visibility = 1.0f;
    if (depth > 0.0f) {
        float view_depth = frame.camera_position.w / depth;
        vec3 p = origin + dir * (view_depth / dot(dir, vec3(frame.camera_forward)));
        vec3 n = imageLoad(in_normal, pixel).xyz;
        vec3 albedo = imageLoad(in_albedo, pixel).rgb;
        color = shade_surface(p, n, albedo, view_depth);
        // The cascades' light's visibility: the scene's shadows times the media's (the AOV).
        sun_visibility = surface_cascade_visibility(p, n, view_depth) * br_volumetric_shadow(p);
    }
    // The colour target holds pre-exposed radiance (frame.trace.w: the exposure), so that
    // half floats keep HDR highlights and the sun's disk.
    imageStore(out_color, pixel, vec4(min(color * frame.trace.w, vec3(65504.0f)), 1.0f));
    imageStore(out_sun_visibility, pixel, vec4(sun_visibility));
}
