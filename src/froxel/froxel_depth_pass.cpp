#include "froxel/froxel_passes.h"

namespace brume::froxel {

// The farthest scene depth per froxel column, then its max over the apply filter's
// footprint (froxel/froxel_depth.comp, froxel/froxel_depth_dilate.comp).
void record_froxel_depth_pass(gpu::Recorder& rec, FroxelPassResources& r, gpu::Image& scene_depth) {
    gpu::ScopedPass pass(rec, "froxel depth");
    const glm::uvec3 columns(r.grid.x, r.grid.y, 1);
    auto& down = rec.context().pipeline("froxel/froxel_depth");
    rec.dispatch(down, {{0, nullptr, &r.constants}, {1, &scene_depth}, {2, &r.column_depth}}, nullptr, 0,
                 down.groups_for(columns));
    auto& dilate = rec.context().pipeline("froxel/froxel_depth_dilate");
    rec.dispatch(dilate, {{0, nullptr, &r.constants}, {1, &r.column_depth}, {2, &r.froxel_depth}}, nullptr, 0,
                 dilate.groups_for(columns));
}

}  // namespace brume::froxel
