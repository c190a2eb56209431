#include "world/barrier_world.h"

#include <fmt/format.h>

#include "brume/error.h"

namespace brume::world {

void check_barrier_world_source(const BarrierWorldSource& s, const char* where) {
    const std::pair<const gpu::Image*, const char*> images[] = {
        {s.indirection, "indirection"}, {s.density, "density"}, {s.material, "material"}};
    for (const auto& [image, name] : images)
        if (!image || !*image)
            throw Error(
                fmt::format("{}.world.{}: the world volume has no such image", where, name));
}

shd::BarrierClassifyParams barrier_classify_params(const shd::GpuWorldVolume& world,
                                                   glm::ivec3 origin, std::uint32_t resolution,
                                                   float voxel_m) {
    shd::BarrierClassifyParams p{};
    p.world = world;
    p.box_origin = glm::ivec4(origin, int(resolution));
    p.voxel = glm::vec4(voxel_m, 0.0f, 0.0f, 0.0f);
    return p;
}

void record_barrier_classify_pass(gpu::Recorder& rec, const shd::BarrierClassifyParams& params,
                                  const BarrierWorldSource& source, gpu::Image& classification) {
    gpu::ScopedPass pass(rec, "barrier classify");
    auto& p = rec.context().pipeline("world/barrier_classify");
    const auto n = std::uint32_t(params.box_origin.w);
    rec.dispatch_over(
        p,
        {{"world_indirection", source.indirection, rec.context().nearest_clamp_sampler()},
         {"world_density", source.density},
         {"world_material", source.material},
         {"classification", &classification}},
        params, {n, n, n});
}

std::vector<glm::vec2> barrier_classify_cpu(const shd::BarrierClassifyParams& params,
                                            const WorldVolumeField& field) {
    const auto n = std::uint32_t(params.box_origin.w);
    const glm::ivec3 origin(params.box_origin);
    std::vector<glm::vec2> out(std::size_t(n) * n * n);
    std::size_t i = 0;
    for (std::uint32_t z = 0; z < n; ++z)
        for (std::uint32_t y = 0; y < n; ++y)
            for (std::uint32_t x = 0; x < n; ++x)
                out[i++] = shd::world_barrier_classification(field.sample(
                    shd::barrier_voxel_centre(origin, glm::uvec3(x, y, z), params.voxel.x)));
    return out;
}

}  // namespace brume::world
