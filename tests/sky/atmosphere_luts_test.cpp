// The atmosphere's GPU tables against the CPU: the very same shared functions evaluated
// in C++ on the same inputs (the GPU's own transmittance table, read back), and the
// transmittance against the independent double-precision model. (Here rather than beside
// src/atmosphere/ so that the CPU-only tests there keep their leak checks.)
#include "atmosphere/atmosphere_luts.h"

#include <cmath>

#include <gtest/gtest.h>

#include "atmosphere/atmosphere_model.h"
#include "io/gpu_readback.h"
#include "support/gpu_fixture.h"

#include "sky/atmosphere_cpu.h"

namespace brume::atmosphere {
namespace {

class AtmosphereLutsTest : public test::GpuTest {
protected:
    void build(AtmosphereLuts& luts) {
        test::submit_and_wait([&](VkCommandBuffer cmd) {
            gpu::Recorder rec(ctx(), cmd);
            luts.record_update(rec);
        });
        ASSERT_TRUE(luts.up_to_date());
    }
};

float max_rel(glm::vec3 a, glm::vec3 b, float floor) {
    float m = 0.0f;
    for (int c = 0; c < 3; ++c)
        m = std::max(m, std::abs(a[c] - b[c]) / std::max(std::abs(b[c]), floor));
    return m;
}

// GPU and CPU run one function on one input: they differ by the float rounding of exp,
// sqrt and the fma contractions over 500 steps (measured ~1e-6): 2e-5 relative.
TEST_F(AtmosphereLutsTest, TransmittanceMatchesTheSharedCodeAndTheDoubleModel) {
    AtmosphereDesc earth;
    AtmosphereLuts luts(ctx(), earth, SunDesc{}, MoonDesc{});
    build(luts);
    const io::ImageRGBA32F gpu = io::read_image_rgba(ctx(), luts.current().transmittance);
    const AtmosphereModel model(earth);
    float worst_same = 0.0f, worst_model = 0.0f;
    for (std::uint32_t y = 0; y < gpu.height; ++y) {
        for (std::uint32_t x = 0; x < gpu.width; ++x) {
            const glm::vec2 uv((x + 0.5f) / gpu.width, (y + 0.5f) / gpu.height);
            const glm::vec3 cpu = shd::atmosphere_transmittance_texel(luts.params(), uv, 500);
            const float* g = gpu.at(x, y);
            const glm::vec3 got(g[0], g[1], g[2]);
            worst_same = std::max(worst_same, max_rel(got, cpu, 1e-6f));
            float r, mu;
            shd::atmosphere_transmittance_r_mu_from_uv(luts.params(), uv, r, mu);
            // The table's first column is the horizon itself; in double the float (r, mu)
            // may fall a rounding below it, where the model says the ground blocks the ray.
            if (model.ray_intersects_ground(r, mu)) continue;
            const glm::vec3 exact(model.transmittance_to_top(r, mu));
            // Against the double model the error is the 500-step trapezoid's and float's:
            // measured 5.6e-5 relative where the transmittance exceeds 1e-4; 2e-4 allowed.
            worst_model = std::max(worst_model, max_rel(got, exact, 1e-4f));
        }
    }
    EXPECT_LT(worst_same, 2e-5f);
    EXPECT_LT(worst_model, 2e-4f);
    std::printf("transmittance: GPU vs shared code %.2e, vs double model %.2e\n", worst_same,
                worst_model);
}

// The multiple-scattering and single-scattering tables against the shared code on the
// CPU, fed the GPU's transmittance table. They differ by float rounding and by lavapipe's
// bilinear filter, whose weights have 8 fractional bits (a weight off by up to 1/512 of the
// difference between neighbouring texels): 2e-3 relative (plus a floor for near-zero texels).
TEST_F(AtmosphereLutsTest, ScatteringTablesMatchTheSharedCode) {
    AtmosphereDesc earth;
    AtmosphereLuts luts(ctx(), earth, SunDesc{}, MoonDesc{});
    build(luts);
    LutSet& set = luts.current();
    const io::ImageRGBA32F transmittance = io::read_image_rgba(ctx(), set.transmittance);
    shd::AtmosphereCpu cpu;
    cpu.transmittance_table = &transmittance;
    const LutQuality q;

    const io::ImageRGBA32F ms = io::read_image_rgba(ctx(), set.multiple_scattering);
    float floor = 0.0f;
    for (float v : ms.pixels) floor = std::max(floor, v);
    floor *= 1e-3f;
    float worst = 0.0f;
    for (std::uint32_t y = 0; y < ms.height; ++y)
        for (std::uint32_t x = 0; x < ms.width; ++x) {
            const glm::vec2 uv((x + 0.5f) / ms.width, (y + 0.5f) / ms.height);
            const glm::vec3 want = cpu.atmosphere_multiple_scattering_texel(
                luts.params(), uv, q.multiple_scattering_zenith, q.multiple_scattering_azimuth,
                q.multiple_scattering_steps);
            const float* g = ms.at(x, y);
            worst = std::max(worst, max_rel(glm::vec3(g[0], g[1], g[2]), want, floor));
        }
    EXPECT_LT(worst, 2e-3f) << "multiple scattering";

    // The 3D tables, read slice by slice through a buffer; every 29th texel is checked
    // (the CPU evaluation of all 131072 would take a minute).
    const std::size_t n = std::size_t(shd::BR_SCATTERING_LUT_MU_S_SIZE) *
                          shd::BR_SCATTERING_LUT_MU_SIZE * shd::BR_SCATTERING_LUT_R_SIZE;
    auto decode3d = [&](gpu::Image& image) {
        return io::decode_texels(VK_FORMAT_R16G16B16A16_SFLOAT, gpu::readback_image(ctx(), image),
                                 n);
    };
    const auto rayleigh = decode3d(set.rayleigh);
    const auto mie = decode3d(set.mie);
    const auto multiple = decode3d(set.multiple);
    cpu.multiple_scattering_table = &ms;
    cpu.rayleigh_table = &rayleigh;
    cpu.mie_table = &mie;
    cpu.multiple_table = &multiple;
    cpu.table_size = glm::uvec3(shd::BR_SCATTERING_LUT_MU_S_SIZE, shd::BR_SCATTERING_LUT_MU_SIZE,
                                shd::BR_SCATTERING_LUT_R_SIZE);
    float r_floor = 0.0f, m_floor = 0.0f, o_floor = 0.0f;
    for (std::size_t i = 0; i < n * 4; ++i) {
        r_floor = std::max(r_floor, rayleigh[i]);
        m_floor = std::max(m_floor, mie[i]);
        o_floor = std::max(o_floor, multiple[i]);
    }
    r_floor *= 1e-3f;
    m_floor *= 1e-3f;
    o_floor *= 1e-3f;
    float worst_r = 0.0f, worst_m = 0.0f, worst_o = 0.0f;
    const glm::uvec3 size(shd::BR_SCATTERING_LUT_MU_S_SIZE, shd::BR_SCATTERING_LUT_MU_SIZE,
                          shd::BR_SCATTERING_LUT_R_SIZE);
    for (std::size_t i = 0; i < n; i += 29) {
        const glm::uvec3 t(i % size.x, (i / size.x) % size.y, i / (size.x * size.y));
        const glm::vec3 uvw = (glm::vec3(t) + 0.5f) / glm::vec3(size);
        glm::vec3 want_r, want_m;
        cpu.atmosphere_single_scattering_texel(luts.params(), uvw, q.single_scattering_steps,
                                               q.single_scattering_azimuths, want_r, want_m);
        // Half floats hold 11 significant bits: 2^-11 relative on top.
        const glm::vec3 got_r(rayleigh[i * 4], rayleigh[i * 4 + 1], rayleigh[i * 4 + 2]);
        const glm::vec3 got_m(mie[i * 4], mie[i * 4 + 1], mie[i * 4 + 2]);
        worst_r = std::max(worst_r, max_rel(got_r, want_r, r_floor));
        worst_m = std::max(worst_m, max_rel(got_m, want_m, m_floor));
        if (i % (29 * 7) == 0) {  // the orders >= 2 cost more: every 203rd texel
            const glm::vec3 want_o = cpu.atmosphere_multiple_scattering_ray_texel(
                luts.params(), uvw, q.single_scattering_steps, q.single_scattering_azimuths);
            const glm::vec3 got_o(multiple[i * 4], multiple[i * 4 + 1], multiple[i * 4 + 2]);
            worst_o = std::max(worst_o, max_rel(got_o, want_o, o_floor));
        }
    }
    EXPECT_LT(worst_r, 2e-3f + 4.9e-4f) << "rayleigh";
    EXPECT_LT(worst_m, 2e-3f + 4.9e-4f) << "mie";
    EXPECT_LT(worst_o, 2e-3f + 4.9e-4f) << "orders >= 2";

    // The sky irradiance integrates the three 3D tables (trilinear on both sides).
    const io::ImageRGBA32F irradiance = io::read_image_rgba(ctx(), set.sky_irradiance);
    float e_floor = 0.0f;
    for (float v : irradiance.pixels) e_floor = std::max(e_floor, v);
    e_floor *= 1e-3f;
    float worst_e = 0.0f;
    for (std::uint32_t y = 0; y < irradiance.height; ++y)
        for (std::uint32_t x = 0; x < irradiance.width; ++x) {
            const glm::vec2 uv((x + 0.5f) / irradiance.width, (y + 0.5f) / irradiance.height);
            const glm::vec3 want =
                cpu.atmosphere_sky_irradiance_texel(luts.params(), uv, q.sky_irradiance_azimuths);
            const float* g = irradiance.at(x, y);
            worst_e = std::max(worst_e, max_rel(glm::vec3(g[0], g[1], g[2]), want, e_floor));
        }
    EXPECT_LT(worst_e, 2e-3f) << "sky irradiance";
    std::printf(
        "multiple scattering %.2e, rayleigh %.2e, mie %.2e, orders 2+ %.2e, "
        "irradiance %.2e\n",
        worst, worst_r, worst_m, worst_o, worst_e);
}

// Time slicing: a few r-slices per frame builds the same tables, and the set in use does
// not change until the new one is complete.
TEST_F(AtmosphereLutsTest, TimeSlicedUpdateEqualsTheFullOne) {
    AtmosphereDesc earth;
    AtmosphereLuts full(ctx(), earth, SunDesc{}, MoonDesc{});
    build(full);
    AtmosphereLuts sliced(ctx(), earth, SunDesc{}, MoonDesc{});
    build(sliced);  // a first complete set to read from
    AtmosphereDesc hazy = earth;
    hazy.mie_scattering *= 10.0f;
    hazy.mie_extinction *= 10.0f;
    sliced.invalidate(hazy, SunDesc{}, MoonDesc{});
    const auto before = gpu::readback_image(ctx(), sliced.current().mie);
    int frames = 0;
    bool done = false;
    while (!done) {
        test::submit_and_wait([&](VkCommandBuffer cmd) {
            gpu::Recorder rec(ctx(), cmd);
            done = sliced.record_update_slice(rec, 8);
        });
        ++frames;
        if (!done) {
            EXPECT_EQ(gpu::readback_image(ctx(), sliced.current().mie), before);
        }
    }
    EXPECT_EQ(frames, 4);  // 32 r-slices, 8 per frame
    full.invalidate(hazy, SunDesc{}, MoonDesc{});
    build(full);
    EXPECT_EQ(gpu::readback_image(ctx(), sliced.current().mie),
              gpu::readback_image(ctx(), full.current().mie));
    EXPECT_NE(gpu::readback_image(ctx(), sliced.current().mie), before);
}

}  // namespace
}  // namespace brume::atmosphere

