#include "voxel/fog_tile.h"

namespace brume::voxel {

const char* tile_kind_name(TileKind kind) {
    switch (kind) {
        case TileKind::empty:
            return "empty";
        case TileKind::uniform:
            return "uniform";
        case TileKind::compressed:
            return "compressed";
    }
    return "unknown";
}

TileGrid TileGrid::for_lattice(glm::uvec3 points) {
    return TileGrid{glm::uvec3(shd::fog_tiles_for_points(points.x),
                               shd::fog_tiles_for_points(points.y),
                               shd::fog_tiles_for_points(points.z))};
}

glm::uvec3 TileGrid::tile_at(std::uint64_t i) const {
    const std::uint64_t x = i % tiles.x, y = (i / tiles.x) % tiles.y,
                        z = i / (std::uint64_t(tiles.x) * tiles.y);
    return glm::uvec3(glm::uint(x), glm::uint(y), glm::uint(z));
}

}  // namespace brume::voxel
