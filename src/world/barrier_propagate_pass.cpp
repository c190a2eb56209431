#include "world/barrier_passes.h"

namespace brume::world {

// The exact search at the coarsest level, then each level down to the field's from the one
// above (world/barrier_coarse.comp, barrier_refine.comp, barrier_refine_seed.comp).
void record_barrier_propagate_pass(gpu::Recorder& rec, const BarrierTransformImages& images,
                                   std::uint32_t resolution) {
    gpu::ScopedPass pass(rec, "barrier propagate");
    const auto top = std::uint32_t(images.sites.size());
    {
        const std::uint32_t edge = resolution >> top;
        shd::BarrierLevelParams params{};
        params.level = glm::uvec4(top, edge, 0u, resolution);
        auto& p = rec.context().pipeline("world/barrier_coarse");
        rec.dispatch_over(p, {{"sites", images.sites[top - 1]}, {"nearest", images.nearest[top]}},
                          params, {edge, edge, edge});
    }
    for (std::uint32_t k = top; k-- > 0;) {
        const std::uint32_t edge = resolution >> k;
        shd::BarrierLevelParams params{};
        params.level = glm::uvec4(k, edge, edge / 2, resolution);
        if (k > 0) {
            auto& p = rec.context().pipeline("world/barrier_refine");
            rec.dispatch_over(p,
                              {{"sites", images.sites[k - 1]},
                               {"coarser", images.nearest[k + 1]},
                               {"nearest", images.nearest[k]}},
                              params, {edge, edge, edge});
        } else {
            auto& p = rec.context().pipeline("world/barrier_refine_seed");
            rec.dispatch_over(p,
                              {{"classes", &images.classes},
                               {"coarser", images.nearest[1]},
                               {"nearest", images.nearest[0]}},
                              params, {edge, edge, edge});
        }
    }
}

}  // namespace brume::world