namespace brume::atmosphere {
namespace {

// The GPU's sky irradiance at the ground against the double model's sum of orders 1..6
// (brute force, no Hillaire). The difference is the approximations the tables make:
// Hillaire's infinite-order transfer (measured 8-10.5% low in blue at the ground, see
// atmosphere_model_test.cpp), the azimuth mean of the 3D tables and their interpolation.
// Measured: 9.6% at worst (in blue, as Hillaire's), for suns above 3 degrees; 12% allowed,
// the bound the model test pins Hillaire's transfer to.
class SkyIrradianceTest : public AtmosphereLutsTest {};

TEST_F(SkyIrradianceTest, MatchesTheBruteForceOrdersWithinTheApproximationsError) {
    AtmosphereDesc earth;
    AtmosphereLuts luts(ctx(), earth, SunDesc{}, MoonDesc{});
    build(luts);
    const io::ImageRGBA32F gpu = io::read_image_rgba(ctx(), luts.current().sky_irradiance);
    const AtmosphereModel model(earth);
    const MultipleScattering ms = model.solve_multiple_scattering({});
    float worst = 0.0f;
    for (std::uint32_t x = 0; x < gpu.width; x += 4) {
        const float u = (x + 0.5f) / gpu.width;
        const float mu_s = -0.2f + 1.2f * shd::atmosphere_unit_range_from_texture_coord(
                                              u, float(shd::BR_SKY_IRRADIANCE_LUT_WIDTH));
        if (mu_s < 0.05f) continue;  // twilight: tiny values, relative error meaningless
        const glm::dvec3 want = ms.sky_irradiance(earth.bottom_radius_m, mu_s, ms.max_order());
        const float* g = gpu.at(x, 0);
        for (int c = 0; c < 3; ++c) {
            const float rel = std::abs(g[c] - float(want[c])) / float(want[c]);
            worst = std::max(worst, rel);
        }
    }
    std::printf("sky irradiance at the ground vs brute-force orders: worst %.3f\n", worst);
    EXPECT_LT(worst, 0.12f);
}

}  // namespace
}  // namespace brume::atmosphere

