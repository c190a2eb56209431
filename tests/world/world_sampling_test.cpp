// The world volume's one sampling function (shared/world_volume_body.h) on both sides: in
// GLSL through samplers (shaders/tests/world_sample_probe.comp) and in C++ over the decoded
// layers (world/world_volume_field.h), at random positions of a composited world with empty
// cells, and outside it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "reference/media.h"
#include "world_gpu_rig.h"

namespace brume {
namespace {

using namespace world;

struct ProbePush {
    shd::GpuWorldVolume world;
    glm::uvec4 probe;  // mode, count
};

class WorldSampling : public test::GpuTest {
protected:
    // Runs the probe over `positions` (mode 0: two vec4 per position; mode 1: rays).
    std::vector<glm::vec4> probe(test::WorldRig& rig, const std::vector<glm::vec4>& positions,
                                 std::uint32_t mode, std::uint32_t count) {
        gpu::Buffer in = gpu::Buffer::create(ctx(), "probe positions", positions.size() * 16,
                                             VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
        gpu::upload_buffer(ctx(), in, gpu::as_bytes_of(positions));
        gpu::Buffer out = gpu::Buffer::create(ctx(), "probe samples", std::uint64_t(count) * 32,
                                              VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
        test::submit_and_wait([&](VkCommandBuffer cmd) {
            gpu::Recorder rec(ctx(), cmd);
            auto& p = ctx().pipeline("tests/world_sample_probe");
            const ProbePush push{rig.atlas.constants(), glm::uvec4(mode, count, 0u, 0u)};
            rec.dispatch(p,
                         {{"indirection", &rig.atlas.indirection(), ctx().nearest_clamp_sampler()},
                          {"distance_layer", &rig.atlas.distance_layer()},
                          {"density_layer", &rig.atlas.density_layer()},
                          {"material_layer", &rig.atlas.material_layer()},
                          {"positions", &in},
                          {"samples", &out}},
                         push, p.groups_for({count, 1, 1}));
        });
        const auto bytes = gpu::readback_buffer(ctx(), out);
        std::vector<glm::vec4> v(std::size_t(count) * 2);
        std::memcpy(v.data(), bytes.data(), v.size() * 16);
        return v;
    }

    std::uint32_t sub_texel_bits() {
        VkPhysicalDeviceProperties props{};
        vkGetPhysicalDeviceProperties(ctx().physical_device(), &props);
        return props.limits.subTexelPrecisionBits;
    }
};

// A world with two empty cells, composited and decoded.
struct SampledWorld {
    test::WorldRig rig;
    test::CompositeScene scene;
    std::unique_ptr<WorldVolumeField> field;

    explicit SampledWorld(gpu::Context& ctx)
        : rig(ctx, test::test_world_settings()), scene(rig.atlas.settings()) {
        for (std::uint32_t empty : {5u, 17u}) scene.indirection[empty] = indirection_empty;
        rig.record(scene.update);
        field = std::make_unique<WorldVolumeField>(rig.atlas.constants(), scene.indirection,
                                                   rig.read_layers());
    }
};

TEST_F(WorldSampling, GlslAndCppSampleTheSameField) {
    SampledWorld world(ctx());
    const WorldVolumeSettings& s = world.rig.atlas.settings();
    const float range = world.rig.atlas.constants().encoding.x;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    std::vector<glm::vec4> positions;
    const glm::vec3 lo = s.origin_m, size = glm::vec3(s.cells) * s.cell_size_m;
    for (int i = 0; i < 6000; ++i) {  // inside, and a margin of 10% outside
        const glm::vec3 f(u01(rng), u01(rng), u01(rng));
        positions.push_back(glm::vec4(lo + (f * 1.2f - 0.1f) * size, 0.0f));
    }
    for (int i = 0; i < 500; ++i) {  // on the cell faces, where tiles meet
        glm::vec3 f(u01(rng), u01(rng), u01(rng));
        const int a = i % 3;
        f[a] = std::round(f[a] * float(s.cells[a])) / float(s.cells[a]);
        positions.push_back(glm::vec4(lo + f * size, 0.0f));
    }
    positions.push_back(glm::vec4(std::numeric_limits<float>::quiet_NaN(), 0, 0, 0));
    positions.push_back(glm::vec4(std::numeric_limits<float>::infinity(), 0, 0, 0));
    const auto gpu = probe(world.rig, positions, 0, std::uint32_t(positions.size()));

    // Thresholds. Both sides fetch the same decoded texels (BC1 and BC3 through Brume's 8-bit
    // decoders, BC5 at lavapipe's 8-bit interpolants: bit-exact) and differ only in the
    // filter: the sampler quantises each axis's weight to subTexelPrecisionBits (b) bits, so
    // each weight is off by at most 2^-b and the filtered value by 3 x 2^-b times the spread
    // of the 8 texels it blends (Footprint), plus its own rounding of the blend (an 8-bit
    // format's filter result is not exact: a trilinear fetch is three lerps, each rounded to
    // an 8-bit step, 0.5/255 taken three times; 1.49 steps measured over the 262,144 voxel
    // centres of tests/barrier/barrier_world_gpu_test.cpp).
    // The distance in metres is u x 2 range, the density u x WORLD_DENSITY_MAX, k is compared
    // on its log code where the density exceeds 0.01. Outside the grid and in empty cells
    // both compute the same closed form in float: 1e-4 m.
    const float quantum = 3.0f * std::ldexp(1.0f, -int(sub_texel_bits()));
    const float blend_rounding = 1.5f / 255.0f;
    double worst[4] = {0, 0, 0, 0};  // excess over the tolerance: distance, density, k, albedo
    double largest[4] = {0, 0, 0, 0};
    std::size_t filtered = 0, noise_mismatch = 0, danger_mismatch = 0, closed_form = 0;
    for (std::size_t i = 0; i < positions.size(); ++i) {
        WorldVolumeField::Footprint fp;
        const shd::WorldFogSample c = world.field->sample(glm::vec3(positions[i]), fp);
        const glm::vec4 g = gpu[2 * i], ga = gpu[2 * i + 1];
        if (!fp.filtered) {
            ++closed_form;
            EXPECT_NEAR(g.x, c.distance, 1e-4) << "position " << i;
            EXPECT_EQ(g.y, 0.0f);
            EXPECT_EQ(g.z, 0.0f);
            EXPECT_EQ(ga.w, 0.0f);  // no fog: no danger
            continue;
        }
        ++filtered;
        const glm::vec4 spread = fp.field_hi - fp.field_lo;
        const glm::vec4 mspread = fp.material_hi - fp.material_lo;
        const double e[4] = {std::abs(g.x - c.distance) / (2.0 * range),
                             std::abs(g.y - c.density) / shd::WORLD_DENSITY_MAX,
                             c.density > 0.01f && g.y > 0.01f
                                 ? std::abs(std::log((g.z / g.y) / (c.extinction / c.density))) /
                                       std::log(shd::WORLD_K_MAX / shd::WORLD_K_MIN)
                                 : 0.0,
                             std::max({std::abs(ga.x - c.albedo.x), std::abs(ga.y - c.albedo.y),
                                       std::abs(ga.z - c.albedo.z)})};
        const double tol[4] = {
            quantum * spread.x + blend_rounding, quantum * spread.y + blend_rounding,
            quantum * spread.z + blend_rounding,
            quantum * std::max({mspread.x, mspread.y, mspread.z}) + blend_rounding};
        for (int k = 0; k < 4; ++k) {
            worst[k] = std::max(worst[k], e[k] - tol[k]);
            largest[k] = std::max(largest[k], e[k]);
        }
        // The material id rounds the filtered alpha: only where it falls within the filter's
        // tolerance of a half step between two ids may the sides round differently, and
        // then the danger class only where those ids are two classes' (every fourth step).
        noise_mismatch += std::uint32_t(g.w) != c.noise_type;
        danger_mismatch += std::uint32_t(ga.w) != c.danger;
    }
    std::printf(
        "%zu filtered samples, %zu closed-form; largest differences (u): distance %.3g, "
        "density %.3g, k %.3g, albedo %.3g; noise type mismatches %zu, danger class %zu "
        "(sub-texel bits %u)\n",
        filtered, closed_form, largest[0], largest[1], largest[2], largest[3], noise_mismatch,
        danger_mismatch, sub_texel_bits());
    EXPECT_GT(filtered, 3000u);
    EXPECT_GT(closed_form, 500u);
    for (int k = 0; k < 4; ++k) EXPECT_LE(worst[k], 0.0) << "channel " << k;
    EXPECT_LE(noise_mismatch, filtered / 200);
    EXPECT_LE(danger_mismatch, noise_mismatch);  // a danger mismatch is an id mismatch
}

TEST_F(WorldSampling, EmptyCellsAndOutsideHoldNoFogAndALowerBoundDistance) {
    SampledWorld world(ctx());
    const WorldVolumeSettings& s = world.rig.atlas.settings();
    // Cell 5 is (1, 1, 0): its centre is half a cell from its faces.
    const glm::vec3 centre = s.origin_m + (glm::vec3(1, 1, 0) + 0.5f) * s.cell_size_m;
    const shd::WorldFogSample e = world.field->sample(centre);
    EXPECT_EQ(e.density, 0.0f);
    EXPECT_NEAR(e.distance, 0.5f * s.cell_size_m, 1e-3f);
    // 25 m beyond the grid's +x face: the distance to the box.
    const glm::vec3 out(s.origin_m.x + float(s.cells.x) * s.cell_size_m + 25.0f, 0.0f, 0.0f);
    const shd::WorldFogSample o = world.field->sample(out);
    EXPECT_EQ(o.density, 0.0f);
    EXPECT_NEAR(o.distance, 25.0f, 1e-3f);
    // Not a number: no fog, and no step allowed.
    const shd::WorldFogSample n =
        world.field->sample(glm::vec3(std::numeric_limits<float>::quiet_NaN()));
    EXPECT_EQ(n.density, 0.0f);
    EXPECT_EQ(n.distance, 0.0f);
}

TEST_F(WorldSampling, MarchedOpticalDepthMatchesTheReferenceMedium) {
    // The reference renderer's voxel fog medium over the decoded layers against the GPU's
    // sampler marched finely (the probe's mode 1: N midpoint samples per ray), along random
    // rays through the world (fog, empty cells, the outside).
    SampledWorld world(ctx());
    const auto field = std::shared_ptr<const WorldVolumeField>(std::move(world.field));
    const reference::VoxelFog fog = reference::VoxelFog::from_field(field, {});
    const WorldVolumeSettings& s = world.rig.atlas.settings();
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    const glm::vec3 lo = s.origin_m, size = glm::vec3(s.cells) * s.cell_size_m;
    constexpr std::uint32_t rays = 64, steps = 2048;
    std::vector<glm::vec4> ends;
    for (std::uint32_t i = 0; i < rays; ++i) {
        const glm::vec3 a = lo + (glm::vec3(u01(rng), u01(rng), u01(rng)) * 1.1f - 0.05f) * size;
        const glm::vec3 b = lo + (glm::vec3(u01(rng), u01(rng), u01(rng)) * 1.1f - 0.05f) * size;
        ends.push_back(glm::vec4(a, 0.0f));
        ends.push_back(glm::vec4(b, float(steps)));
    }
    const auto gpu = probe(world.rig, ends, 1, rays);
    const float quantum = 3.0f * std::ldexp(1.0f, -int(sub_texel_bits()));
    const double log_range = std::log(shd::WORLD_K_MAX / shd::WORLD_K_MIN);
    // The C++ midpoint sum at n steps (the GPU's sample points), with the bound of its
    // difference from the GPU's: per sample, the filter's tolerance of the sampling test
    // carried to sigma_t = density x k (d sigma <= d rho k + rho d k + d rho d k).
    auto march = [&](glm::vec3 a, glm::vec3 b, std::uint32_t n, double* filter_bound) {
        const double dt = double(glm::length(b - a)) / n;
        double tau = 0.0, bound = 0.0;
        for (std::uint32_t k = 0; k < n; ++k) {
            WorldVolumeField::Footprint fp;
            const glm::vec3 p = glm::mix(a, b, (float(k) + 0.5f) / float(n));
            const shd::WorldFogSample c = field->sample(p, fp);
            tau += double(c.extinction) * dt;
            if (!fp.filtered) continue;
            const glm::vec4 spread = fp.field_hi - fp.field_lo;
            const double drho = (quantum * spread.y + 1.0 / 255.0) * shd::WORLD_DENSITY_MAX;
            const double kk = c.density > 0.0f ? c.extinction / c.density : 0.0;
            const double dk = kk * (std::exp(log_range * (quantum * spread.z + 1.0 / 255.0)) - 1.0);
            bound += (drho * kk + c.density * dk + drho * dk) * dt;
        }
        if (filter_bound != nullptr) *filter_bound = bound;
        return tau;
    };
    double worst_ratio = 0.0, largest_tau = 0.0, worst_relative = 0.0;
    std::size_t with_fog = 0;
    for (std::uint32_t i = 0; i < rays; ++i) {
        const glm::vec3 a(ends[2 * i]), b(ends[2 * i + 1]);
        const glm::dvec3 o(a), d = glm::normalize(glm::dvec3(b) - glm::dvec3(a));
        const double len = glm::length(glm::dvec3(b) - glm::dvec3(a));
        double quad_error = 0.0, filter_bound = 0.0;
        const double ref = field->optical_depth(o, d, 0.0, len, &quad_error);
        EXPECT_NEAR(fog.optical_depth({o, d}, 0.0, len, 0), ref, 1e-12 * (1.0 + ref));
        const double m_n = march(a, b, steps, &filter_bound);
        const double m_2n = march(a, b, 2 * steps, nullptr);
        // Thresholds, summed: the filter's bound (above); the midpoint rule's error, taken as
        // twice its Richardson estimate |M_N - M_2N| (the rule is second order between the
        // lattice planes' kinks); the reference quadrature's estimate; the GPU's float sum
        // over N steps (2e-4 relative); 1e-7 for rays through no fog.
        const double bound =
            filter_bound + 2.0 * std::abs(m_n - m_2n) + quad_error + 2e-4 * ref + 1e-7;
        const double diff = std::abs(double(gpu[2 * i].x) - ref);
        worst_ratio = std::max(worst_ratio, diff / bound);
        // relative where the fog is substantial: on thin fog lavapipe's 8-bit blend of BC texels
        // rounds a density below one step (0.008) to 0 where the C++ filter keeps it
        if (ref > 0.1) worst_relative = std::max(worst_relative, diff / ref);
        largest_tau = std::max(largest_tau, ref);
        with_fog += ref > 1e-3;
        EXPECT_LE(diff, bound) << "ray " << i << ": gpu " << gpu[2 * i].x << " reference " << ref
                               << " (filter bound " << filter_bound << ", midpoint "
                               << std::abs(m_n - m_2n) << ")";
    }
    std::printf(
        "%zu of %u rays through fog (largest optical depth %.3g); worst difference / "
        "bound %.3g, largest relative difference where tau > 0.1: %.3g\n",
        with_fog, rays, largest_tau, worst_ratio, worst_relative);
    EXPECT_GT(with_fog, rays / 4);
}

}  // namespace
}  // namespace brume
