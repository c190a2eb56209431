#version 460
// The engine's one vertex shader, for its camera pass and its shadow cascades alike: the
// meshes are generated in world space, so one world -> clip matrix places them (the
// camera's view-projection, or a cascade's light view-projection).
layout(push_constant) uniform Push {
    mat4 world_to_clip;
    vec4 sun_direction;     // xyz: unit vector towards the sun
    vec4 sun_radiance;      // rgb: the sun's illuminance / pi (Lambert's 1/pi), pre-exposed
    vec4 sky_luminance;     // rgb: constant over the upper hemisphere, pre-exposed
    vec4 ground_luminance;  // rgb: constant over the lower hemisphere, pre-exposed
} pc;

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec3 in_albedo;
layout(location = 0) out vec3 out_normal;
layout(location = 1) out vec3 out_albedo;

void main() {
    gl_Position = pc.world_to_clip * vec4(in_position, 1.0);
    out_normal = in_normal;
    out_albedo = in_albedo;
}
