#include "froxel/froxel_passes.h"

namespace brume::froxel {

// The fog layer: the integrated volume at each pixel's depth (froxel/apply.comp).
void record_apply_pass(gpu::Recorder& rec, FroxelPassResources& r, gpu::Image& scene_depth,
                       gpu::Image& fog_in_scatter, gpu::Image& fog_transmittance,
                       std::uint32_t width, std::uint32_t height) {
    gpu::ScopedPass pass(rec, "froxel apply");
    auto& p = rec.context().pipeline("froxel/apply");
    rec.dispatch(p,
                 {{"froxel", &r.constants},
                  {"integrated_scatter", &r.scatter},
                  {"integrated_transmittance", &r.extinction},
                  {"scene_depth", &scene_depth},
                  {"fog_in_scatter", &fog_in_scatter},
                  {"fog_transmittance", &fog_transmittance}},
                 nullptr, 0, p.groups_for({width, height, 1}));
}

}  // namespace brume::froxel
