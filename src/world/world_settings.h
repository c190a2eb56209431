// The world volume's settings, checked once when the world is created.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "brume/fog_world.h"

namespace brume::world {

// The largest tile address the indirection's 15 bits hold; the value with all 15 bits set
// is kept free so that no valid texel equals indirection_empty's address bits by accident.
inline constexpr std::uint32_t max_atlas_tiles = 32767u;
// Cells along an axis: the indirection is a 3D image, and 1024 cells of even 1 m are a
// square kilometre of fog per layer.
inline constexpr std::uint32_t max_cells_per_axis = 1024u;
// Cells in all: the CPU grid holds about 40 bytes a cell besides the indirection's 2 (the
// talk's 43 x 13 x 43 is 24,037), so 2^22 cells are ~170 MiB, not the 40 GiB of 1024^3.
inline constexpr std::uint64_t max_cells = 1ull << 22;

// Throws brume::Error naming `where`.field and the reason for settings a world cannot use:
// zero or oversized grids (an axis or the whole), a non-finite or non-positive cell size or origin,
// an atlas of 0 or more than max_atlas_tiles tiles, a zero update budget or instance limit, no
// model tile loads a frame or a model cache smaller than two frames of them.
void check_world_settings(const WorldVolumeSettings& settings, const char* where);

// Voxels along a cell's edge (one tile of 16^3 texels spans 15 voxels) and their size.
float world_voxel_size(const WorldVolumeSettings& settings);

// The cell holding a world position (may lie outside the grid: callers check).
glm::ivec3 world_cell_of(const WorldVolumeSettings& settings, glm::vec3 position);

}  // namespace brume::world
