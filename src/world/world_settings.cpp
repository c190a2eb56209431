#include "world/world_settings.h"

#include <cmath>

#include <fmt/format.h>

#include "brume/error.h"
#include "brume/scene_keys.h"
#include "shared/barrier.h"
#include "shared/fog_tile.h"
#include "voxel/fog_model_file.h"

namespace brume::world {

// The scene format checks a file's "media.world" and "media.barrier" with the same limits
// (brume/scene_checks.h), so that a scene the file accepts the world accepts too.
static_assert(scene::k_max_world_cells_per_axis == max_cells_per_axis);
static_assert(scene::k_max_world_cells == max_cells);
static_assert(scene::k_max_world_atlas_tiles == max_atlas_tiles);
static_assert(scene::k_world_model_tile_bytes == voxel::FOG_TILE_PAYLOAD_BYTES);
static_assert(scene::k_min_barrier_resolution == shd::BARRIER_MIN_RESOLUTION);
static_assert(scene::k_max_barrier_resolution == shd::BARRIER_MAX_RESOLUTION);

void check_world_settings(const WorldVolumeSettings& s, const char* where) {
    for (int a = 0; a < 3; ++a)
        if (s.cells[a] == 0 || s.cells[a] > max_cells_per_axis)
            throw Error(fmt::format("{}.cells: {} x {} x {}: each axis must be 1 to {}", where,
                                    s.cells.x, s.cells.y, s.cells.z, max_cells_per_axis));
    const std::uint64_t cells = std::uint64_t(s.cells.x) * s.cells.y * s.cells.z;
    if (cells > max_cells)
        throw Error(
            fmt::format("{}.cells: {} x {} x {} = {} cells: at most {} (the CPU grid "
                        "holds ~40 bytes a cell)",
                        where, s.cells.x, s.cells.y, s.cells.z, cells, max_cells));
    if (!(s.cell_size_m > 0.0f) || !std::isfinite(s.cell_size_m))
        throw Error(
            fmt::format("{}.cell_size_m: {}: must be finite and > 0", where, s.cell_size_m));
    for (int a = 0; a < 3; ++a)
        if (!std::isfinite(s.origin_m[a]) ||
            !std::isfinite(s.origin_m[a] + float(s.cells[a]) * s.cell_size_m))
            throw Error(fmt::format("{}.origin_m: ({}, {}, {}): the grid must lie in finite space",
                                    where, s.origin_m.x, s.origin_m.y, s.origin_m.z));
    if (s.atlas_tiles == 0 || s.atlas_tiles > max_atlas_tiles)
        throw Error(fmt::format("{}.atlas_tiles: {}: must be 1 to {} (a 15-bit address)", where,
                                s.atlas_tiles, max_atlas_tiles));
    if (s.tile_updates_per_frame == 0)
        throw Error(
            fmt::format("{}.tile_updates_per_frame: 0: no tile could ever be written", where));
    if (s.max_instances == 0)
        throw Error(fmt::format("{}.max_instances: 0: no instance could be placed", where));
    if (s.model_tile_loads_per_frame == 0)
        throw Error(fmt::format(
            "{}.model_tile_loads_per_frame: 0: no cell that needs a model tile could be written",
            where));
    // A frame's loads stay resident until the GPU side has copied them, and the ones arriving
    // for the next frame must fit beside them, or tiles would be dropped before their use.
    const std::uint64_t least = 2ull * s.model_tile_loads_per_frame * voxel::FOG_TILE_PAYLOAD_BYTES;
    if (s.model_cache_bytes < least)
        throw Error(
            fmt::format("{}.model_cache_bytes: {}: must be at least {} (two frames of "
                        "model_tile_loads_per_frame = {} tiles of {} bytes)",
                        where, s.model_cache_bytes, least, s.model_tile_loads_per_frame,
                        voxel::FOG_TILE_PAYLOAD_BYTES));
}

float world_voxel_size(const WorldVolumeSettings& s) {
    return s.cell_size_m / float(shd::FOG_TILE_SPAN);
}

glm::ivec3 world_cell_of(const WorldVolumeSettings& s, glm::vec3 position) {
    return glm::ivec3(glm::floor((position - s.origin_m) / s.cell_size_m));
}

}  // namespace brume::world
