#include "world/tile_composite_cpu.h"

#include <fmt/format.h>

#include "brume/error.h"
#include "world/tile_update_pass.h"

namespace brume::world {

CompositeTile composite_tile_cpu(const shd::GpuWorldVolume& world, glm::uvec3 cell,
                                 std::span<const InstanceRecord* const> instances,
                                 std::span<const voxel::FogModelField* const> fields) {
    if (instances.size() != fields.size())
        throw Error(fmt::format("tile composite: {} instances with {} model fields",
                                instances.size(), fields.size()));
    constexpr std::uint32_t T = shd::FOG_TILE_TEXELS;
    std::vector<shd::GpuWorldInstance> gpu(instances.size());
    for (std::size_t i = 0; i < instances.size(); ++i) gpu[i] = gpu_instance(*instances[i]);
    CompositeTile tile;
    tile.field.resize(shd::FOG_TILE_TEXEL_COUNT);
    tile.material.resize(shd::FOG_TILE_TEXEL_COUNT);
    for (std::uint32_t z = 0; z < T; ++z)
        for (std::uint32_t y = 0; y < T; ++y)
            for (std::uint32_t x = 0; x < T; ++x) {
                const glm::uvec3 g = cell * shd::FOG_TILE_SPAN + glm::uvec3(x, y, z);
                const glm::vec3 p = shd::world_texel_position(world, g);
                shd::WorldTexelAccum a = shd::world_accum_begin(world.encoding.x);
                for (std::size_t i = 0; i < instances.size(); ++i) {
                    // The transform in float, as the shader applies it.
                    const glm::vec3 q =
                        glm::vec3(instances[i]->world_to_model * glm::vec4(p, 1.0f));
                    const voxel::FogSample s = fields[i]->sample(glm::dvec3(q));
                    shd::world_accum_add(a, s.distance, s.density, gpu[i]);
                }
                const std::size_t at = (std::size_t(z) * T + y) * T + x;
                shd::world_accum_encode(a, world.encoding.x, world.encoding.y, tile.field[at],
                                        tile.material[at]);
            }
    return tile;
}

}  // namespace brume::world
