#include "demo/host_passes.h"

namespace brume {

void record_gbuffer_pass(gpu::Recorder& rec, HostSceneState& s, gpu::Image& depth) {
    gpu::ScopedPass pass(rec, "host gbuffer");
    auto& pipeline = rec.context().pipeline("host/gbuffer");
    rec.dispatch(pipeline,
                 {{"frame", &s.frame_buffer},
                  {"terrain_heights", &s.terrain_heights},
                  {"primitives", &s.primitive_buffer},
                  {"out_depth", &depth},
                  {"out_normal", &s.normal},
                  {"out_albedo", &s.albedo},
                  {"out_motion", &s.motion}},
                 nullptr, 0, pipeline.groups_for({s.width, s.height, 1}));
}

}  // namespace brume
