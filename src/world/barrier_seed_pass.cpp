#include "world/barrier_passes.h"

namespace brume::world {

// One invocation per voxel of the box (world/barrier_seed.comp).
void record_barrier_seed_pass(gpu::Recorder& rec, const shd::BarrierSeedParams& params,
                              gpu::Image& classification, gpu::Image& occupancy,
                              gpu::Image& classes) {
    gpu::ScopedPass pass(rec, "barrier seed");
    auto& p = rec.context().pipeline("world/barrier_seed");
    const auto n = std::uint32_t(params.box_origin.w);
    rec.dispatch_over(p,
                      {{"classification", &classification, rec.context().nearest_clamp_sampler()},
                       {"occupancy", &occupancy, rec.context().nearest_clamp_sampler()},
                       {"classes", &classes}},
                      params, {n, n, n});
}

}  // namespace brume::world
