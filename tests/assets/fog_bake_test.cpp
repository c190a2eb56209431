// Baking known shapes: OpenVDB level sets and fog volumes (written with OpenVDB itself) and
// recipes, down-sampled, tiled and encoded; mass, distance and seams measured against the
// source.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "assets/vdb_import.h"
#include "bake_fixtures.h"
#include "shared/fog_tile.h"
#include "support/test_files.h"
#include "vdb_fixtures.h"
#include "voxel/fog_model_field.h"

namespace brume {
namespace {

// Metres; the fine grids are 0.5 m, so s = 3 sub-voxels, and each shape spans 2 x 2 x 2 tiles.
constexpr double model_voxel = 2.0;
constexpr double fine_voxel = 0.5;

struct ShapeCase {
    const char* name;
    test::VdbShapeSpec spec;
    double volume, area;  // the exact shape's
};

// Names the case in test listings (instead of its bytes).
void PrintTo(const ShapeCase& c, std::ostream* os) {
    *os << c.name;
}

std::vector<ShapeCase> shape_cases() {
    const double pi = 3.14159265358979;
    std::vector<ShapeCase> out;
    for (bool fog : {false, true}) {
        test::VdbShapeSpec sphere{test::VdbShape::sphere, 22.0,       0.0,
                                  {0.5, -1.0, 2.0},       fine_voxel, fog};
        test::VdbShapeSpec box{test::VdbShape::box, 18.0, 0.0, {0.0, 0.0, 0.0}, fine_voxel, fog};
        test::VdbShapeSpec torus{test::VdbShape::torus, 18.0,       7.0,
                                 {0.0, 0.0, 0.0},       fine_voxel, fog};
        out.push_back({fog ? "sphere_fog" : "sphere_level_set", sphere,
                       4.0 / 3.0 * pi * std::pow(22.0, 3), 4.0 * pi * 22.0 * 22.0});
        out.push_back({fog ? "box_fog" : "box_level_set", box, std::pow(36.0, 3), 6 * 36.0 * 36.0});
        out.push_back({fog ? "torus_fog" : "torus_level_set", torus, 2 * pi * pi * 18.0 * 49.0,
                       4 * pi * pi * 18.0 * 7.0});
    }
    return out;
}

struct Baked {
    assets::FineVolume source;
    assets::BakeResult result;
    std::unique_ptr<voxel::FogModelFile> file;
    std::unique_ptr<voxel::FogModelField> field;
};

Baked bake_volume(assets::FineVolume source, double voxel) {
    Baked b;
    b.source = std::move(source);
    b.result = assets::bake_fog_model(b.source, voxel, nullptr, "test");
    b.file = std::make_unique<voxel::FogModelFile>(
        voxel::FogModelFile::from_bytes("test.brumefog", assets::fog_model_bytes(b.result.model)));
    b.field = std::make_unique<voxel::FogModelField>(*b.file);
    return b;
}

class BakeShape : public test::TempDirTest, public ::testing::WithParamInterface<ShapeCase> {
protected:
    Baked bake() {
        const std::string path = this->path("shape.vdb");
        test::write_vdb_shape(path, GetParam().spec);
        return bake_volume(assets::open_vdb(path, ""), model_voxel);
    }
};

// Mass: the lattice holds each coarse voxel's mean, computed from exact overlaps, so its mass
// is the source's up to float rounding: the sub-voxel sums are floats of ~30 terms (relative
// error ~1e-6), hence 1e-5. The decoded mass moves by BC4's rounding on the compressed tiles:
// at most the measured largest texel error times the texels there (the bound below, reached
// only when every error has the same sign, as on a box whose faces all round alike), and
// within the documented budget of 1% (measured up to 7.4e-4 here; 3.7e-3 for the box
// fog volume at 4 m voxels, where nearly every voxel is on the boundary). A level
// set's own mass (density clamp(1/2 - phi/dx, 0, 1)) is the shape's volume within half a
// voxel times its area (the ramp's first-order error).
TEST_P(BakeShape, MassIsConserved) {
    const Baked b = bake();
    const auto& h = b.result.model.header;
    const auto& st = h.stats;
    const double lattice_rel = (st.lattice_mass - st.source_mass) / st.source_mass;
    const double baked_rel = (st.baked_mass - st.lattice_mass) / st.lattice_mass;
    std::printf("%s: source %.6g, lattice %+.2e, decoded %+.2e relative\n", GetParam().name,
                st.source_mass, lattice_rel, baked_rel);
    EXPECT_LE(std::fabs(lattice_rel), 1e-5);
    const double voxel3 = std::pow(h.voxel_size, 3);
    const double encoded_points =
        double(st.compressed_tiles) * std::pow(double(shd::FOG_TILE_TEXELS), 3);
    EXPECT_LE(std::fabs(st.baked_mass - st.lattice_mass),
              double(st.density_max_error) * encoded_points * voxel3);
    EXPECT_LE(std::fabs(baked_rel), 1e-2);
    if (!GetParam().spec.fog) {
        EXPECT_LE(std::fabs(st.source_mass - GetParam().volume), 0.5 * GetParam().area * fine_voxel)
            << "level-set mass against the exact volume";
    }
}

// Distance, against the exact distance D to the source's fog boxes at random points near the
// surface outside (0 < D <= 3 voxels): the filtered decoded field must never exceed D (a
// march never skips fog; float slack 1e-5 voxels), and lies at most
// sqrt(3)/2 (lattice margin) + sqrt(3)/s (sub-voxel bound) + sqrt(3)/2 (trilinear blend of a
// 1-Lipschitz function) voxels plus the BC1 encoding's measured error below min(D, range).
// Inside the fog (D = 0) the field is <= 0.
TEST_P(BakeShape, DistanceIsConservativeAndBounded) {
    const Baked b = bake();
    const test::VdbShapeSpec spec = GetParam().spec;
    const test::FogBoxes fog(b.source, [&](const assets::FineBox& box) {
        const double half_diagonal = 0.5 * glm::length(box.hi - box.lo);
        return std::fabs(test::shape_distance(spec, 0.5 * (box.lo + box.hi))) <=
               2.0 * spec.voxel_size + half_diagonal;
    });
    const auto& h = b.result.model.header;
    const double s = b.result.downsample.subdivision;
    const double bound =
        (std::sqrt(3.0) + std::sqrt(3.0) / s) * h.voxel_size + h.stats.distance_max_error;
    const double slack = 1e-5 * h.voxel_size;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int outside = 0, inside = 0;
    double worst_over = -1e9, worst_under = 0.0;
    for (int i = 0; i < 20000 && outside < 300; ++i) {
        const glm::dvec3 p =
            h.bounds_min - 3.0 * h.voxel_size +
            glm::dvec3(u(rng), u(rng), u(rng)) * (h.bounds_max - h.bounds_min + 6.0 * h.voxel_size);
        // Only near the surface (the analytic distance a prefilter; the exact one decides).
        const double analytic = test::shape_distance(spec, p);
        if (analytic > 4.0 * h.voxel_size || analytic < -2.0 * h.voxel_size) continue;
        const double d = analytic < -2.0 * spec.voxel_size ? 0.0 : fog.distance(p);
        const double f = b.field->sample(p).distance;
        if (d == 0.0) {
            ++inside;
            EXPECT_LE(f, slack) << "inside the fog at " << p.x << ", " << p.y << ", " << p.z;
            continue;
        }
        if (d > 3.0 * h.voxel_size) continue;
        ++outside;
        worst_over = std::max(worst_over, f - d);
        worst_under = std::max(worst_under, std::min(d, h.distance_range) - f);
        EXPECT_LE(f, d + slack) << "overstep at " << p.x << ", " << p.y << ", " << p.z;
        EXPECT_GE(f, std::min(d, h.distance_range) - bound - slack);
    }
    std::printf(
        "%s: %d outside, %d inside; field - D max %.3f m, below D max %.3f m (bound %.3f "
        "m), BC1 error max %.3f m\n",
        GetParam().name, outside, inside, worst_over, worst_under, bound,
        h.stats.distance_max_error);
    EXPECT_GE(outside, 100);
    EXPECT_LE(h.stats.distance_max_overshoot, 0.0f) << "BC1 at_most rounds down";
}

// Seams: neighbours share their border planes exactly before encoding. After encoding the
// z-planes are the same 16 blocks (identical bytes, so equal); x and y planes are in
// different blocks, so the filtered field may jump there by at most the two sides' encoding
// errors (2 x the measured maximum) plus the slope over the +-1e-6 voxel step taken.
TEST_P(BakeShape, TilesAreSeamless) {
    const Baked b = bake();
    const assets::Lattice& l = b.result.downsample.lattice;
    const auto& h = b.result.model.header;
    const float range = float(h.distance_range);
    std::vector<float> da(4096), sa(4096), db(4096), sb(4096);
    for (std::uint64_t i = 0; i < l.grid.count(); ++i) {
        const glm::uvec3 t = l.grid.tile_at(i);
        for (int a = 0; a < 3; ++a) {
            glm::uvec3 n = t;
            if (++n[a] >= l.grid.tiles[a]) continue;
            assets::gather_tile(l, t, range, da.data(), sa.data());
            assets::gather_tile(l, n, range, db.data(), sb.data());
            for (std::uint32_t v = 0; v < 16; ++v)
                for (std::uint32_t w = 0; w < 16; ++w) {
                    glm::uvec3 pa(v, w, 0), pb(v, w, 0);
                    pa = a == 0   ? glm::uvec3(15, v, w)
                         : a == 1 ? glm::uvec3(v, 15, w)
                                  : glm::uvec3(v, w, 15);
                    pb = a == 0   ? glm::uvec3(0, v, w)
                         : a == 1 ? glm::uvec3(v, 0, w)
                                  : glm::uvec3(v, w, 0);
                    const std::size_t ia = (pa.z * 16 + pa.y) * 16 + pa.x;
                    const std::size_t ib = (pb.z * 16 + pb.y) * 16 + pb.x;
                    ASSERT_EQ(da[ia], db[ib]);
                    ASSERT_EQ(sa[ia], sb[ib]);
                }
        }
    }
    const double eps = 1e-6;
    const double density_jump = 2.0 * h.stats.density_max_error + 1e-4;
    const double distance_jump = 2.0 * h.stats.distance_max_error + 1e-4 * h.voxel_size;
    double worst[3][2] = {{0, 0}, {0, 0}, {0, 0}};
    for (int a = 0; a < 3; ++a)
        for (std::uint32_t t = 1; t < l.grid.tiles[a]; ++t)
            for (double v = 0.25; v < double(l.points[(a + 1) % 3] - 1); v += 0.7)
                for (double w = 0.25; w < double(l.points[(a + 2) % 3] - 1); w += 0.7) {
                    glm::dvec3 p;
                    p[a] = 15.0 * t;
                    p[(a + 1) % 3] = v;
                    p[(a + 2) % 3] = w;
                    glm::dvec3 lo = p, hi = p;
                    lo[a] -= eps;
                    hi[a] += eps;
                    const voxel::FogSample x = b.field->sample_lattice(lo);
                    const voxel::FogSample y = b.field->sample_lattice(hi);
                    worst[a][0] = std::max(worst[a][0], double(std::fabs(x.density - y.density)));
                    worst[a][1] = std::max(worst[a][1], double(std::fabs(x.distance - y.distance)));
                }
    std::printf(
        "%s: largest jump across x, y, z tile planes: density %.2g %.2g %.2g, distance "
        "%.2g %.2g %.2g m\n",
        GetParam().name, worst[0][0], worst[1][0], worst[2][0], worst[0][1], worst[1][1],
        worst[2][1]);
    for (int a = 0; a < 2; ++a) {
        EXPECT_LE(worst[a][0], density_jump);
        EXPECT_LE(worst[a][1], distance_jump);
    }
    // z: the same blocks, so only the +-eps step (slope at most range / voxel) shows.
    EXPECT_LE(worst[2][0], 1e-4);
    EXPECT_LE(worst[2][1], 1e-4 * h.voxel_size);
}

INSTANTIATE_TEST_SUITE_P(Shapes, BakeShape, ::testing::ValuesIn(shape_cases()),
                         [](const auto& p) { return std::string(p.param.name); });

// A recipe with noise-shaped edges, a falloff, a smooth union and a smooth subtraction: the
// same mass and distance properties as the VDB shapes (tolerances as there).
TEST(BakeRecipe, NoisyRecipeConservesMassAndStaysConservative) {
    const std::string text = R"({"version": 1, "sample_spacing": 1.0, "density": 0.8,
        "falloff": 2.0, "edge_noise": {"amplitude": 2.0, "wavelength": 9, "octaves": 3, "seed": 5},
        "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 20},
                   {"type": "capsule", "a": [-20, 0, 0], "b": [20, 8, 0], "radius": 6, "blend": 4},
                   {"type": "box", "center": [12, 12, 12], "half_size": [8, 8, 8], "rounding": 2,
                    "op": "subtract", "blend": 3}]})";
    const assets::Recipe recipe = assets::parse_recipe(text, "noisy.json");
    const Baked b = bake_volume(assets::recipe_volume(recipe, model_voxel), model_voxel);
    const auto& h = b.result.model.header;
    EXPECT_LE(std::fabs(h.stats.lattice_mass - h.stats.source_mass) / h.stats.source_mass, 1e-5);
    EXPECT_LE(std::fabs(h.stats.baked_mass - h.stats.lattice_mass) / h.stats.lattice_mass, 1e-3);
    const test::FogBoxes fog(b.source);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int checked = 0;
    for (int i = 0; i < 2000 && checked < 200; ++i) {
        const glm::dvec3 p =
            h.bounds_min + glm::dvec3(u(rng), u(rng), u(rng)) * (h.bounds_max - h.bounds_min);
        const double d = fog.distance(p);
        if (d == 0.0 || d > 3.0 * h.voxel_size) continue;
        ++checked;
        EXPECT_LE(b.field->sample(p).distance, d + 1e-5 * h.voxel_size);
    }
    EXPECT_GE(checked, 100);
}

