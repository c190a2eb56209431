#include "froxel/froxel_passes.h"

#include <array>

namespace brume::froxel {

// The directional lights through the phase function plus the populate radiance, over the
// RGB extinction, with the atmosphere's air when there is one (froxel/in_scatter*.comp).
void record_in_scatter_pass(gpu::Recorder& rec, FroxelPassResources& r, atmosphere::AtmosphereLuts* atmosphere) {
    gpu::ScopedPass pass(rec, "froxel in-scatter");
    std::array<gpu::Bind, 11> binds = {{{0, nullptr, &r.constants},
                                        {1, nullptr, &r.sky},
                                        {2, &r.media},
                                        {3, &r.radiance},
                                        {4, &r.phase},
                                        {5, &r.scatter},
                                        {6, &r.extinction}}};
    std::size_t count = 7;
    const char* shader = "froxel/in_scatter";
    if (atmosphere) {
        atmosphere::LutSet& luts = atmosphere->current();
        shader = "froxel/in_scatter_atmosphere";
        binds[count++] = {7, nullptr, &atmosphere->params_buffer()};
        binds[count++] = {8, &luts.transmittance};
        binds[count++] = {9, &luts.multiple_scattering};
        binds[count++] = {10, &luts.sky_irradiance};
    }
    auto& p = rec.context().pipeline(shader);
    rec.dispatch(p, std::span<const gpu::Bind>(binds.data(), count), nullptr, 0, p.groups_for(r.grid));
}

}  // namespace brume::froxel
