#include "assets/fog_downsample.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "brume/error.h"

namespace brume::assets {

namespace {

constexpr float far_away = 1e20f;  // "no feature" in the squared distance transform

// Felzenszwalb & Huttenlocher's 1D squared Euclidean distance transform of f (0 at features,
// far_away elsewhere) over n samples one unit apart; v and z are scratch (n and n + 1).
void squared_edt_1d(const float* f, std::size_t n, float* d, std::vector<std::size_t>& v,
                    std::vector<double>& z) {
    auto meet = [&](std::size_t q, std::size_t p) {
        return ((double(f[q]) + double(q) * double(q)) - (double(f[p]) + double(p) * double(p))) /
               (2.0 * (double(q) - double(p)));
    };
    std::size_t k = 0;
    v[0] = 0;
    z[0] = -std::numeric_limits<double>::infinity();
    z[1] = std::numeric_limits<double>::infinity();
    for (std::size_t q = 1; q < n; ++q) {
        double s = meet(q, v[k]);
        while (s <= z[k]) {  // z[0] is -inf, so k never goes below 0
            --k;
            s = meet(q, v[k]);
        }
        ++k;
        v[k] = q;
        z[k] = s;
        z[k + 1] = std::numeric_limits<double>::infinity();
    }
    k = 0;
    for (std::size_t q = 0; q < n; ++q) {
        while (z[k + 1] < double(q)) ++k;
        const double dq = double(q) - double(v[k]);
        d[q] = float(dq * dq + double(f[v[k]]));
    }
}

// The squared distance (in sub-voxel units) from the centre of every lattice point's own
// sub-voxel (index s i + c) to the nearest feature sub-voxel, by three separable passes that
// each keep only the lattice's rows.
std::vector<float> lattice_edt(const std::vector<std::uint8_t>& feature, glm::uvec3 m, glm::uvec3 n,
                               std::uint32_t s) {
    const std::uint32_t c = (s - 1) / 2;
    const std::size_t longest = std::max({m.x, m.y, m.z});
    std::vector<float> f(longest), d(longest);
    std::vector<double> z(longest + 1);
    std::vector<std::size_t> v(longest);
    // x: all rows of the sub-grid, keeping x = s i + c.
    std::vector<float> a(std::size_t(n.x) * m.y * m.z);
    for (std::uint32_t zz = 0; zz < m.z; ++zz)
        for (std::uint32_t y = 0; y < m.y; ++y) {
            const std::size_t row = (std::size_t(zz) * m.y + y) * m.x;
            for (std::uint32_t x = 0; x < m.x; ++x) f[x] = feature[row + x] ? 0.0f : far_away;
            squared_edt_1d(f.data(), m.x, d.data(), v, z);
            for (std::uint32_t i = 0; i < n.x; ++i)
                a[(std::size_t(zz) * m.y + y) * n.x + i] = d[s * i + c];
        }
    // y: for the kept x, keeping y = s j + c.
    std::vector<float> b(std::size_t(n.x) * n.y * m.z);
    for (std::uint32_t zz = 0; zz < m.z; ++zz)
        for (std::uint32_t i = 0; i < n.x; ++i) {
            for (std::uint32_t y = 0; y < m.y; ++y) f[y] = a[(std::size_t(zz) * m.y + y) * n.x + i];
            squared_edt_1d(f.data(), m.y, d.data(), v, z);
            for (std::uint32_t j = 0; j < n.y; ++j)
                b[(std::size_t(zz) * n.y + j) * n.x + i] = d[s * j + c];
        }
    // z: for the kept x and y, keeping z = s k + c.
    std::vector<float> out(std::size_t(n.x) * n.y * n.z);
    for (std::uint32_t j = 0; j < n.y; ++j)
        for (std::uint32_t i = 0; i < n.x; ++i) {
            for (std::uint32_t zz = 0; zz < m.z; ++zz)
                f[zz] = b[(std::size_t(zz) * n.y + j) * n.x + i];
            squared_edt_1d(f.data(), m.z, d.data(), v, z);
            for (std::uint32_t k = 0; k < n.z; ++k)
                out[(std::size_t(k) * n.y + j) * n.x + i] = d[s * k + c];
        }
    return out;
}

}  // namespace

Lattice plan_lattice(const FineVolume& source, double voxel_size) {
    if (!(voxel_size > 0.0) || !std::isfinite(voxel_size))
        throw Error(fmt::format("voxel size {} m is not a positive number", voxel_size));
    Lattice l;
    l.voxel_size = voxel_size;
    // One voxel of empty margin before the fog, so the border points hold no fog.
    l.origin = source.lo - voxel_size;
    glm::dvec3 needed{0.0};
    for (int a = 0; a < 3; ++a) {
        // Point n-1's voxel must start past the fog's end, with a voxel to spare.
        needed[a] = std::ceil((source.hi[a] - source.lo[a]) / voxel_size) + 3.0;
        if (!(needed[a] <= double(DownsampleLimits::max_points_per_axis)))
            throw Error(fmt::format(
                "the model at {} m voxels needs {} lattice points along {}, above the limit of "
                "{}: use a larger voxel size",
                voxel_size, needed[a], "xyz"[a], DownsampleLimits::max_points_per_axis));
    }
    l.grid = voxel::TileGrid::for_lattice(glm::uvec3(needed));
    l.points = l.grid.lattice_points();
    const std::uint64_t total = std::uint64_t(l.points.x) * l.points.y * l.points.z;
    if (total > DownsampleLimits::max_lattice_points)
        throw Error(fmt::format(
            "the model at {} m voxels is a lattice of {} x {} x {} points ({}), above the limit "
            "of {}: use a larger voxel size",
            voxel_size, l.points.x, l.points.y, l.points.z, total,
            DownsampleLimits::max_lattice_points));
    return l;
}

FogDownsample downsample(const FineVolume& source, double voxel_size, Progress* progress) {
    FogDownsample out;
    out.lattice = plan_lattice(source, voxel_size);
    Lattice& l = out.lattice;
    const glm::uvec3 n = l.points;

    // Sub-voxels per voxel edge: odd (the lattice point is a sub-voxel's centre), at most 5,
    // no finer than the source, and the sub-grid within its limit.
    const double ratio = voxel_size / source.voxel_size;
    std::uint32_t s = std::uint32_t(std::clamp(std::ceil(ratio - 1e-9), 1.0, 5.0));
    if (s % 2 == 0) --s;
    while (s > 1 && std::uint64_t(s) * n.x * s * n.y * s * n.z > DownsampleLimits::max_subcells)
        s -= 2;
    out.subdivision = s;
    const glm::uvec3 m = n * s;
    const std::size_t cells = std::size_t(m.x) * m.y * m.z;
    std::vector<float> mass(cells, 0.0f), cover(cells, 0.0f);

    // Every fine box's exact overlap with the sub-voxels (sub-voxel i spans [i, i + 1] in
    // sub-grid units u = (lattice + 0.5) s).
    if (progress) progress->stage("down-sample", 1);
    double source_mass = 0.0;
    std::vector<std::pair<std::uint32_t, double>> wx, wy, wz;
    auto overlaps = [](double a, double b, std::uint32_t size,
                       std::vector<std::pair<std::uint32_t, double>>& w) {
        w.clear();
        a = std::max(a, 0.0);
        b = std::min(b, double(size));
        if (!(b > a)) return;
        const std::uint32_t i0 = std::uint32_t(std::floor(a));
        const std::uint32_t i1 = std::min(size, std::uint32_t(std::ceil(b)));
        for (std::uint32_t i = i0; i < i1; ++i) {
            const double o = std::min(b, double(i) + 1.0) - std::max(a, double(i));
            if (o > 0.0) w.emplace_back(i, o);
        }
    };
    const double to_sub = double(s) / voxel_size;
    source.visit([&](const FineBox* boxes, std::size_t count) {
        for (std::size_t k = 0; k < count; ++k) {
            const FineBox& box = boxes[k];
            const glm::dvec3 size = box.hi - box.lo;
            source_mass += double(box.density) * size.x * size.y * size.z;
            const glm::dvec3 a = (box.lo - l.origin) * to_sub + 0.5 * s;
            const glm::dvec3 b = (box.hi - l.origin) * to_sub + 0.5 * s;
            overlaps(a.x, b.x, m.x, wx);
            overlaps(a.y, b.y, m.y, wy);
            overlaps(a.z, b.z, m.z, wz);
            for (const auto& [z, oz] : wz)
                for (const auto& [y, oy] : wy) {
                    const std::size_t row = (std::size_t(z) * m.y + y) * m.x;
                    for (const auto& [x, ox] : wx) {
                        const double o = ox * oy * oz;
                        mass[row + x] += float(double(box.density) * o);
                        cover[row + x] += float(o);
                    }
                }
        }
    });
    out.source_mass = source_mass;
    if (!(source_mass > 0.0)) throw Error("the source holds no fog (no density above zero)");

    // Density: the mean of each voxel's s^3 sub-voxels.
    const std::size_t points = std::size_t(n.x) * n.y * n.z;
    l.density.assign(points, 0.0f);
    const double inv = 1.0 / double(s * s * s);
    double lattice_mass = 0.0;
    for (std::uint32_t z = 0; z < n.z; ++z)
        for (std::uint32_t y = 0; y < n.y; ++y)
            for (std::uint32_t x = 0; x < n.x; ++x) {
                double sum = 0.0;
                for (std::uint32_t k = 0; k < s; ++k)
                    for (std::uint32_t j = 0; j < s; ++j) {
                        const std::size_t row = (std::size_t(z * s + k) * m.y + (y * s + j)) * m.x;
                        for (std::uint32_t i = 0; i < s; ++i) sum += mass[row + x * s + i];
                    }
                const float v = float(sum * inv);
                l.density[l.index(x, y, z)] = v;
                lattice_mass += double(v);
            }
    out.lattice_mass = lattice_mass * voxel_size * voxel_size * voxel_size;
    mass = {};

    // Distance: transforms of the fog and of the not-solid sub-voxels.
    if (progress) progress->stage("distance", 2);
    // A sub-voxel is solid when fog covers it to float rounding of the summed overlaps.
    constexpr float solid_cover = 1.0f - 1e-4f;
    std::vector<std::uint8_t> feature(cells);
    for (std::size_t i = 0; i < cells; ++i) feature[i] = cover[i] > 0.0f;
    const std::vector<float> to_fog = lattice_edt(feature, m, n, s);
    if (progress) progress->advance(1);
    for (std::size_t i = 0; i < cells; ++i) feature[i] = cover[i] < solid_cover;
    const std::vector<float> to_clear = lattice_edt(feature, m, n, s);
    const std::uint32_t c = (s - 1) / 2;
    const double r = std::sqrt(3.0) / (2.0 * s);  // a sub-voxel's half diagonal, voxels
    const double margin = std::sqrt(3.0) / 2.0;   // the trilinear blend's overshoot, voxels
    l.distance.assign(points, 0.0f);
    for (std::uint32_t z = 0; z < n.z; ++z)
        for (std::uint32_t y = 0; y < n.y; ++y)
            for (std::uint32_t x = 0; x < n.x; ++x) {
                const std::size_t own =
                    (std::size_t(z * s + c) * m.y + (y * s + c)) * m.x + (x * s + c);
                const std::size_t i = l.index(x, y, z);
                const double d = cover[own] > 0.0f ? -(std::sqrt(double(to_clear[i])) / s + r)
                                                   : std::sqrt(double(to_fog[i])) / s - r;
                l.distance[i] = float((d - margin) * voxel_size);
            }
    out.distance_bound = (margin + 2.0 * r) * voxel_size;
    if (progress) progress->finish();
    return out;
}

}  // namespace brume::assets
