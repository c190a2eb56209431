#include "world/barrier_passes.h"

namespace brume::world {

// Level 1 from the classes, then each level from the one below (world/barrier_reduce*.comp).
void record_barrier_reduce_pass(gpu::Recorder& rec, const BarrierTransformImages& images,
                                std::uint32_t resolution) {
    gpu::ScopedPass pass(rec, "barrier reduce");
    for (std::uint32_t k = 1; k <= images.sites.size(); ++k) {
        const std::uint32_t edge = resolution >> k;
        shd::BarrierLevelParams params{};
        params.level = glm::uvec4(k, edge, edge / 2, resolution);
        gpu::Image& sites = *images.sites[k - 1];
        if (k == 1) {
            auto& p = rec.context().pipeline("world/barrier_reduce_seed");
            rec.dispatch_over(p, {{"classes", &images.classes}, {"sites", &sites}}, params,
                              {edge, edge, edge});
        } else {
            auto& p = rec.context().pipeline("world/barrier_reduce");
            rec.dispatch_over(p, {{"finer", images.sites[k - 2]}, {"sites", &sites}}, params,
                              {edge, edge, edge});
        }
    }
}

}  // namespace brume::world
