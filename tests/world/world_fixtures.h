// Fog models for the world tests, written tile by tile so that each test knows which tiles are
// empty, uniform or compressed (a bake decides that from the shape; here the layout is the
// point). Payloads are deterministic bytes: the world's CPU side moves them, never decodes them.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <string>

#include <glm/glm.hpp>

#include "assets/fog_model_writer.h"
#include "voxel/fog_model_file.h"

namespace brume::test {

// The kind of tile (x, y, z) of a model of `tiles` tiles; compressed tiles get payload
// `payload_of(tile)` of `payload_count` distinct ones.
struct ModelLayout {
    glm::uvec3 tiles{1u};
    double voxel_size = 16.0;
    std::function<voxel::TileKind(glm::uvec3)> kind;
    float uniform_density = 0.5f;
    std::uint32_t payload_count = 1;
};

inline assets::BakedModel layout_model(const ModelLayout& layout) {
    assets::BakedModel m;
    voxel::FogModelHeader& h = m.header;
    h.voxel_size = layout.voxel_size;
    h.grid.tiles = layout.tiles;
    const glm::dvec3 extent = glm::dvec3(layout.tiles) * 15.0 * layout.voxel_size;
    h.origin = -0.5 * extent;  // the model centred on its origin
    h.bounds_min = h.origin + layout.voxel_size;
    h.bounds_max = h.origin + extent - layout.voxel_size;
    h.distance_range = 4.0 * layout.voxel_size;
    h.density_scale = 1.0;
    const voxel::TileGrid grid = h.grid;
    std::uint32_t compressed = 0;
    for (std::uint64_t i = 0; i < grid.count(); ++i)
        compressed += layout.kind(grid.tile_at(i)) == voxel::TileKind::compressed ? 1u : 0u;
    // The format holds at most one payload per compressed tile.
    const std::uint32_t payload_count = std::min(layout.payload_count, compressed);
    for (std::uint32_t i = 0; i < payload_count; ++i) {
        voxel::TilePayload p;
        for (std::size_t b = 0; b < p.distance.size(); ++b)
            for (std::size_t k = 0; k < 8; ++k) {
                p.distance[b][k] = std::uint8_t(i * 37u + b * 11u + k);
                p.density[b][k] = std::uint8_t(i * 53u + b * 7u + k * 3u);
            }
        m.payloads.push_back(p);
    }
    h.payload_count = payload_count;
    voxel::place_sections(h);
    m.entries.resize(grid.count());
    std::uint32_t next = 0;
    for (std::uint64_t i = 0; i < grid.count(); ++i) {
        voxel::TileEntry& e = m.entries[i];
        e.kind = layout.kind(grid.tile_at(i));
        if (e.kind == voxel::TileKind::empty) {
            e.distance = float(h.distance_range);
            ++h.stats.empty_tiles;
        } else if (e.kind == voxel::TileKind::uniform) {
            e.density = layout.uniform_density;
            e.distance = -float(h.distance_range);
            ++h.stats.uniform_tiles;
        } else {
            const std::uint32_t k = next++ % payload_count;
            const auto bytes = voxel::encode_payload(m.payloads[k]);
            e.crc = voxel::crc32(bytes.data(), bytes.size());
            e.offset = h.payload_offset + std::uint64_t(k) * voxel::FOG_TILE_PAYLOAD_BYTES;
            ++h.stats.compressed_tiles;
        }
    }
    return m;
}

inline void write_layout_model(const std::string& path, const ModelLayout& layout) {
    assets::write_fog_model(path, layout_model(layout));
}

// n^3 tiles: a shell of compressed tiles around uniform ones (a fog bank seen from inside).
inline ModelLayout shell_model(std::uint32_t n) {
    ModelLayout l;
    l.tiles = glm::uvec3(n);
    l.payload_count = 4;
    l.kind = [n](glm::uvec3 t) {
        const bool shell =
            glm::any(glm::equal(t, glm::uvec3(0u))) || glm::any(glm::equal(t, glm::uvec3(n - 1u)));
        return shell ? voxel::TileKind::compressed : voxel::TileKind::uniform;
    };
    return l;
}

inline ModelLayout all_of(glm::uvec3 tiles, voxel::TileKind kind) {
    ModelLayout l;
    l.tiles = tiles;
    l.payload_count = 2;
    l.kind = [kind](glm::uvec3) { return kind; };
    return l;
}

// Mostly empty tiles with one compressed in the middle of the bottom layer.
inline ModelLayout sparse_model() {
    ModelLayout l;
    l.tiles = {4u, 1u, 4u};
    l.kind = [](glm::uvec3 t) {
        return t == glm::uvec3(1u, 0u, 2u) ? voxel::TileKind::compressed : voxel::TileKind::empty;
    };
    return l;
}

}  // namespace brume::test
