#include "world/barrier_passes.h"

namespace brume::world {

// One step-1 jump-flooding pass over level 0 and the field (world/barrier_jump_flood.comp).
void record_barrier_jump_flood_pass(gpu::Recorder& rec, const BarrierTransformImages& t,
                                    float snorm_per_voxel, gpu::Image& field) {
    check_barrier_transform_images(t);
    gpu::ScopedPass pass(rec, "barrier jump flood");
    shd::BarrierLevelParams params = barrier_level_params(t, 0);
    params.field = glm::vec4(snorm_per_voxel, 0.0f, 0.0f, 0.0f);
    auto& p = rec.context().pipeline("world/barrier_jump_flood");
    rec.dispatch_over(p, {{"classes", &t.classes}, {"nearest", t.nearest[0]}, {"field", &field}},
                      params, glm::uvec3(t.resolution));
}

}  // namespace brume::world
