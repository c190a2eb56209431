#include "atmosphere/sky_pass.h"

#include <cmath>

namespace brume::atmosphere {

SkyPass::SkyPass(gpu::Context& context) : context_(context) {
    constants_ = gpu::Buffer::create(context, "sky constants", sizeof(shd::SkyConstants),
                                     VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
}

shd::SkyConstants SkyPass::constants(const CameraState& camera, std::uint32_t width,
                                     std::uint32_t height, const ShadowCascades& cascades,
                                     const SunDesc& sun, const MoonDesc& moon,
                                     std::uint32_t sky_steps, float start_depth_m, float exposure) {
    shd::SkyConstants k{};
    k.inv_view_proj = glm::inverse(camera.view_proj_jittered);
    k.camera_position = glm::vec4(camera.position, camera.near_m);
    k.resolution =
        glm::vec4(float(width), float(height), 1.0f / float(width), 1.0f / float(height));
    k.camera_forward = glm::vec4(camera.forward, camera.near_m);
    k.sun_direction =
        glm::vec4(glm::normalize(sun.direction), std::cos(glm::radians(sun.angular_radius_deg)));
    k.sun_illuminance = glm::vec4(sun.color * sun.illuminance_lux, 0.0f);
    k.moon_direction =
        glm::vec4(glm::normalize(moon.direction), std::cos(glm::radians(moon.angular_radius_deg)));
    k.moon_illuminance =
        glm::vec4(moon.enabled ? moon.color * moon.illuminance_lux : glm::vec3(0.0f), 0.0f);
    const bool moon_key = cascades.moon;
    k.cascade_light =
        glm::vec4(glm::vec3(moon_key ? k.moon_direction : k.sun_direction), moon_key ? 1.0f : 0.0f);
    const std::uint32_t count = cascades.image ? cascades.count : 0u;
    const float map_width = cascades.image ? float(cascades.image->desc().width) : 1.0f;
    const float map_height = cascades.image ? float(cascades.image->desc().height) : 1.0f;
    k.cascade_map = glm::vec4(map_width, map_height, float(count), exposure);
    const float toward = cascades.depth == ShadowDepth::reverse ? 1.0f : -1.0f;
    for (std::uint32_t i = 0; i < 4; ++i) {
        if (i >= count) {
            k.cascade_matrix[i] = glm::mat4(1.0f);
            k.cascade_far[int(i)] = -1.0f;  // never chosen
            continue;
        }
        const glm::mat4& m = cascades.world_to_clip[i];
        k.cascade_matrix[i] = m;
        k.cascade_far[int(i)] = cascades.end_depth_m[i];
        // One texel along the map's x in metres, times the stored depth per metre along the
        // light (the length of the depth row; exact for orthographic maps).
        const float x_per_m = glm::length(glm::vec3(m[0][0], m[1][0], m[2][0]));
        const float depth_per_m = glm::length(glm::vec3(m[0][2], m[1][2], m[2][2]));
        k.cascade_bias[int(i)] = toward * (2.0f / (map_width * x_per_m)) * depth_per_m;
    }
    k.cascade_params = glm::vec4(map_width, float(k_aerial_steps), float(sky_steps), start_depth_m);
    return k;
}

void SkyPass::record(gpu::Recorder& rec, AtmosphereLuts& luts, const shd::SkyConstants& constants,
                     gpu::Image& depth, gpu::Image& sky_in_scatter, gpu::Image& sky_transmittance,
                     gpu::Image& cascades, gpu::Buffer& shadow_volume,
                     gpu::Image& shadow_optical_depth) {
    rec.update_buffer(constants_, &constants, sizeof(constants));
    gpu::ScopedPass pass(rec, "atmosphere sky");
    auto& p = context_.pipeline("atmosphere/sky");
    LutSet& set = luts.current();
    rec.dispatch(p,
                 {{"atmosphere", &luts.params_buffer()},
                  {"transmittance_lut", &set.transmittance},
                  {"rayleigh_lut", &set.rayleigh},
                  {"mie_lut", &set.mie},
                  {"multiple_lut", &set.multiple},
                  {"depth", &depth},
                  {"sky_in_scatter", &sky_in_scatter},
                  {"sky_transmittance", &sky_transmittance},
                  {"sky", &constants_},
                  {"sky_irradiance_lut", &set.sky_irradiance},
                  {"multiple_scattering_lut", &set.multiple_scattering},
                  {"cascades", &cascades, rec.context().nearest_clamp_sampler()},
                  {"shadow_volume", &shadow_volume},
                  {"shadow_optical_depth", &shadow_optical_depth}},
                 nullptr, 0,
                 p.groups_for({std::uint32_t(constants.resolution.x),
                               std::uint32_t(constants.resolution.y), 1}));
}

}  // namespace brume::atmosphere
