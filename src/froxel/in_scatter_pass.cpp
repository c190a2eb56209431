#include "froxel/froxel_passes.h"

#include <array>

namespace brume::froxel {

// The directional lights through the phase function plus the populate radiance, over the
// RGB extinction, with the atmosphere's air when there is one (froxel/in_scatter*.comp).
void record_in_scatter_pass(gpu::Recorder& rec, FroxelPassResources& r,
                            atmosphere::AtmosphereLuts* atmosphere) {
    gpu::ScopedPass pass(rec, "froxel in-scatter");
    std::array<gpu::Bind, 11> binds = {{{"froxel", &r.constants},
                                        {"sky", &r.sky},
                                        {"media", &r.media},
                                        {"radiance", &r.radiance},
                                        {"phase_image", &r.phase},
                                        {"out_in_scatter", &r.scatter},
                                        {"out_extinction", &r.extinction}}};
    std::size_t count = 7;
    const char* shader = "froxel/in_scatter";
    if (atmosphere) {
        atmosphere::LutSet& luts = atmosphere->current();
        shader = "froxel/in_scatter_atmosphere";
        binds[count++] = {"atmosphere", &atmosphere->params_buffer()};
        binds[count++] = {"transmittance_lut", &luts.transmittance};
        binds[count++] = {"multiple_scattering_lut", &luts.multiple_scattering};
        binds[count++] = {"sky_irradiance_lut", &luts.sky_irradiance};
    }
    auto& p = rec.context().pipeline(shader);
    rec.dispatch(p, std::span<const gpu::Bind>(binds.data(), count), nullptr, 0,
                 p.groups_for(r.grid));
}

}  // namespace brume::froxel
