#include "assets/fog_tiler.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <unordered_map>

#include <tbb/parallel_for.h>

#include "assets/block_encode.h"
#include "brume/error.h"
#include "shared/fog_tile.h"
#include "voxel/fog_model_field.h"

namespace brume::assets {

namespace {

constexpr std::uint32_t T = shd::FOG_TILE_TEXELS;
constexpr std::size_t texels = shd::FOG_TILE_TEXEL_COUNT;

struct TileResult {
    voxel::TileEntry entry;
    voxel::TilePayload payload;
    // Encoding error against the lattice (compressed tiles only).
    double density_max = 0.0, density_sq = 0.0, distance_max = 0.0, distance_sq = 0.0;
    double overshoot = -std::numeric_limits<double>::infinity();
    std::size_t compared = 0;
    double baked_sum = 0.0;  // decoded density over the lattice points the tile owns
};

std::uint64_t fnv1a(const std::uint8_t* p, std::size_t n) {
    std::uint64_t h = 1469598103934665603ull;
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

}  // namespace

void gather_tile(const Lattice& l, glm::uvec3 tile, float range, float* density, float* distance) {
    const glm::uvec3 base = tile * shd::FOG_TILE_SPAN;
    for (std::uint32_t z = 0; z < T; ++z)
        for (std::uint32_t y = 0; y < T; ++y)
            for (std::uint32_t x = 0; x < T; ++x) {
                const std::size_t src = l.index(base.x + x, base.y + y, base.z + z);
                const std::size_t dst = (std::size_t(z) * T + y) * T + x;
                density[dst] = l.density[src];
                distance[dst] = std::clamp(l.distance[src], -range, range);
            }
}

BakedModel tile_lattice(const Lattice& l, Progress* progress) {
    const std::size_t points = std::size_t(l.points.x) * l.points.y * l.points.z;
    if (l.points != l.grid.lattice_points() || l.density.size() != points ||
        l.distance.size() != points || !(l.voxel_size > 0.0))
        throw Error("tile_lattice: the lattice's points do not match its tile grid");
    BakedModel model;
    voxel::FogModelHeader& h = model.header;
    h.voxel_size = l.voxel_size;
    h.origin = l.origin;
    h.grid = l.grid;
    h.distance_range = double(shd::FOG_DISTANCE_RANGE_VOXELS) * l.voxel_size;
    const float range = float(h.distance_range);
    float max_density = 0.0f;
    for (float d : l.density) max_density = std::max(max_density, d);
    h.density_scale = max_density > 0.0f ? double(max_density) : 1.0;
    const float scale = float(h.density_scale);

    const std::uint64_t count = l.grid.count();
    std::vector<TileResult> results(count);
    std::atomic<std::uint64_t> done{0};
    std::mutex progress_lock;
    if (progress) progress->stage("encode", count);
    tbb::parallel_for(std::uint64_t(0), count, [&](std::uint64_t index) {
        TileResult& r = results[index];
        const glm::uvec3 tile = l.grid.tile_at(index);
        std::vector<float> density(texels), distance(texels);
        gather_tile(l, tile, range, density.data(), distance.data());
        // The lattice points this tile owns: its shared far planes belong to the next tile.
        glm::uvec3 owned;
        for (int a = 0; a < 3; ++a) owned[a] = tile[a] + 1 == l.grid.tiles[a] ? T : T - 1;
        const bool density_flat =
            std::all_of(density.begin(), density.end(), [&](float v) { return v == density[0]; });
        const bool distance_flat = std::all_of(distance.begin(), distance.end(),
                                               [&](float v) { return v == distance[0]; });
        if (density_flat && distance_flat) {
            r.entry.kind = density[0] == 0.0f && distance[0] == range ? voxel::TileKind::empty
                                                                      : voxel::TileKind::uniform;
            r.entry.density = density[0];
            r.entry.distance = distance[0];
            r.baked_sum = double(density[0]) * owned.x * owned.y * owned.z;
        } else {
            r.entry.kind = voxel::TileKind::compressed;
            float block_distance[16], block_density[16];
            for (std::uint32_t z = 0; z < T; ++z)
                for (std::uint32_t by = 0; by < 4; ++by)
                    for (std::uint32_t bx = 0; bx < 4; ++bx) {
                        for (std::uint32_t j = 0; j < 4; ++j)
                            for (std::uint32_t i = 0; i < 4; ++i) {
                                const std::size_t at =
                                    (std::size_t(z) * T + by * 4 + j) * T + bx * 4 + i;
                                block_distance[j * 4 + i] =
                                    shd::fog_distance_to_unorm(distance[at], range);
                                block_density[j * 4 + i] = density[at] / scale;
                            }
                        const std::uint32_t block =
                            shd::fog_tile_block_of(glm::uvec3(bx * 4, by * 4, z));
                        r.payload.distance[block] =
                            bc::encode_bc1_scalar(block_distance, bc::ScalarBound::at_most);
                        r.payload.density[block] = bc::encode_bc4(block_density);
                    }
            const voxel::DecodedTile decoded =
                voxel::decode_tile(r.payload, h.distance_range, h.density_scale);
            for (std::uint32_t z = 0; z < T; ++z)
                for (std::uint32_t y = 0; y < T; ++y)
                    for (std::uint32_t x = 0; x < T; ++x) {
                        const std::size_t at = (std::size_t(z) * T + y) * T + x;
                        const double ed = double(decoded.density[at]) - density[at];
                        const double es = double(decoded.distance[at]) - distance[at];
                        r.density_max = std::max(r.density_max, std::fabs(ed));
                        r.density_sq += ed * ed;
                        r.distance_max = std::max(r.distance_max, std::fabs(es));
                        r.distance_sq += es * es;
                        r.overshoot = std::max(r.overshoot, es);
                        ++r.compared;
                        if (x < owned.x && y < owned.y && z < owned.z)
                            r.baked_sum += decoded.density[at];
                    }
        }
        const std::uint64_t n = ++done;
        // Progress is not thread-safe: whichever thread holds the lock reports.
        if (progress && progress_lock.try_lock()) {
            progress->advance(n);
            progress_lock.unlock();
        }
    });

    // Identical payloads once: a hash, then the bytes compared.
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> by_hash;
    std::vector<std::array<std::uint8_t, voxel::FOG_TILE_PAYLOAD_BYTES>> bytes;
    std::vector<std::uint32_t> payload_of(count, 0);
    voxel::FogModelStats& st = h.stats;
    double density_sq = 0.0, distance_sq = 0.0, baked = 0.0;
    double overshoot = -std::numeric_limits<double>::infinity();
    std::size_t compared = 0;
    for (std::uint64_t i = 0; i < count; ++i) {
        const TileResult& r = results[i];
        baked += r.baked_sum;
        if (r.entry.kind == voxel::TileKind::empty) ++st.empty_tiles;
        if (r.entry.kind == voxel::TileKind::uniform) ++st.uniform_tiles;
        if (r.entry.kind != voxel::TileKind::compressed) continue;
        ++st.compressed_tiles;
        st.density_max_error = std::max(st.density_max_error, float(r.density_max));
        st.distance_max_error = std::max(st.distance_max_error, float(r.distance_max));
        density_sq += r.density_sq;
        distance_sq += r.distance_sq;
        overshoot = std::max(overshoot, r.overshoot);
        compared += r.compared;
        const auto encoded = voxel::encode_payload(r.payload);
        auto& same = by_hash[fnv1a(encoded.data(), encoded.size())];
        std::uint32_t found = std::uint32_t(bytes.size());
        for (std::uint32_t k : same)
            if (std::memcmp(bytes[k].data(), encoded.data(), encoded.size()) == 0) found = k;
        if (found == bytes.size()) {
            same.push_back(found);
            bytes.push_back(encoded);
            model.payloads.push_back(r.payload);
        }
        payload_of[i] = found;
    }
    if (compared) {
        st.density_rms_error = float(std::sqrt(density_sq / double(compared)));
        st.distance_rms_error = float(std::sqrt(distance_sq / double(compared)));
        st.distance_max_overshoot = float(overshoot);
    }
    st.lattice_mass = 0.0;
    for (float d : l.density) st.lattice_mass += double(d);
    const double volume = l.voxel_size * l.voxel_size * l.voxel_size;
    st.lattice_mass *= volume;
    st.baked_mass = baked * volume;

    h.payload_count = std::uint32_t(model.payloads.size());
    voxel::place_sections(h);
    model.entries.resize(count);
    for (std::uint64_t i = 0; i < count; ++i) {
        model.entries[i] = results[i].entry;
        if (model.entries[i].kind != voxel::TileKind::compressed) continue;
        model.entries[i].offset =
            h.payload_offset + std::uint64_t(payload_of[i]) * voxel::FOG_TILE_PAYLOAD_BYTES;
        model.entries[i].crc =
            voxel::crc32(bytes[payload_of[i]].data(), bytes[payload_of[i]].size());
    }
    if (progress) progress->finish();
    return model;
}

}  // namespace brume::assets
