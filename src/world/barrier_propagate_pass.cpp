#include "world/barrier_passes.h"

namespace brume::world {

// The exact search at the coarsest level, then each level down to the field's from the one
// above (world/barrier_coarse.comp, barrier_refine.comp, barrier_refine_seed.comp).
void record_barrier_propagate_pass(gpu::Recorder& rec, const BarrierTransformImages& t) {
    check_barrier_transform_images(t);
    gpu::ScopedPass pass(rec, "barrier propagate");
    const auto top = std::uint32_t(t.sites.size());
    {
        const shd::BarrierLevelParams params = barrier_level_params(t, top);
        auto& p = rec.context().pipeline("world/barrier_coarse");
        rec.dispatch_over(p, {{"sites", t.sites[top - 1]}, {"nearest", t.nearest[top]}}, params,
                          glm::uvec3(params.level.y));
    }
    for (std::uint32_t k = top; k-- > 0;) {
        const shd::BarrierLevelParams params = barrier_level_params(t, k);
        const glm::uvec3 extent(params.level.y);
        if (k > 0) {
            auto& p = rec.context().pipeline("world/barrier_refine");
            rec.dispatch_over(p,
                              {{"sites", t.sites[k - 1]},
                               {"coarser", t.nearest[k + 1]},
                               {"nearest", t.nearest[k]}},
                              params, extent);
        } else {
            auto& p = rec.context().pipeline("world/barrier_refine_seed");
            rec.dispatch_over(p,
                              {{"neighbours", &t.neighbours},
                               {"coarser", t.nearest[1]},
                               {"nearest", t.nearest[0]}},
                              params, extent);
        }
    }
}

}  // namespace brume::world
