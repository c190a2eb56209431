#include "demo/host_passes.h"

namespace brume {

void record_barrier_occupancy_pass(gpu::Recorder& rec, HostSceneState& s,
                                   const shd::HostOccupancyParams& params) {
    gpu::ScopedPass pass(rec, "host barrier occupancy");
    auto& pipeline = rec.context().pipeline("host/barrier_occupancy");
    const auto n = std::uint32_t(params.origin.w);
    rec.dispatch_over(pipeline,
                      {{"frame", &s.frame_buffer},
                       {"terrain_heights", &s.terrain_heights},
                       {"primitives", &s.primitive_buffer},
                       {"occupancy", &s.barrier_occupancy}},
                      params, {n, n, n});
}

}  // namespace brume
