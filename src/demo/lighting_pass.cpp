#include "demo/host_passes.h"

#include <array>

namespace brume {

void record_lighting_pass(gpu::Recorder& rec, HostSceneState& s, gpu::Image& depth,
                          gpu::Image& color, const AtmosphereTables* atmosphere,
                          const VolumetricShadow& shadow) {
    gpu::ScopedPass pass(rec, "host lighting");
    std::array<gpu::Bind, 15> binds = {{{"frame", &s.frame_buffer},
                                        {"terrain_heights", &s.terrain_heights},
                                        {"primitives", &s.primitive_buffer},
                                        {"lights", &s.light_buffer},
                                        {"in_depth", &depth},
                                        {"in_normal", &s.normal},
                                        {"in_albedo", &s.albedo},
                                        {"in_cascades", &s.cascades},
                                        {"out_color", &color},
                                        {"out_sun_visibility", &s.sun_visibility},
                                        {"shadow_volume", shadow.constants},
                                        {"shadow_optical_depth", shadow.optical_depth}}};
    std::size_t count = 12;
    const char* shader = "host/lighting";
    if (atmosphere) {
        // Under an atmosphere: the sun through the air to each surface, the sky's ambient.
        shader = "host/lighting_atmosphere";
        binds[count++] = {"atmosphere", atmosphere->parameters};
        binds[count++] = {"transmittance_lut", atmosphere->transmittance};
        binds[count++] = {"sky_irradiance_lut", atmosphere->sky_irradiance};
    }
    auto& pipeline = rec.context().pipeline(shader);
    rec.dispatch(pipeline, std::span<const gpu::Bind>(binds.data(), count), nullptr, 0,
                 pipeline.groups_for({s.width, s.height, 1}));
}

}  // namespace brume
