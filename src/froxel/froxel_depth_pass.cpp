#include "froxel/froxel_passes.h"

namespace brume::froxel {

// The farthest scene depth per froxel column, then its max over the apply filter's
// footprint (froxel/froxel_depth.comp, froxel/froxel_depth_dilate.comp).
void record_froxel_depth_pass(gpu::Recorder& rec, FroxelPassResources& r, gpu::Image& scene_depth) {
    gpu::ScopedPass pass(rec, "froxel depth");
    const glm::uvec3 columns(r.grid.x, r.grid.y, 1);
    auto& down = rec.context().pipeline("froxel/froxel_depth");
    rec.dispatch(down,
                 {{"froxel", &r.constants},
                  {"scene_depth", &scene_depth},
                  {"column_depth", &r.column_depth}},
                 nullptr, 0, down.groups_for(columns));
    auto& dilate = rec.context().pipeline("froxel/froxel_depth_dilate");
    rec.dispatch(dilate,
                 {{"froxel", &r.constants},
                  {"column_depth", &r.column_depth},
                  {"froxel_depth", &r.froxel_depth}},
                 nullptr, 0, dilate.groups_for(columns));
}

}  // namespace brume::froxel
