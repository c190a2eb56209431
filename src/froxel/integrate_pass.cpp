#include "froxel/froxel_passes.h"

namespace brume::froxel {

// Front to back along each froxel column, in place (froxel/integrate.comp).
void record_integrate_pass(gpu::Recorder& rec, FroxelPassResources& r) {
    gpu::ScopedPass pass(rec, "froxel integrate");
    auto& p = rec.context().pipeline("froxel/integrate");
    rec.dispatch(p,
                 {{"froxel", &r.constants},
                  {"froxel_depth", &r.froxel_depth},
                  {"scatter", &r.scatter},
                  {"extinction", &r.extinction}},
                 nullptr, 0, p.groups_for({r.grid.x, r.grid.y, 1}));
}

}  // namespace brume::froxel
