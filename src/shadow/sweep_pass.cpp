#include "shadow/shadow_volume.h"

namespace brume::shadow {

// One invocation per column marches the light's ray through the box (shadow/sweep.comp).
void record_sweep_pass(gpu::Recorder& rec, gpu::Buffer& constants, gpu::Buffer& volumes,
                       gpu::Buffer& bins, gpu::Buffer& bin_entries, gpu::Buffer& density,
                       gpu::Image& history, gpu::Image& out, glm::uvec2 columns) {
    gpu::ScopedPass pass(rec, "volumetric shadow");
    auto& p = rec.context().pipeline("shadow/sweep");
    rec.dispatch(p,
                 {{"shadow", &constants},
                  {"volumes", &volumes},
                  {"bins", &bins},
                  {"bin_entries", &bin_entries},
                  {"density", &density},
                  {"history", &history},
                  {"out_optical_depth", &out}},
                 nullptr, 0, p.groups_for({columns.x, columns.y, 1}));
}

}  // namespace brume::shadow