namespace brume::atmosphere {
namespace {

// Without absorption (no ozone, Mie extinction = scattering) and over a black ground,
// every photon from the sun either reaches the ground, directly or scattered, or leaves
// through the top. At the subsolar point, per unit of solar irradiance:
//   E_direct (transmittance at the zenith) + E_sky (the sky irradiance table at the
//   ground) + E_up (the air's radiance looking down from the top, integrated over the
//   lower hemisphere with |mu|, from the GPU's 3D tables) = 1
// with every order of scattering in plane-parallel transfer; sideways transport in the
// sphere only removes light from the subsolar column (the double model's orders 1..6 sum to
// 0.998 in blue: atmosphere_model_test.cpp). The GPU's orders >= 2 are Hillaire's
// approximation, within +-10.5% of the true orders (pinned in that file), on a diffuse
// share of 24% of the light in blue: the sum must be within 0.24 x 0.085 ~ 2% of 1.
// Measured 1.0072 in blue (sky 0.1217 and up 0.1217 against the model's 0.1170 and 0.1175:
// without absorption Hillaire's transfer overshoots by 4%), 1.0026 green, 1.0010 red.
TEST_F(AtmosphereLutsTest, EnergyIsConservedWithoutAbsorption) {
    AtmosphereDesc d;
    d.ground_albedo = glm::vec3(0.0f);
    d.ozone_absorption = glm::vec3(0.0f);
    d.mie_extinction = d.mie_scattering;
    SunDesc sun;
    sun.direction = {0.0f, 1.0f, 0.0f};
    AtmosphereLuts luts(ctx(), d, sun, MoonDesc{});
    build(luts);
    LutSet& set = luts.current();
    const shd::GpuAtmosphereTables tables(ctx(), set);
    shd::AtmosphereCpu cpu;
    tables.attach(cpu);
    const shd::AtmosphereParams& atm = luts.params();
    const float R = atm.radii.x, Rt = atm.radii.y;
    const glm::vec3 direct = cpu.atmosphere_transmittance_to_top(atm, R, 1.0f);
    const glm::vec3 sky = shd::AtmosphereCpu::bilinear(
        tables.sky_irradiance, shd::atmosphere_sky_irradiance_uv(atm, R, 1.0f));
    // E_up: the sun at the zenith makes the radiance independent of the azimuth; midpoint
    // rule in mu over [-1, 0] with 256 nodes (the horizon's kink is resolved to 0.2%).
    glm::vec3 up(0.0f);
    constexpr int k_nodes = 256;
    for (int i = 0; i < k_nodes; ++i) {
        const float mu = -(float(i) + 0.5f) / float(k_nodes);
        up +=
            cpu.atmosphere_sky_radiance(atm, Rt, mu, 1.0f, mu) * (-mu) * (shd::BR_TWO_PI / k_nodes);
    }
    const glm::vec3 total = direct + sky + up;
    std::printf(
        "energy at mu_s = 1, no absorption (GPU tables): direct %.5f + sky %.5f + up %.5f = "
        "%.4f (blue); red %.4f, green %.4f\n",
        direct.b, sky.b, up.b, total.b, total.r, total.g);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(total[c], 1.0f, 0.02f) << c;
    }
}

}  // namespace
}  // namespace brume::atmosphere
