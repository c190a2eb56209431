// The world volume's GPU tile update (world/tile_update_pass.h) against its CPU twin
// (world/tile_composite_cpu.h): five instances of four baked models, overlapping, rotated and
// scaled, with different materials, composited into every cell of a small world; the
// staging volume before compression, the compressed blocks, the decoded tiles, the seams
// between neighbouring tiles, and the material id (noise type and danger class): the rule
// for a texel's danger class and the id's precision after compression.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include "assets/block_encode.h"
#include "shared/block_compression.h"
#include "world/tile_composite_cpu.h"
#include "world_gpu_rig.h"

namespace brume {
namespace {

using namespace world;

constexpr std::uint32_t T = shd::FOG_TILE_TEXELS;

using Scene = test::CompositeScene;

class TileCompositeGpu : public test::GpuTest {
protected:
    // The staging volume of the last record, as floats: field (distance u, density u, k u),
    // material (rgba).
    void read_staging(test::WorldRig& rig, std::vector<glm::vec3>& field,
                      std::vector<glm::vec4>& material) {
        const auto* s = rig.pass.last_staging();
        ASSERT_NE(s, nullptr);
        const auto d = gpu::readback_image(ctx(), const_cast<gpu::Image&>(s->distance));
        const auto r = gpu::readback_image(ctx(), const_cast<gpu::Image&>(s->density));
        const auto m = gpu::readback_image(ctx(), const_cast<gpu::Image&>(s->material));
        const std::size_t n = d.size() / 4;
        field.resize(n);
        material.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            float dist;
            std::uint32_t rg;
            std::memcpy(&dist, d.data() + 4 * i, 4);
            std::memcpy(&rg, r.data() + 4 * i, 4);
            const glm::vec2 dk = glm::unpackHalf2x16(rg);
            field[i] = glm::vec3(dist, dk.x, dk.y);
            for (int c = 0; c < 4; ++c)
                material[i][c] = float(std::uint8_t(m[4 * i + std::size_t(c)])) / 255.0f;
        }
    }
};

// Texel (x, y, z) of slab w in a staging volume.
std::size_t slab_at(std::uint32_t w, std::uint32_t x, std::uint32_t y, std::uint32_t z) {
    return ((std::size_t(w) * T + z) * T + y) * T + x;
}

std::uint32_t material_id(float alpha) {
    return shd::world_material_from_unorm(alpha);
}
std::uint32_t danger_of(float alpha) {
    return shd::world_material_danger(material_id(alpha));
}

// The danger classes a texel may hold (bit c: class c) when the two sides' model densities
// differ by lavapipe's BC4 interpolants (up to 1.6 8-bit steps of each model's density
// scale), and the one the rule gives for the CPU twin's own densities: the highest class
// among the instances with density > 0, else the nearest instance's. An instance whose CPU
// density lies in (0, that disagreement] may have none on the GPU; within 1e-3 m of the
// nearest instance's distance (the staging's 2e-5 u is 6e-4 m), another may be the nearest.
struct DangerRule {
    std::uint32_t exact = 0;
    std::uint32_t possible = 0;
    std::uint32_t dense_classes = 0;  // bit c: an instance of class c gives density on both
                                      // sides (above the disagreement)
};

std::vector<DangerRule> danger_rule(const shd::GpuWorldVolume& w, glm::uvec3 cell,
                                    const Scene& scene) {
    std::vector<DangerRule> out(shd::FOG_TILE_TEXEL_COUNT);
    for (std::uint32_t z = 0; z < T; ++z)
        for (std::uint32_t y = 0; y < T; ++y)
            for (std::uint32_t x = 0; x < T; ++x) {
                const glm::vec3 p =
                    shd::world_texel_position(w, cell * shd::FOG_TILE_SPAN + glm::uvec3(x, y, z));
                float density[8], distance[8];
                std::uint32_t danger[8];
                const std::size_t n = std::min<std::size_t>(scene.instances.size(), 8);
                float nearest = 3e38f;
                std::uint32_t nearest_class = 0;
                for (std::size_t i = 0; i < n; ++i) {
                    const InstanceRecord& r = scene.instances[i];
                    const glm::vec3 q = glm::vec3(r.world_to_model * glm::vec4(p, 1.0f));
                    const voxel::FogSample f = scene.models[r.model]->field->sample(glm::dvec3(q));
                    density[i] = f.density;
                    distance[i] = f.distance * r.scale;
                    danger[i] = std::uint32_t(r.material.danger);
                    if (distance[i] < nearest) {
                        nearest = distance[i];
                        nearest_class = danger[i];
                    }
                }
                DangerRule& rule = out[(std::size_t(z) * T + y) * T + x];
                std::uint32_t strict = 0, loose = 0;  // 1 + the highest class, 0: none
                std::uint32_t ambiguous = 0;          // classes of the uncertain instances
                for (std::size_t i = 0; i < n; ++i) {
                    const InstanceRecord& r = scene.instances[i];
                    const float disagreement =
                        1.6f / 255.0f * float(scene.models[r.model]->file->header().density_scale);
                    if (density[i] > 0.0f) loose = std::max(loose, danger[i] + 1);
                    if (density[i] > disagreement) {
                        strict = std::max(strict, danger[i] + 1);
                        rule.dense_classes |= 1u << danger[i];
                    } else if (density[i] > 0.0f)
                        ambiguous |= 1u << danger[i];
                }
                rule.exact = loose > 0 ? loose - 1 : nearest_class;
                if (strict > 0) {
                    rule.possible = 1u << (strict - 1);
                    rule.possible |= ambiguous & ~((2u << (strict - 1)) - 1u);  // higher ones
                } else {
                    rule.possible = ambiguous;
                    for (std::size_t i = 0; i < n; ++i)
                        if (distance[i] <= nearest + 1e-3f) rule.possible |= 1u << danger[i];
                }
            }
    return out;
}

// The material ids after compression against the staging's (the GPU's, which the
// compression encodes), by 4x4 block: blocks of at most two ids, blocks of 3+ ids spanning
// at most 6, and the rest.
struct IdDecoding {
    std::size_t texels = 0;
    std::size_t blocks[3] = {0, 0, 0};
    std::size_t misdecoded[3] = {0, 0, 0};
    std::size_t danger_misdecoded = 0;
    std::uint32_t worst_offset = 0;  // ids
};

IdDecoding decode_ids(const std::vector<glm::vec4>& staging, const world::WorldLayers& layers,
                      const std::vector<world::TileWrite>& writes, glm::uvec3 tiles) {
    const glm::uvec3 size = tiles * T;
    IdDecoding out;
    for (std::uint32_t wi = 0; wi < writes.size(); ++wi) {
        const glm::uvec3 origin = shd::world_atlas_tile(writes[wi].atlas_tile, tiles) * T;
        for (std::uint32_t z = 0; z < T; ++z)
            for (std::uint32_t by = 0; by < 4; ++by)
                for (std::uint32_t bx = 0; bx < 4; ++bx) {
                    std::uint32_t staged[16], decoded[16], lo = 99, hi = 0, seen = 0;
                    for (int i = 0; i < 16; ++i) {
                        const std::uint32_t x = bx * 4 + std::uint32_t(i % 4),
                                            y = by * 4 + std::uint32_t(i / 4);
                        staged[i] = material_id(staging[slab_at(wi, x, y, z)].w);
                        const std::size_t at =
                            (std::size_t(origin.z + z) * size.y + origin.y + y) * size.x +
                            origin.x + x;
                        decoded[i] = material_id(layers.material[at].w);
                        lo = std::min(lo, staged[i]);
                        hi = std::max(hi, staged[i]);
                        seen |= 1u << staged[i];
                    }
                    const int kind = std::popcount(seen) <= 2 ? 0 : hi - lo <= 6 ? 1 : 2;
                    ++out.blocks[kind];
                    for (int i = 0; i < 16; ++i) {
                        ++out.texels;
                        const std::uint32_t offset = staged[i] > decoded[i]
                                                         ? staged[i] - decoded[i]
                                                         : decoded[i] - staged[i];
                        out.worst_offset = std::max(out.worst_offset, offset);
                        out.misdecoded[kind] += offset != 0;
                        out.danger_misdecoded += shd::world_material_danger(staged[i]) !=
                                                 shd::world_material_danger(decoded[i]);
                    }
                }
    }
    return out;
}

// Thresholds (shared/world_volume.h, "Precision"): blocks of at most two ids exact (the
// BC4 search's endpoints are the two levels, no interpolant needed); elsewhere at most one id
// off (the eight levels lie at most 11 / 14 of an id from any id the block holds, when the
// endpoints are its extremes).
void expect_id_precision(const IdDecoding& d) {
    EXPECT_EQ(d.misdecoded[0], 0u);
    EXPECT_LE(d.worst_offset, 1u);
}

void print(const char* what, const IdDecoding& d) {
    std::printf(
        "%s: material ids misdecoded %zu of %zu texels (danger class %zu), worst by %u id; "
        "blocks of <= 2 ids %zu (misdecoded texels %zu), of 3+ ids spanning <= 6 %zu (%zu), "
        "spanning 7+ %zu (%zu)\n",
        what, d.misdecoded[0] + d.misdecoded[1] + d.misdecoded[2], d.texels, d.danger_misdecoded,
        d.worst_offset, d.blocks[0], d.misdecoded[0], d.blocks[1], d.misdecoded[1], d.blocks[2],
        d.misdecoded[2]);
}

TEST_F(TileCompositeGpu, StagingMatchesTheCpuComposite) {
    test::WorldRig rig(ctx(), test::test_world_settings());
    Scene scene(rig.atlas.settings());
    rig.record(scene.update);
    std::vector<glm::vec3> field;
    std::vector<glm::vec4> material;
    read_staging(rig, field, material);

    // Thresholds, per texel:
    //   distance u: 2e-5 (6e-4 m of +-16 m): both filter the same decoded BC1 texels (the
    //     8-bit decoder is lavapipe's, bit-exact); what differs is float against double
    //     filtering and the float transform's rounding at 100 m (1e-5 m), far below this.
    //   density u: lavapipe's BC4 returns its 8-bit interpolants, FogModelField the
    //     specification's real ones, 1.6 8-bit steps apart at most: per instance 1.6 / 255 of
    //     its model's density scale, summed over the instances, over WORLD_DENSITY_MAX; plus
    //     the rg16f staging's rounding (2^-11 relative).
    //   k u, albedo and noise: where both sides hold density above that disagreement, the
    //     weights differ by it: k u by at most its relative size over the log range, the
    //     albedo by as much (its values lie in [0, 1]), plus rgba8's 1/510 and rg16f's 2^-11;
    //     the noise type exactly unless the two densest contributors are within it.
    //   danger class, every texel: the CPU twin's is the rule's for its own densities
    //     (exact), the GPU's one the rule allows within that disagreement (danger_rule).
    float scale_sum = 0.0f;
    for (const InstanceRecord& r : scene.instances)
        scale_sum += float(scene.models[r.model]->file->header().density_scale);
    const float density_tol = 1.6f / 255.0f * scale_sum / shd::WORLD_DENSITY_MAX + 1e-3f;
    double worst_distance = 0, worst_density = 0, worst_k = 0, worst_albedo = 0;
    std::size_t compared_material = 0, noise_mismatch = 0;
    std::size_t cpu_rule_breaks = 0, gpu_rule_breaks = 0, danger_differs = 0, texels = 0;
    const auto& w = rig.atlas.constants();
    for (std::uint32_t wi = 0; wi < scene.update.writes.size(); ++wi) {
        const world::CompositeTile cpu = scene.cpu(w, scene.update.writes[wi].cell);
        const std::vector<DangerRule> rule = danger_rule(w, scene.update.writes[wi].cell, scene);
        for (std::uint32_t z = 0; z < T; ++z)
            for (std::uint32_t y = 0; y < T; ++y)
                for (std::uint32_t x = 0; x < T; ++x) {
                    const std::size_t c = (std::size_t(z) * T + y) * T + x;
                    const glm::vec3 g = field[slab_at(wi, x, y, z)];
                    const glm::vec4 gm = material[slab_at(wi, x, y, z)];
                    const std::uint32_t gd = danger_of(gm.w), cd = danger_of(cpu.material[c].w);
                    ++texels;
                    cpu_rule_breaks += cd != rule[c].exact;
                    gpu_rule_breaks += (rule[c].possible >> gd & 1u) == 0;
                    danger_differs += gd != cd;
                    worst_distance =
                        std::max(worst_distance, double(std::abs(g.x - cpu.field[c].x)));
                    worst_density = std::max(worst_density, double(std::abs(g.y - cpu.field[c].y)));
                    const float dens = std::min(g.y, cpu.field[c].y) * shd::WORLD_DENSITY_MAX;
                    if (dens < 20.0f * density_tol * shd::WORLD_DENSITY_MAX) continue;
                    ++compared_material;
                    worst_k = std::max(worst_k, double(std::abs(g.z - cpu.field[c].z)));
                    for (int ch = 0; ch < 3; ++ch)
                        worst_albedo =
                            std::max(worst_albedo, double(std::abs(gm[ch] - cpu.material[c][ch])));
                    noise_mismatch += shd::world_material_noise(material_id(gm.w)) !=
                                      shd::world_material_noise(material_id(cpu.material[c].w));
                }
    }
    std::printf(
        "staging vs CPU: distance u %.3g, density u %.3g (tol %.3g), k u %.3g, albedo %.3g "
        "over %zu texels with density, noise mismatches %zu\n",
        worst_distance, worst_density, density_tol, worst_k, worst_albedo, compared_material,
        noise_mismatch);
    std::printf(
        "danger class of %zu texels: CPU against the rule %zu differ, GPU outside what the "
        "rule allows %zu, GPU against CPU %zu differ\n",
        texels, cpu_rule_breaks, gpu_rule_breaks, danger_differs);
    EXPECT_LE(worst_distance, 2e-5);
    EXPECT_LE(worst_density, density_tol);
    // Where the density is at least 20 disagreements, the weights are within 1/20 relative:
    // k's log code moves by at most ln(k ratio 250) / ln(4e4) / 20 = 0.026; albedo by 0.05.
    EXPECT_LE(worst_k, 0.026 + 1e-3);
    EXPECT_LE(worst_albedo, 0.05 + 1.0 / 510);
    EXPECT_GT(compared_material, 1000u);  // the comparison saw the fog
    EXPECT_LE(noise_mismatch, compared_material / 100);
    EXPECT_EQ(cpu_rule_breaks, 0u);
    EXPECT_EQ(gpu_rule_breaks, 0u);
}

TEST_F(TileCompositeGpu, BlocksAreTheCpuEncodersOfTheStaging) {
    // Threshold: bit-exact. The GPU encoders run the CPU encoders' search
    // (shared/block_compression.h) and are bit-identical to them on lavapipe
    // (tests/compress); this checks the pass feeds them the staging volume and copies every
    // write's blocks into its own slot of each layer. Except where lavapipe's division breaks
    // the BC4 search's ties otherwise (BC5, BC3's alpha): then as good, within 1%.
    if (ctx().info().name.find("llvmpipe") == std::string::npos)
        GTEST_SKIP() << "bit-exactness is measured on lavapipe only";
    test::WorldRig rig(ctx(), test::test_world_settings());
    Scene scene(rig.atlas.settings());
    rig.record(scene.update);
    std::vector<glm::vec3> field;
    std::vector<glm::vec4> material;
    read_staging(rig, field, material);
    const auto bc1 = rig.read_blocks(rig.atlas.distance_layer(), 8);
    const auto bc5 = rig.read_blocks(rig.atlas.density_layer(), 16);
    const auto bc3 = rig.read_blocks(rig.atlas.material_layer(), 16);
    const glm::uvec3 tiles = rig.atlas.atlas_tiles();
    const std::uint32_t bw = tiles.x * T / 4, bh = tiles.y * T / 4;
    std::size_t mismatches = 0, bc5_differing = 0, bc3_alpha_differing = 0;
    for (std::uint32_t wi = 0; wi < scene.update.writes.size(); ++wi) {
        const glm::uvec3 origin =
            shd::world_atlas_tile(scene.update.writes[wi].atlas_tile, tiles) * T;
        for (std::uint32_t z = 0; z < T; ++z)
            for (std::uint32_t by = 0; by < 4; ++by)
                for (std::uint32_t bx = 0; bx < 4; ++bx) {
                    float dist[16], red[16], green[16];
                    std::uint8_t rgba[64];
                    for (int i = 0; i < 16; ++i) {
                        const std::size_t at = slab_at(wi, bx * 4 + std::uint32_t(i % 4),
                                                       by * 4 + std::uint32_t(i / 4), z);
                        dist[i] = field[at].x;
                        red[i] = field[at].y;
                        green[i] = field[at].z;
                        for (int c = 0; c < 4; ++c)
                            rgba[4 * i + c] = std::uint8_t(std::lround(material[at][c] * 255.0f));
                    }
                    const std::size_t k =
                        (std::size_t(origin.z + z) * bh + origin.y / 4 + by) * bw + origin.x / 4 +
                        bx;
                    const bc::Block8 e1 = bc::encode_bc1_scalar(dist, bc::ScalarBound::at_most);
                    const bc::Block16 e5 = bc::encode_bc5(red, green);
                    const bc::Block16 e3 = bc::encode_bc3(rgba);
                    const bool same1 = std::memcmp(e1.data(), bc1.data() + k * 8, 8) == 0;
                    const bool same5 = std::memcmp(e5.data(), bc5.data() + k * 16, 16) == 0;
                    const bool same3 = std::memcmp(e3.data(), bc3.data() + k * 16, 16) == 0;
                    if (!same5 && same1 && same3) {
                        // lavapipe's division is not always IEEE-exact, and the BC4 search's
                        // least-squares step divides: a rare block settles elsewhere. Accepted
                        // when its squared error is within 1% of the CPU block's (the rule
                        // tests/compress applies to other drivers).
                        bc::Block16 g5;
                        std::memcpy(g5.data(), bc5.data() + k * 16, 16);
                        float cr[16], cg[16], gr[16], gg[16];
                        bc::decode_bc5(e5, cr, cg);
                        bc::decode_bc5(g5, gr, gg);
                        double ce = 0, ge = 0;
                        for (int i = 0; i < 16; ++i) {
                            ce += double(cr[i] - red[i]) * (cr[i] - red[i]) +
                                  double(cg[i] - green[i]) * (cg[i] - green[i]);
                            ge += double(gr[i] - red[i]) * (gr[i] - red[i]) +
                                  double(gg[i] - green[i]) * (gg[i] - green[i]);
                        }
                        ++bc5_differing;
                        EXPECT_LE(ge, 1.01 * ce + 1e-9)
                            << "write " << wi << " block (" << bx << ", " << by << ", " << z << ")";
                        continue;
                    }
                    if (!same3 && same1 && same5 &&
                        std::memcmp(e3.data() + 8, bc3.data() + k * 16 + 8, 8) == 0) {
                        // The same for BC3's alpha, which is BC4's search: the material id's
                        // levels (multiples of 255 / 11) make ties between an exact eight-value
                        // fit and an exact six-value one (0 and 93: (93, 0) or (92, 93)) that
                        // lavapipe's division breaks the other way. Accepted when the alpha
                        // the sampler returns (8-bit interpolants) is as close to the staging,
                        // in squared error within 1% of the CPU block's.
                        bc::Block16 g3;
                        std::memcpy(g3.data(), bc3.data() + k * 16, 16);
                        std::uint8_t cpu_rgba[64], gpu_rgba[64];
                        bc::decode_bc3(e3, cpu_rgba);
                        bc::decode_bc3(g3, gpu_rgba);
                        double ce = 0, ge = 0;
                        for (int i = 0; i < 16; ++i) {
                            const double a = rgba[4 * i + 3];
                            ce += (cpu_rgba[4 * i + 3] - a) * (cpu_rgba[4 * i + 3] - a);
                            ge += (gpu_rgba[4 * i + 3] - a) * (gpu_rgba[4 * i + 3] - a);
                        }
                        ++bc3_alpha_differing;
                        EXPECT_LE(ge, 1.01 * ce)
                            << "write " << wi << " block (" << bx << ", " << by << ", " << z << ")";
                        continue;
                    }
                    if (!(same1 && same5 && same3) && mismatches++ < 5)
                        ADD_FAILURE() << "write " << wi << " block (" << bx << ", " << by << ", "
                                      << z << ") differs from the CPU encoders': bc1 " << same1
                                      << " bc5 " << same5 << " bc3 " << same3;
                }
    }
    std::printf(
        "blocks: %zu differ from the CPU encoders' (BC1, BC3's colour, or BC5 or BC3's "
        "alpha outside 1%% of its error), %zu BC5 blocks and %zu BC3 alpha blocks differ "
        "within it, of %zu\n",
        mismatches, bc5_differing, bc3_alpha_differing, scene.update.writes.size() * 256);
    EXPECT_EQ(mismatches, 0u);
    EXPECT_LE(bc5_differing, scene.update.writes.size() * 256 / 100);  // rare: under 1%
}

TEST_F(TileCompositeGpu, DecodedTilesAreTheCpuCompositeWithinTheEncodingError) {
    test::WorldRig rig(ctx(), test::test_world_settings());
    Scene scene(rig.atlas.settings());
    rig.record(scene.update);
    const world::WorldLayers layers = rig.read_layers();
    const glm::uvec3 tiles = rig.atlas.atlas_tiles();
    const glm::uvec3 size = tiles * T;
    const auto& w = rig.atlas.constants();
    // The CPU pipeline: the CPU composite through the asset encoders, decoded the same way.
    double gpu_err[3] = {0, 0, 0}, cpu_err[3] = {0, 0, 0}, overshoot = 0;
    double gpu_sq[3] = {0, 0, 0}, cpu_sq[3] = {0, 0, 0};
    std::size_t n = 0, n_k = 0;
    for (std::uint32_t wi = 0; wi < scene.update.writes.size(); ++wi) {
        const world::CompositeTile cpu = scene.cpu(w, scene.update.writes[wi].cell);
        const glm::uvec3 origin =
            shd::world_atlas_tile(scene.update.writes[wi].atlas_tile, tiles) * T;
        for (std::uint32_t z = 0; z < T; ++z)
            for (std::uint32_t by = 0; by < 4; ++by)
                for (std::uint32_t bx = 0; bx < 4; ++bx) {
                    float dist[16], red[16], green[16], d1[16], r5[16], g5[16];
                    for (int i = 0; i < 16; ++i) {
                        const std::size_t c =
                            (std::size_t(z) * T + by * 4 + std::uint32_t(i / 4)) * T + bx * 4 +
                            std::uint32_t(i % 4);
                        dist[i] = cpu.field[c].x;
                        red[i] = cpu.field[c].y;
                        green[i] = cpu.field[c].z;
                    }
                    bc::decode_bc1_scalar(bc::encode_bc1_scalar(dist, bc::ScalarBound::at_most),
                                          d1);
                    const bc::Block16 b5 = bc::encode_bc5(red, green);
                    std::uint8_t half[8];
                    // lavapipe's 8-bit BC4 interpolants, as decode_world_layers reads the GPU's
                    for (int h = 0; h < 2; ++h) {
                        std::memcpy(half, b5.data() + 8 * h, 8);
                        std::uint64_t bits = 0;
                        for (int i = 0; i < 6; ++i) bits |= std::uint64_t(half[2 + i]) << (8 * i);
                        for (int i = 0; i < 16; ++i) {
                            const float v =
                                float(shd::bc4_palette_u8(half[0], half[1],
                                                          std::uint32_t((bits >> (3 * i)) & 7u))) /
                                255.0f;
                            (h == 0 ? r5 : g5)[i] = v;
                        }
                    }
                    for (int i = 0; i < 16; ++i) {
                        const std::size_t at = (std::size_t(origin.z + z) * size.y + origin.y +
                                                by * 4 + std::uint32_t(i / 4)) *
                                                   size.x +
                                               origin.x + bx * 4 + std::uint32_t(i % 4);
                        const double g[3] = {layers.distance[at], layers.density[at].x,
                                             layers.density[at].y};
                        const double c[3] = {dist[i], red[i], green[i]};
                        const double e[3] = {d1[i], r5[i], g5[i]};
                        overshoot = std::max(overshoot, g[0] - c[0]);
                        for (int l = 0; l < 3; ++l) {
                            // k where both sides hold density well above the staging's
                            // disagreement (the first test's rule): elsewhere it is the nearest
                            // instance's, and which one that is may differ
                            if (l == 2 && red[i] < 0.17f) continue;
                            gpu_err[l] = std::max(gpu_err[l], std::abs(g[l] - c[l]));
                            cpu_err[l] = std::max(cpu_err[l], std::abs(e[l] - c[l]));
                            gpu_sq[l] += (g[l] - c[l]) * (g[l] - c[l]);
                            cpu_sq[l] += (e[l] - c[l]) * (e[l] - c[l]);
                        }
                        ++n;
                        n_k += red[i] >= 0.17f;
                    }
                }
    }
    const char* names[3] = {"distance u", "density u", "k u"};
    const double count[3] = {double(n), double(n), double(n_k)};
    for (int l = 0; l < 3; ++l)
        std::printf("%s: GPU max %.4g rms %.4g, CPU encoders max %.4g rms %.4g\n", names[l],
                    gpu_err[l], std::sqrt(gpu_sq[l] / count[l]), cpu_err[l],
                    std::sqrt(cpu_sq[l] / count[l]));
    std::printf("distance overshoot (decoded - CPU composite, u): %.3g\n", overshoot);
    // Thresholds: the GPU's compressed tiles are as good as the asset encoders applied to the
    // CPU composite: the largest error within the CPU pipeline's own plus the staging's
    // disagreement (the previous test's bounds: 2e-5 distance, 0.0126 density, 0.027 k),
    // the RMS within 10% of it plus that disagreement. And the distance conservative: never
    // above the CPU composite by more than the staging's 2e-5.
    const double staging[3] = {2e-5, 0.0126, 0.027};
    for (int l = 0; l < 3; ++l) {
        EXPECT_LE(gpu_err[l], cpu_err[l] + staging[l]) << names[l];
        EXPECT_LE(std::sqrt(gpu_sq[l] / count[l]),
                  1.1 * std::sqrt(cpu_sq[l] / count[l]) + staging[l])
            << names[l];
    }
    EXPECT_LE(overshoot, 2e-5);

    // The material ids after compression against the staging the compression encoded.
    std::vector<glm::vec3> staging_field;
    std::vector<glm::vec4> staging_material;
    read_staging(rig, staging_field, staging_material);
    const IdDecoding ids = decode_ids(staging_material, layers, scene.update.writes, tiles);
    print("mixed materials", ids);
    expect_id_precision(ids);
}

TEST_F(TileCompositeGpu, ATexelsDangerIsTheHighestClassWithDensity) {
    // Three soft spheres, one of each danger class (material ids 1, 7 and 8: none with noise
    // 1, dangerous with noise 3, deadly with noise 0), overlapping pairwise and all three
    // in the middle.
    test::WorldRig rig(ctx(), test::test_world_settings());
    Scene scene(rig.atlas.settings());
    const glm::quat none(1, 0, 0, 0);
    scene.instances = {
        test::place(0, {-20.0f, 0.0f, 0.0f}, none, 1.0f,
                    test::material({0.9f, 0.8f, 0.7f}, 0.05f, 1, DangerClass::none)),
        test::place(0, {15.0f, 5.0f, -10.0f}, none, 1.0f,
                    test::material({0.5f, 0.5f, 0.9f}, 0.2f, 3, DangerClass::dangerous)),
        test::place(0, {0.0f, -5.0f, 25.0f}, none, 1.0f,
                    test::material({0.9f, 0.4f, 0.3f}, 1.0f, 0, DangerClass::deadly)),
    };
    scene.update.instances = scene.instances;
    for (world::TileWrite& tw : scene.update.writes) tw.instances = {0, 1, 2};
    rig.record(scene.update);
    std::vector<glm::vec3> field;
    std::vector<glm::vec4> material;
    read_staging(rig, field, material);

    // The staging volume, exactly: the CPU twin's class is the rule's for its own densities
    // and the GPU's is one the rule allows for densities within lavapipe's BC4 disagreement
    // (danger_rule); where all three classes give density, deadly.
    const auto& w = rig.atlas.constants();
    std::size_t cpu_rule_breaks = 0, gpu_rule_breaks = 0, gpu_not_exact = 0, cpu_differs = 0;
    std::size_t by_class[3] = {0, 0, 0}, overlapping = 0, all_three = 0, all_three_not_deadly = 0;
    for (std::uint32_t wi = 0; wi < scene.update.writes.size(); ++wi) {
        const world::CompositeTile cpu = scene.cpu(w, scene.update.writes[wi].cell);
        const std::vector<DangerRule> rule = danger_rule(w, scene.update.writes[wi].cell, scene);
        for (std::uint32_t z = 0; z < T; ++z)
            for (std::uint32_t y = 0; y < T; ++y)
                for (std::uint32_t x = 0; x < T; ++x) {
                    const std::size_t c = (std::size_t(z) * T + y) * T + x;
                    const glm::vec4 gm = material[slab_at(wi, x, y, z)];
                    const std::uint32_t gd = danger_of(gm.w), cd = danger_of(cpu.material[c].w);
                    cpu_rule_breaks += cd != rule[c].exact;
                    gpu_rule_breaks += (rule[c].possible >> gd & 1u) == 0;
                    gpu_not_exact += gd != rule[c].exact;
                    cpu_differs += material_id(gm.w) != material_id(cpu.material[c].w);
                    if (rule[c].dense_classes != 0) ++by_class[gd];
                    overlapping += std::popcount(rule[c].dense_classes) >= 2;
                    if (rule[c].dense_classes == 7u) {
                        ++all_three;
                        all_three_not_deadly += gd != shd::WORLD_DANGER_DEADLY;
                    }
                }
    }
    std::printf(
        "danger rule: texels with fog none %zu, dangerous %zu, deadly %zu; %zu with two or "
        "more classes of density, %zu with all three (%zu not deadly); CPU against the rule "
        "%zu, GPU outside what it allows %zu, GPU not the CPU-density rule's %zu; GPU "
        "against CPU material id %zu differ\n",
        by_class[0], by_class[1], by_class[2], overlapping, all_three, all_three_not_deadly,
        cpu_rule_breaks, gpu_rule_breaks, gpu_not_exact, cpu_differs);
    // The scene has what the test is about: fog of every class, and overlaps.
    for (std::size_t n : by_class) EXPECT_GT(n, 1000u);
    EXPECT_GT(overlapping, 1000u);
    EXPECT_GT(all_three, 100u);
    EXPECT_EQ(all_three_not_deadly, 0u);
    EXPECT_EQ(cpu_rule_breaks, 0u);
    EXPECT_EQ(gpu_rule_breaks, 0u);

    // After compression: within the id's stated precision.
    const IdDecoding ids =
        decode_ids(material, rig.read_layers(), scene.update.writes, rig.atlas.atlas_tiles());
    print("three danger classes", ids);
    expect_id_precision(ids);
}

TEST_F(TileCompositeGpu, TileBordersAreSeamless) {
    test::WorldRig rig(ctx(), test::test_world_settings());
    Scene scene(rig.atlas.settings());
    rig.record(scene.update);
    std::vector<glm::vec3> field;
    std::vector<glm::vec4> material;
    read_staging(rig, field, material);
    const world::WorldLayers layers = rig.read_layers();
    const glm::uvec3 tiles = rig.atlas.atlas_tiles();
    const glm::uvec3 size = tiles * T;
    const WorldVolumeSettings& s = rig.atlas.settings();
    auto write_of = [&](glm::uvec3 c) { return (c.z * s.cells.y + c.y) * s.cells.x + c.x; };
    auto atlas_at = [&](std::uint32_t slot, glm::uvec3 t) {
        const glm::uvec3 a = shd::world_atlas_tile(slot, tiles) * T + t;
        return (std::size_t(a.z) * size.y + a.y) * size.x + a.x;
    };
    // The shared plane of each pair of neighbours, in the staging volume (exact: both tiles
    // composite the very same world positions) and decoded (exact across z faces, where the
    // plane is the same 16 blocks in both tiles; across x and y faces the plane sits in
    // different blocks, so the two decodings may differ by the two encodings' errors: at
    // most the two encodings' largest errors, measured below).
    std::size_t staging_diff = 0, z_diff = 0;
    double xy_worst[3] = {0, 0, 0};
    for (std::uint32_t i = 0; i < s.cells.x * s.cells.y * s.cells.z; ++i) {
        const glm::uvec3 c(i % s.cells.x, (i / s.cells.x) % s.cells.y, i / (s.cells.x * s.cells.y));
        for (int a = 0; a < 3; ++a) {
            glm::uvec3 n = c;
            n[a] += 1;
            if (n[a] >= s.cells[a]) continue;
            for (std::uint32_t v = 0; v < T; ++v)
                for (std::uint32_t u = 0; u < T; ++u) {
                    glm::uvec3 t0(u, v, 0), t1(u, v, 0);
                    const int b = (a + 1) % 3, e = (a + 2) % 3;
                    t0[a] = T - 1;
                    t1[a] = 0;
                    t0[b] = t1[b] = u;
                    t0[e] = t1[e] = v;
                    const std::uint32_t w0 = write_of(c), w1 = write_of(n);
                    const std::size_t s0 = slab_at(w0, t0.x, t0.y, t0.z),
                                      s1 = slab_at(w1, t1.x, t1.y, t1.z);
                    staging_diff += field[s0] != field[s1] || material[s0] != material[s1];
                    const std::size_t d0 = atlas_at(w0, t0), d1 = atlas_at(w1, t1);
                    const double diff[3] = {std::abs(layers.distance[d0] - layers.distance[d1]),
                                            std::abs(layers.density[d0].x - layers.density[d1].x),
                                            std::abs(layers.density[d0].y - layers.density[d1].y)};
                    if (a == 2) {
                        z_diff += diff[0] != 0.0 || diff[1] != 0.0 || diff[2] != 0.0 ||
                                  layers.material[d0] != layers.material[d1];
                    } else {
                        for (int l = 0; l < 3; ++l) xy_worst[l] = std::max(xy_worst[l], diff[l]);
                    }
                }
        }
    }
    // The largest encoding error of each layer (decoded against the staging it encodes).
    double encoding[3] = {0, 0, 0};
    for (std::uint32_t wi = 0; wi < scene.update.writes.size(); ++wi)
        for (std::uint32_t z = 0; z < T; ++z)
            for (std::uint32_t y = 0; y < T; ++y)
                for (std::uint32_t x = 0; x < T; ++x) {
                    const glm::vec3 st = field[slab_at(wi, x, y, z)];
                    const std::size_t d = atlas_at(wi, {x, y, z});
                    encoding[0] =
                        std::max(encoding[0], double(std::abs(layers.distance[d] - st.x)));
                    encoding[1] =
                        std::max(encoding[1], double(std::abs(layers.density[d].x - st.y)));
                    encoding[2] =
                        std::max(encoding[2], double(std::abs(layers.density[d].y - st.z)));
                }
    std::printf(
        "seams: staging differences %zu, z-face decoded differences %zu, x/y-face worst "
        "decoded step: distance u %.4g, density u %.4g, k u %.4g (encoding max %.4g, "
        "%.4g, %.4g)\n",
        staging_diff, z_diff, xy_worst[0], xy_worst[1], xy_worst[2], encoding[0], encoding[1],
        encoding[2]);
    EXPECT_EQ(staging_diff, 0u);
    EXPECT_EQ(z_diff, 0u);
    // x and y faces: at most the two sides' encoding errors (the shared plane's staging is
    // identical), as for fog models (docs/fog_model_format.md, "Seams").
    for (int l = 0; l < 3; ++l) EXPECT_LE(xy_worst[l], 2.0 * encoding[l] + 1e-6);

    // The filtered field across a cell face: just inside each side of every face the
    // sampling function gives values within the seam's step (a trilinear fetch at a shared
    // plane reads only that plane), and the distance's change over 2 cm is at most 2 cm plus
    // that step (a 1-Lipschitz field).
    const std::vector<std::uint16_t> indirection = scene.indirection;
    const world::WorldVolumeField volume(rig.atlas.constants(), indirection, layers);
    const float range = rig.atlas.constants().encoding.x;
    double worst_step = 0.0, worst_density_step = 0.0, z_step = 0.0;
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    for (int a = 0; a < 3; ++a)
        for (std::uint32_t c = 1; c < s.cells[a]; ++c)
            for (int k = 0; k < 200; ++k) {
                glm::vec3 p = s.origin_m + glm::vec3(u01(rng), u01(rng), u01(rng)) *
                                               glm::vec3(s.cells) * s.cell_size_m;
                p[a] = s.origin_m[a] + float(c) * s.cell_size_m;
                glm::vec3 lo = p, hi = p;
                lo[a] -= 0.01f;
                hi[a] += 0.01f;
                const auto sa = volume.sample(lo), sb = volume.sample(hi);
                const double step = std::abs(sa.distance - sb.distance);
                if (a == 2) z_step = std::max(z_step, step);
                worst_step = std::max(worst_step, step);
                worst_density_step =
                    std::max(worst_density_step, double(std::abs(sa.density - sb.density)));
            }
    std::printf(
        "filtered field across cell faces: distance step %.4g m (z faces %.4g m), "
        "density step %.4g\n",
        worst_step, z_step, worst_density_step);
    // z faces: the plane decodes identically on both sides, so the field is continuous there
    // and only its change over the 2 cm remains: neighbouring decoded texels differ by at
    // most a voxel (1-Lipschitz) plus both sides' encoding errors, so its slope is at most
    // 1 + 2 x (encoding error in metres) / voxel.
    const float voxel = rig.atlas.constants().encoding.y;
    EXPECT_LE(z_step, 0.02 * (1.0 + 2.0 * encoding[0] * 2.0 * range / voxel) + 1e-4);
    // Thresholds: 2 cm of a 1-Lipschitz distance plus the seam's step (in metres: u x 2 range);
    // the density's seam step (u x WORLD_DENSITY_MAX) plus 2 cm of its largest gradient
    // (0.9 over the 6 m falloff: 0.003).
    EXPECT_LE(worst_step, 0.02 + 2.0 * encoding[0] * 2.0 * range);
    EXPECT_LE(worst_density_step, 2.0 * encoding[1] * shd::WORLD_DENSITY_MAX + 0.003);
}

}  // namespace
}  // namespace brume
