#include "demo/host_passes.h"

namespace brume {

void record_shadow_cascades_pass(gpu::Recorder& rec, HostSceneState& s) {
    gpu::ScopedPass pass(rec, "host shadow cascades");
    auto& pipeline = rec.context().pipeline("host/shadow_cascades");
    const std::uint32_t res = s.settings.shadow_resolution;
    rec.dispatch(pipeline,
                 {{"frame", &s.frame_buffer},
                  {"terrain_heights", &s.terrain_heights},
                  {"primitives", &s.primitive_buffer},
                  {"out_cascades", &s.cascades}},
                 nullptr, 0, pipeline.groups_for({res, res, shd::BR_CASCADE_COUNT}));
}

}  // namespace brume
