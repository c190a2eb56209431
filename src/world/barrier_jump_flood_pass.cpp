#include "world/barrier_passes.h"

namespace brume::world {

// One step-1 jump-flooding pass over level 0 and the field (world/barrier_jump_flood.comp).
void record_barrier_jump_flood_pass(gpu::Recorder& rec, const BarrierTransformImages& images,
                                    std::uint32_t resolution, float snorm_per_voxel,
                                    gpu::Image& field) {
    gpu::ScopedPass pass(rec, "barrier jump flood");
    shd::BarrierLevelParams params{};
    params.level = glm::uvec4(0u, resolution, resolution / 2, resolution);
    params.field = glm::vec4(snorm_per_voxel, 0.0f, 0.0f, 0.0f);
    auto& p = rec.context().pipeline("world/barrier_jump_flood");
    rec.dispatch_over(
        p, {{"classes", &images.classes}, {"nearest", images.nearest[0]}, {"field", &field}},
        params, {resolution, resolution, resolution});
}

}  // namespace brume::world
