#include "voxel/fog_model_field.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "shared/fog_tile.h"

namespace brume::voxel {

namespace {

constexpr std::uint32_t T = shd::FOG_TILE_TEXELS;

std::size_t texel_index(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
    return (std::size_t(z) * T + y) * T + x;
}

}  // namespace

DecodedTile decode_tile(const TilePayload& payload, double distance_range, double density_scale) {
    DecodedTile t;
    t.density.resize(shd::FOG_TILE_TEXEL_COUNT);
    t.distance.resize(shd::FOG_TILE_TEXEL_COUNT);
    float distance[16], density[16];
    for (std::uint32_t z = 0; z < T; ++z)
        for (std::uint32_t by = 0; by < 4; ++by)
            for (std::uint32_t bx = 0; bx < 4; ++bx) {
                const std::uint32_t block = shd::fog_tile_block_of(glm::uvec3(bx * 4, by * 4, z));
                bc::decode_bc1_scalar(payload.distance[block], distance);
                bc::decode_bc4(payload.density[block], density);
                for (std::uint32_t j = 0; j < 4; ++j)
                    for (std::uint32_t i = 0; i < 4; ++i) {
                        const std::size_t at = texel_index(bx * 4 + i, by * 4 + j, z);
                        t.distance[at] = shd::fog_distance_from_unorm(distance[j * 4 + i],
                                                                      float(distance_range));
                        t.density[at] = float(double(density[j * 4 + i]) * density_scale);
                    }
            }
    return t;
}

FogModelField::FogModelField(FogModelFile& file)
    : header_(file.header()), entries_(file.tiles()), decoded_of_tile_(entries_.size(), -1) {
    std::map<std::uint64_t, std::int64_t> by_offset;  // deduplicated tiles decode once
    for (std::size_t i = 0; i < entries_.size(); ++i) {
        if (entries_[i].kind != TileKind::compressed) continue;
        auto [it, inserted] =
            by_offset.try_emplace(entries_[i].offset, std::int64_t(decoded_.size()));
        if (inserted)
            decoded_.push_back(
                decode_tile(file.read_payload(i), header_.distance_range, header_.density_scale));
        decoded_of_tile_[i] = it->second;
    }
}

FogSample FogModelField::sample(glm::dvec3 position) const {
    return sample_lattice((position - header_.origin) / header_.voxel_size);
}

FogSample FogModelField::sample_lattice(glm::dvec3 lattice) const {
    // A position that is not a number holds no fog and allows no step.
    if (!std::isfinite(lattice.x) || !std::isfinite(lattice.y) || !std::isfinite(lattice.z))
        return FogSample{};
    const glm::dvec3 extent = glm::dvec3(header_.grid.tiles) * double(shd::FOG_TILE_SPAN);
    const glm::dvec3 clamped = glm::clamp(lattice, glm::dvec3(0.0), extent);
    const double outside = glm::length(lattice - clamped) * header_.voxel_size;
    // The tile that holds the point (fog_tile_of), the last one for the far faces.
    const glm::vec3 lf(clamped);
    const glm::uvec3 tile = glm::min(shd::fog_tile_of(lf), header_.grid.tiles - 1u);
    // Clamped to the tile as fog_tile_uv clamps it: float rounding of the tile choice may put
    // a point a hair outside the tile it picked.
    const glm::dvec3 local = glm::clamp(clamped - glm::dvec3(tile) * double(shd::FOG_TILE_SPAN),
                                        glm::dvec3(0.0), glm::dvec3(double(shd::FOG_TILE_SPAN)));
    const std::uint64_t index = header_.grid.index(tile);
    const TileEntry& entry = entries_[index];
    FogSample s;
    if (entry.kind != TileKind::compressed) {
        s.density = outside > 0.0 ? 0.0f : entry.density;
        s.distance =
            outside > 0.0 ? float(std::max(double(entry.distance), outside)) : entry.distance;
        return s;
    }
    const DecodedTile& t = decoded_[std::size_t(decoded_of_tile_[index])];
    const glm::dvec3 base = glm::min(glm::floor(local), glm::dvec3(T - 2));
    const glm::dvec3 f = local - base;
    const glm::uvec3 i0(base);
    double density = 0.0, distance = 0.0;
    for (std::uint32_t c = 0; c < 8; ++c) {
        const glm::uvec3 o(c & 1u, (c >> 1) & 1u, (c >> 2) & 1u);
        const double w =
            (o.x ? f.x : 1.0 - f.x) * (o.y ? f.y : 1.0 - f.y) * (o.z ? f.z : 1.0 - f.z);
        const std::size_t at = texel_index(i0.x + o.x, i0.y + o.y, i0.z + o.z);
        density += w * t.density[at];
        distance += w * t.distance[at];
    }
    s.density = outside > 0.0 ? 0.0f : float(density);
    s.distance = float(outside > 0.0 ? std::max(distance, outside) : distance);
    return s;
}

double FogModelField::optical_depth(glm::dvec3 p, glm::dvec3 d, double t0, double t1) const {
    const glm::dvec3 lp = (p - header_.origin) / header_.voxel_size;
    const glm::dvec3 ld = d / header_.voxel_size;
    // Outside the lattice there is no fog: clip the segment to it first (slabs), so that an
    // unbounded or far-reaching segment costs one piece per lattice plane inside, no more.
    const glm::dvec3 extent = glm::dvec3(header_.grid.tiles) * double(shd::FOG_TILE_SPAN);
    for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(lp[a]) || !std::isfinite(ld[a])) return 0.0;
        if (ld[a] == 0.0) {
            if (lp[a] < 0.0 || lp[a] > extent[a]) return 0.0;
            continue;
        }
        const double ta = (0.0 - lp[a]) / ld[a], tb = (extent[a] - lp[a]) / ld[a];
        t0 = std::max(t0, std::min(ta, tb));
        t1 = std::min(t1, std::max(ta, tb));
    }
    if (!(t1 > t0)) return 0.0;
    // The parameters where the segment crosses a lattice plane, in order.
    std::vector<double> cuts = {t0, t1};
    for (int a = 0; a < 3; ++a) {
        if (ld[a] == 0.0) continue;
        const double u0 = lp[a] + ld[a] * t0, u1 = lp[a] + ld[a] * t1;
        const double lo = std::ceil(std::min(u0, u1)), hi = std::floor(std::max(u0, u1));
        for (double u = lo; u <= hi; u += 1.0) cuts.push_back((u - lp[a]) / ld[a]);
    }
    std::sort(cuts.begin(), cuts.end());
    const double g = 0.5 / std::sqrt(3.0);  // Gauss-Legendre nodes at 1/2 +- 1/(2 sqrt 3)
    double tau = 0.0;
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
        const double a = std::max(cuts[i], t0), b = std::min(cuts[i + 1], t1);
        if (!(b > a)) continue;
        const double len = b - a;
        for (double node : {0.5 - g, 0.5 + g})
            tau += 0.5 * len * sample(p + d * (a + node * len)).density;
    }
    return tau;
}

}  // namespace brume::voxel
