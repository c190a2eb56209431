#include "shadow/shadow_volume.h"

namespace brume::shadow {

// One invocation per column marches the light's ray through the box (shadow/sweep.comp).
void record_sweep_pass(gpu::Recorder& rec, const SweepResources& r) {
    gpu::ScopedPass pass(rec, "volumetric shadow");
    auto& p = rec.context().pipeline("shadow/sweep");
    rec.dispatch(
        p,
        {{"shadow", &r.constants},
         {"volumes", &r.volumes},
         {"bins", &r.bins},
         {"bin_entries", &r.bin_entries},
         {"density", &r.density},
         {"history", &r.history},
         {"out_optical_depth", &r.out},
         {"world_indirection", &r.world_indirection, rec.context().nearest_clamp_sampler()},
         {"world_density", &r.world_density}},
        nullptr, 0, p.groups_for({r.columns.x, r.columns.y, 1}));
}

}  // namespace brume::shadow
