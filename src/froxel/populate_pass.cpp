#include "froxel/froxel_passes.h"

namespace brume::froxel {

// Media, other lights' in-scatter and the cascades' light visibility at a jittered point of
// each froxel, blended with the reprojected history (froxel/populate.comp).
void record_populate_pass(gpu::Recorder& rec, FroxelPassResources& r, gpu::Image& cascades) {
    gpu::ScopedPass pass(rec, "froxel populate");
    auto& p = rec.context().pipeline("froxel/populate");
    rec.dispatch(p,
                 {{0, nullptr, &r.constants},
                  {1, nullptr, &r.volumes},
                  {2, nullptr, &r.lights},
                  {3, nullptr, &r.sky},
                  {4, &cascades},
                  {5, &r.prev_media},
                  {6, &r.prev_radiance},
                  {7, &r.media},
                  {8, &r.radiance},
                  {9, &r.phase},
                  {10, nullptr, &r.bins},
                  {11, nullptr, &r.bin_entries},
                  {12, nullptr, &r.density}},
                 nullptr, 0, p.groups_for(r.grid));
}

}  // namespace brume::froxel
