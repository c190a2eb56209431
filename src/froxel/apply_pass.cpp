#include "froxel/froxel_passes.h"

#include <array>

namespace brume::froxel {

// The fog layer: the integrated volume at each pixel's depth, its height fog exact along
// the pixel's ray and continued beyond the volume (froxel/apply*.comp).
void record_apply_pass(gpu::Recorder& rec, FroxelPassResources& r, gpu::Image& scene_depth,
                       gpu::Image& cascades, gpu::Image& fog_in_scatter,
                       gpu::Image& fog_transmittance, std::uint32_t width, std::uint32_t height,
                       atmosphere::AtmosphereLuts* atmosphere) {
    gpu::ScopedPass pass(rec, "froxel apply");
    std::array<gpu::Bind, 11> binds = {
        {{"froxel", &r.constants},
         {"integrated_scatter", &r.scatter},
         {"integrated_transmittance", &r.extinction},
         {"scene_depth", &scene_depth},
         {"fog_in_scatter", &fog_in_scatter},
         {"fog_transmittance", &fog_transmittance},
         {"sky", &r.sky},
         {"cascades", &cascades, rec.context().nearest_clamp_sampler()}}};
    std::size_t count = 8;
    const char* shader = "froxel/apply";
    if (atmosphere) {
        atmosphere::LutSet& luts = atmosphere->current();
        shader = "froxel/apply_atmosphere";
        binds[count++] = {"atmosphere", &atmosphere->params_buffer()};
        // The tail reads the lights' transmittance and the sky's ambient (not the air's own
        // in-scatter, the sky pass's beyond the volume).
        binds[count++] = {"transmittance_lut", &luts.transmittance};
        binds[count++] = {"sky_irradiance_lut", &luts.sky_irradiance};
    }
    auto& p = rec.context().pipeline(shader);
    rec.dispatch(p, std::span<const gpu::Bind>(binds.data(), count), nullptr, 0,
                 p.groups_for({width, height, 1}));
}

}  // namespace brume::froxel
