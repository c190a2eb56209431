#include "composite/composite_pass.h"

#include <array>

#include "brume/error.h"

namespace brume::composite {

void record_composite_pass(gpu::Recorder& rec, const CompositeLayers& layers, gpu::Image& color) {
    if (!layers.sky && !layers.fog)
        throw Error("composite: a frame with no layer has nothing to composite");
    gpu::ScopedPass pass(rec, "composite");
    const char* name = layers.sky && layers.fog ? "composite/composite_sky_fog"
                       : layers.sky             ? "composite/composite_sky"
                                                : "composite/composite_fog";
    auto& p = rec.context().pipeline(name);
    std::array<gpu::Bind, 5> binds;
    std::size_t n = 0;
    binds[n++] = {"color", &color};
    if (layers.sky) {
        binds[n++] = {"sky_in_scatter", layers.sky.in_scatter};
        binds[n++] = {"sky_transmittance", layers.sky.transmittance};
    }
    if (layers.fog) {
        binds[n++] = {"fog_in_scatter", layers.fog.in_scatter};
        binds[n++] = {"fog_transmittance", layers.fog.transmittance};
    }
    rec.dispatch(p, std::span<const gpu::Bind>(binds.data(), n), nullptr, 0,
                 p.groups_for({color.desc().width, color.desc().height, 1}));
}

}  // namespace brume::composite
