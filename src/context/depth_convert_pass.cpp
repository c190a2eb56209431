#include "context/depth_convert_pass.h"

namespace brume::context {

void record_depth_convert_pass(gpu::Recorder& rec, gpu::Buffer& constants,
                               const shd::DepthConversion& conversion, gpu::Image& host_depth,
                               gpu::Image& brume_depth) {
    rec.update_buffer(constants, &conversion, sizeof(conversion));
    gpu::ScopedPass pass(rec, "depth convert");
    auto& p = rec.context().pipeline("context/depth_convert");
    // texelFetch: the depth is read exactly, never filtered.
    rec.dispatch(p,
                 {{"conversion", &constants},
                  {"host_depth", &host_depth, rec.context().nearest_clamp_sampler()},
                  {"brume_depth", &brume_depth}},
                 nullptr, 0, p.groups_for({conversion.size.x, conversion.size.y, 1}));
}

}  // namespace brume::context
