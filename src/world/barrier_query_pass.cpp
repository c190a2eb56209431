#include "world/barrier_passes.h"

namespace brume::world {

// One invocation per point (world/barrier_query.comp); the answers are made visible to the
// host for BarrierQueries to read once the frame has completed.
void record_barrier_query_pass(gpu::Recorder& rec, gpu::Image& field,
                               const shd::BarrierQueryParams& params, gpu::Buffer& points,
                               gpu::Buffer& distances) {
    gpu::ScopedPass pass(rec, "barrier query");
    auto& p = rec.context().pipeline("world/barrier_query");
    rec.dispatch_over(p,
                      {{"field", &field, rec.context().nearest_clamp_sampler()},
                       {"points", &points},
                       {"distances", &distances}},
                      params, {params.count.x, 1u, 1u});
    rec.make_host_visible(distances);
}

}  // namespace brume::world
