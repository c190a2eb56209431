#version 460
// The engine's surface shading: Lambert under the sun plus a constant ambient sky and
// ground, written as HDR radiance (pre-exposed: the CPU folds the exposure into the
// constants). A real engine would also sample its shadow cascades here; Brume only needs
// them for the light in the air, so this listing leaves surfaces unshadowed.
layout(push_constant) uniform Push {
    mat4 world_to_clip;
    vec4 sun_direction;
    vec4 sun_radiance;
    vec4 sky_luminance;
    vec4 ground_luminance;
} pc;

layout(location = 0) in vec3 in_normal;
layout(location = 1) in vec3 in_albedo;
layout(location = 0) out vec4 out_color;

void main() {
    vec3 n = normalize(in_normal);
    float cos_sun = max(dot(n, pc.sun_direction.xyz), 0.0);
    // Radiance = albedo / pi x irradiance. A constant sky over the upper hemisphere and a
    // constant ground below give irradiance pi (L_sky (1 + n.y) + L_ground (1 - n.y)) / 2.
    vec3 ambient = 0.5 * (pc.sky_luminance.rgb * (1.0 + n.y) + pc.ground_luminance.rgb * (1.0 - n.y));
    out_color = vec4(in_albedo * (pc.sun_radiance.rgb * cos_sun + ambient), 1.0);
}
