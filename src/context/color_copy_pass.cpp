#include "context/depth_convert_pass.h"

namespace brume::context {

void record_color_copy_pass(gpu::Recorder& rec, gpu::Image& host_color, gpu::Image& output) {
    gpu::ScopedPass pass(rec, "colour copy");
    auto& p = rec.context().pipeline("context/copy_color");
    rec.dispatch(p, {{"host_color", &host_color}, {"output_color", &output}}, nullptr, 0,
                 p.groups_for({output.desc().width, output.desc().height, 1}));
}

}  // namespace brume::context
