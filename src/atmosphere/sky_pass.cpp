#include "atmosphere/sky_pass.h"

#include <cmath>

namespace brume::atmosphere {

SkyPass::SkyPass(gpu::Context& context) : context_(context) {
    constants_ = gpu::Buffer::create(context, "sky constants", sizeof(shd::SkyConstants),
                                     VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
}

shd::SkyConstants SkyPass::constants(const shd::HostFrameConstants& host, const SunDesc& sun,
                                     const MoonDesc& moon, std::uint32_t sky_steps,
                                     float start_depth_m) {
    shd::SkyConstants k{};
    k.inv_view_proj = host.inv_view_proj;
    k.camera_position = host.camera_position;
    k.resolution = host.resolution;
    k.camera_forward = glm::vec4(glm::vec3(host.camera_forward), host.camera_position.w);
    for (int i = 0; i < 4; ++i) k.cascade_center[i] = host.cascade_center[i];
    k.cascade_far = host.cascade_far;
    k.cascade_light = host.cascade_light;
    k.cascade_params = glm::vec4(host.cascade_params.x, float(k_aerial_steps), float(sky_steps), start_depth_m);
    k.sun_direction = glm::vec4(glm::normalize(sun.direction),
                                std::cos(glm::radians(sun.angular_radius_deg)));
    k.sun_illuminance = glm::vec4(sun.color * sun.illuminance_lux, 0.0f);
    k.moon_direction = glm::vec4(glm::normalize(moon.direction),
                                 std::cos(glm::radians(moon.angular_radius_deg)));
    k.moon_illuminance = glm::vec4(moon.enabled ? moon.color * moon.illuminance_lux : glm::vec3(0.0f), 0.0f);
    return k;
}

void SkyPass::record(gpu::Recorder& rec, AtmosphereLuts& luts, const shd::SkyConstants& constants,
                     gpu::Image& depth, gpu::Image& color, gpu::Image& cascades) {
    rec.update_buffer(constants_, &constants, sizeof(constants));
    gpu::ScopedPass pass(rec, "atmosphere sky");
    auto& p = context_.pipeline("atmosphere/sky");
    LutSet& set = luts.current();
    rec.dispatch(p,
                 {{0, nullptr, &luts.params_buffer()},
                  {1, &set.transmittance},
                  {2, &set.rayleigh},
                  {3, &set.mie},
                  {4, &set.multiple},
                  {5, &depth},
                  {6, &color},
                  {7, nullptr, &constants_},
                  {8, &set.sky_irradiance},
                  {9, &set.multiple_scattering},
                  {10, &cascades}},
                 nullptr, 0,
                 p.groups_for({std::uint32_t(constants.resolution.x),
                               std::uint32_t(constants.resolution.y), 1}));
}

}  // namespace brume::atmosphere
