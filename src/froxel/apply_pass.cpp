#include "froxel/froxel_passes.h"

namespace brume::froxel {

// The host's colour seen through the integrated volume at each pixel's depth
// (froxel/apply.comp).
void record_apply_pass(gpu::Recorder& rec, FroxelPassResources& r, gpu::Image& scene_depth,
                       gpu::Image& color, gpu::Image& aov_in_scatter, gpu::Image& aov_transmittance,
                       std::uint32_t width, std::uint32_t height) {
    gpu::ScopedPass pass(rec, "froxel apply");
    auto& p = rec.context().pipeline("froxel/apply");
    rec.dispatch(p,
                 {{"froxel", &r.constants},
                  {"integrated_scatter", &r.scatter},
                  {"integrated_transmittance", &r.extinction},
                  {"scene_depth", &scene_depth},
                  {"color", &color},
                  {"aov_in_scatter", &aov_in_scatter},
                  {"aov_transmittance", &aov_transmittance}},
                 nullptr, 0, p.groups_for({width, height, 1}));
}

}  // namespace brume::froxel