// A lattice built by hand so each kind's count is known: along x, tile 0 is empty (density
// 0, distance beyond the range), tiles 1 and 2 hold the same pattern (one payload), tile 3
// ramps from empty to the uniform value, tiles 4 and 5 are uniform (density 0.5, deep
// inside). Expected: 1 empty, 2 uniform, 3 compressed, 2 distinct payloads.
TEST(BakeTiles, KindsAndDeduplicationOfAConstructedLattice) {
    assets::Lattice l;
    l.grid.tiles = glm::uvec3(6, 1, 1);
    l.points = l.grid.lattice_points();
    l.voxel_size = 2.0;
    const float range = shd::FOG_DISTANCE_RANGE_VOXELS * 2.0f;
    const std::size_t n = std::size_t(l.points.x) * l.points.y * l.points.z;
    l.density.assign(n, 0.0f);
    l.distance.assign(n, 2.0f * range);
    for (std::uint32_t z = 0; z < l.points.z; ++z)
        for (std::uint32_t y = 0; y < l.points.y; ++y)
            for (std::uint32_t x = 0; x < l.points.x; ++x) {
                const std::uint32_t t = x / 15, i = x % 15;
                float dens = 0.0f, dist = 2.0f * range;
                if ((t == 1 || t == 2) && i != 0) {  // the pattern; its x = 0 planes stay empty
                    dens = 0.05f * float((i + y + 2 * z) % 7);
                    dist = 0.3f * float(i) - 0.2f * float(y);
                } else if (t == 3 && i != 0) {  // empty at x = 45, uniform from x = 60
                    dens = 0.5f * float(i) / 15.0f;
                    dist = range - 2.0f * range * float(i) / 15.0f;
                } else if (t >= 4) {
                    dens = 0.5f;
                    dist = -3.0f * range;
                }
                l.density[l.index(x, y, z)] = dens;
                l.distance[l.index(x, y, z)] = dist;
            }
    const assets::BakedModel m = assets::tile_lattice(l, nullptr);
    EXPECT_EQ(m.header.stats.empty_tiles, 1u);
    EXPECT_EQ(m.header.stats.uniform_tiles, 2u);
    EXPECT_EQ(m.header.stats.compressed_tiles, 3u);
    EXPECT_EQ(m.payloads.size(), 2u);
    EXPECT_EQ(m.entries[1].offset, m.entries[2].offset);
    EXPECT_EQ(m.entries[4].kind, voxel::TileKind::uniform);
    EXPECT_EQ(m.entries[4].density, 0.5f);
    EXPECT_EQ(m.entries[4].distance, -range);
    EXPECT_EQ(m.entries[0].kind, voxel::TileKind::empty);
    EXPECT_EQ(m.entries[0].distance, range);
}

}  // namespace
}  // namespace brume
