// The tile grid of a fog model on the CPU (layout and maths: shaders/shared/fog_tile.h).
#pragma once

#include <cstdint>
#include <glm/glm.hpp>

#include "shared/fog_tile.h"

namespace brume::voxel {

// How a tile is stored: the talk drops empty tiles, keeps a uniform tile as one value, and
// block-compresses the rest.
enum class TileKind : std::uint8_t { empty = 0, uniform = 1, compressed = 2 };

const char* tile_kind_name(TileKind kind);

// The tiles that cover a lattice of points, and the linear index of each (x fastest).
struct TileGrid {
    glm::uvec3 tiles{0};

    static TileGrid for_lattice(glm::uvec3 points);
    std::uint64_t count() const { return std::uint64_t(tiles.x) * tiles.y * tiles.z; }
    std::uint64_t index(glm::uvec3 tile) const {
        return (std::uint64_t(tile.z) * tiles.y + tile.y) * tiles.x + tile.x;
    }
    glm::uvec3 tile_at(std::uint64_t index) const;
    // Lattice points the grid holds along each axis (the last tile's far border included).
    glm::uvec3 lattice_points() const { return tiles * shd::FOG_TILE_SPAN + 1u; }
};

}  // namespace brume::voxel
