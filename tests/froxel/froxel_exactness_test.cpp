// Fog that is exact where a closed form exists, at every quality preset: the analytic
// height fog per pixel (transmittance and in-scatter) against its closed forms along each
// pixel's own ray, including the rows at the horizon and the fog beyond the froxel volume's
// 10 km (the apply pass's tail), and the light a sunlit fog box scatters, the same whatever
// the preset.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "brume/host_scene.h"
#include "context/volumetrics_state.h"
#include "demo/host_state.h"
#include "froxel/froxel_cpu.h"
#include "io/gpu_readback.h"
#include "support/gpu_fixture.h"

namespace brume {
namespace {

constexpr Quality k_presets[] = {Quality::low, Quality::medium, Quality::high, Quality::ultra};
const char* preset_name(Quality q) {
    switch (q) {
        case Quality::low:
            return "low";
        case Quality::medium:
            return "medium";
        case Quality::high:
            return "high";
        case Quality::ultra:
            return "ultra";
    }
    return "?";
}

// The height fog's closed forms in double, the definitions the froxel path implements
// (froxel.h, froxel_in_scatter_body.h): extinction a exp(-b (y - h0)), the sun through it
// over 100 km, the ambient through the phase's hemisphere shares, no shadowing geometry.
struct HeightFogTruth {
    double a, b, h0;
    glm::dvec3 albedo;
    glm::vec3 phase;  // g0, g1, w
    glm::dvec3 sky, ground;
    glm::dvec3 sun_dir, sun;

    double density(double y) const { return a * std::exp(-b * (y - h0)); }
    // Optical depth from o along the unit d over [0, len]; len may be infinite.
    double tau(const glm::dvec3& o, const glm::dvec3& d, double len) const {
        const double s0 = density(o.y), k = b * d.y;
        if (std::isinf(len)) return k > 0.0 ? s0 / k : INFINITY;
        const double x = k * len;
        return std::abs(x) < 1e-12 ? s0 * len : -s0 * std::expm1(-x) / k;
    }
    // Distance from o where the optical depth reaches u.
    double distance_at(const glm::dvec3& o, const glm::dvec3& d, double u) const {
        const double s0 = density(o.y), k = b * d.y;
        const double y = u * k / s0;
        if (std::abs(y) < 1e-12) return u / s0;
        return y >= 1.0 ? INFINITY : -std::log1p(-y) / k;
    }
    // Light scattered towards o along d from [0, len] (radiance, not pre-exposed), and the
    // transmittance: the ambient in closed form, the sun by the midpoint rule over
    // v = 1 - exp(-u) in `steps` intervals (double; its error is below 1e-6 at 4096).
    glm::dvec3 in_scatter(const glm::dvec3& o, const glm::dvec3& d, double len, double& T,
                          int steps = 4096) const {
        const double tau_end = tau(o, d, len);
        T = std::exp(-tau_end);
        const double v_max = -std::expm1(-tau_end);
        const double up = shd::froxel_upper_share(phase, float(d.y));
        const glm::dvec3 ambient = sky * up + ground * (1.0 - up);
        const double ph =
            shd::dual_hg_phase(float(glm::dot(d, sun_dir)), phase.x, phase.y, phase.z);
        double lit = 0.0;
        for (int i = 0; i < steps; ++i) {
            const double v = v_max * (double(i) + 0.5) / steps;
            const double t = std::min(distance_at(o, d, -std::log1p(-v)), len);
            double sun_T;
            if (std::isinf(t)) {
                sun_T = d.y > 0.0 ? 1.0 : 0.0;  // risen out of the fog, or sunk into it
            } else {
                const glm::dvec3 p = o + d * t;
                sun_T = std::exp(-tau(p, sun_dir, 1.0e5));
            }
            lit += sun_T;
        }
        lit *= v_max / steps;
        return albedo * (ambient * v_max + sun * (ph * lit));
    }
};

struct Rendered {
    io::ImageRGBA32F in_scatter, transmittance, depth;  // the fog layer (pre-exposed L)
    shd::FroxelConstants froxel;
    shd::SkyConstants sky;
};

Rendered render(gpu::Context& ctx, const Scene& scene, std::uint32_t frames) {
    HostScene host(ctx, scene, scene.output.width, scene.output.height);
    for (std::uint32_t f = 0; f < frames; ++f)
        test::submit_and_wait([&](VkCommandBuffer cmd) { host.record_frame(cmd, f, nullptr); });
    Rendered r;
    r.in_scatter = io::read_image_rgba(ctx, host.fog_in_scatter());
    r.transmittance = io::read_image_rgba(ctx, host.fog_transmittance());
    r.depth = io::read_image_rgba(ctx, host.depth());
    r.froxel = host.state().volumetrics->state().froxels->constants();
    r.sky = host.state().volumetrics->state().sky;
    return r;
}

HeightFogTruth truth_of(const Scene& s, const Rendered& r) {
    const HeightFogDesc& f = s.media.height_fog;
    HeightFogTruth t;
    t.a = f.density_per_m;
    t.b = f.falloff_per_m;
    t.h0 = f.base_height_m;
    t.albedo = glm::dvec3(f.albedo);
    t.phase = glm::vec3(f.phase.g0, f.phase.g1, f.phase.w);
    t.sky = glm::dvec3(glm::vec3(r.froxel.sky_luminance));
    t.ground = glm::dvec3(glm::vec3(r.froxel.ground_luminance));
    t.sun_dir = glm::dvec3(glm::vec3(r.sky.sun_direction));
    t.sun = glm::dvec3(glm::vec3(r.sky.sun_illuminance));
    return t;
}

// The pixel's ray and its length: to its surface, or open (infinite) sky.
void pixel_ray(const Rendered& r, std::uint32_t x, std::uint32_t y, glm::dvec3& o, glm::dvec3& d,
               double& len) {
    const glm::vec2 pixel(float(x) + 0.5f, float(y) + 0.5f);
    const glm::vec3 dir = shd::froxel_pixel_ray(r.froxel, pixel);
    o = glm::dvec3(glm::vec3(r.froxel.camera_position));
    d = glm::dvec3(dir);
    const float device = r.depth.at(x, y)[0];
    len = device > 0.0f ? double(r.froxel.camera_position.w) / device /
                              double(glm::dot(dir, glm::vec3(r.froxel.camera_forward)))
                        : INFINITY;
}

Scene fog_scene(Quality q) {
    Scene s;
    s.source = "<height fog>";
    s.camera.fov_y_deg = 30.0f;
    s.camera.exposure_ev100 = 9.0f;
    s.sun.illuminance_lux = 0.0f;
    s.sky_luminance = glm::vec3(0.0f);
    s.ground_luminance = glm::vec3(0.0f);
    s.geometry.terrain.enabled = false;
    s.media.height_fog.enabled = true;
    s.quality = q;
    s.output = {192, 108, 1};
    return s;
}

// Dense ground fog (scale height 20 m), a wall 40 m away in the lower half of the view, the
// sky above from its top edge (the horizon) up: the transmittance changes fastest across
// the froxel columns there. The fog beyond 10 km is nothing here (it has thinned by e^-8
// at the height a ray 1 degree up has reached).
Scene ground_fog(Quality q) {
    Scene s = fog_scene(q);
    s.camera.position = {0.0f, 2.0f, 0.0f};
    s.camera.target = {0.0f, 2.5f, -10.0f};
    s.media.height_fog.density_per_m = 0.02f;
    s.media.height_fog.falloff_per_m = 0.05f;
    s.media.height_fog.albedo = glm::vec3(0.0f);
    SdfPrimitive wall;
    wall.center = {0.0f, 0.0f, -40.0f};
    wall.half_extents = {100.0f, 4.0f, 1.0f};
    wall.radius_m = 0.0f;
    wall.albedo = glm::vec3(0.0f);
    s.geometry.primitives = {wall};
    return s;
}

// A haze of 500 m scale height and 5 km visibility at the ground, lit by a sun behind the
// camera and the ambient; a ridge 2 km away on the left, the sky down to the horizon and
// below it on the right. Near the horizon most of the haze's light and optical depth lie
// beyond the volume's 10 km: the tail's case.
Scene haze(Quality q) {
    Scene s = fog_scene(q);
    s.camera.position = {0.0f, 2.0f, 0.0f};
    s.camera.target = {0.0f, 2.0f + 10.0f * std::tan(glm::radians(4.0f)), -10.0f};
    s.camera.exposure_ev100 = 12.0f;
    s.sun.direction = glm::normalize(glm::vec3(0.3f, 0.5f, 0.8f));
    s.sun.illuminance_lux = 60000.0f;
    s.sky_luminance = glm::vec3(3000.0f, 4000.0f, 6000.0f);
    s.ground_luminance = glm::vec3(800.0f);
    s.media.height_fog.density_per_m = 2e-4f;
    s.media.height_fog.falloff_per_m = 2e-3f;
    s.media.height_fog.albedo = glm::vec3(0.9f);
    s.media.height_fog.phase = {0.6f, -0.2f, 0.3f};
    SdfPrimitive ridge;
    ridge.center = {-1500.0f, 0.0f, -2000.0f};
    ridge.half_extents = {1500.0f, 60.0f, 10.0f};
    ridge.radius_m = 0.0f;
    ridge.albedo = glm::vec3(0.0f);
    s.geometry.primitives = {ridge};
    return s;
}

struct Errors {
    double mean = 0.0, horizon = 0.0, worst = 0.0;
    std::size_t n = 0, horizon_n = 0;
    void add(double e, bool at_horizon) {
        mean += e;
        ++n;
        worst = std::max(worst, e);
        if (at_horizon) {
            horizon += e;
            ++horizon_n;
        }
    }
    void finish() {
        mean /= double(std::max<std::size_t>(n, 1));
        horizon /= double(std::max<std::size_t>(horizon_n, 1));
    }
};

// Rows within 3 degrees of the horizon.
bool at_horizon(const glm::dvec3& d) {
    return std::abs(d.y) < std::sin(glm::radians(3.0));
}

class FroxelExactness : public test::GpuTest {};

// The transmittance of the fog layer per pixel against the closed form along the pixel's
// ray to its surface or, for the sky, as far as the fog reaches (the volume and its tail).
// Relative error |T - T_exact| / max(T_exact, 0.01): below 1% the fog hides what lies
// behind, and the layer's half floats (2^-11 relative) are no longer the limit. What is
// left is what the froxels' columns hold of the other media (none here) and half-float
// roundings of T and of the columns' own share (A): measured mean 1.6e-4 to 3.6e-4 at every
// preset (2e-4 within 3 degrees of the horizon, 2.3e-3 the worst pixel), where the
// columns' filter alone left ~1e-2; the 1% is the bound.
TEST_F(FroxelExactness, HeightFogTransmittanceIsExactPerPixelAtEveryPreset) {
    for (Scene (*make)(Quality) : {ground_fog, haze}) {
        for (Quality q : k_presets) {
            const Scene s = make(q);
            const Rendered r = render(ctx(), s, 4);
            const HeightFogTruth truth = truth_of(s, r);
            Errors e;
            for (std::uint32_t y = 0; y < s.output.height; ++y)
                for (std::uint32_t x = 0; x < s.output.width; ++x) {
                    glm::dvec3 o, d;
                    double len;
                    pixel_ray(r, x, y, o, d, len);
                    const double want = std::exp(-truth.tau(o, d, len));
                    const double got = r.transmittance.at(x, y)[1];
                    e.add(std::abs(got - want) / std::max(want, 0.01), at_horizon(d));
                }
            e.finish();
            std::printf(
                "%s, %s: transmittance relative error mean %.2e, within 3 deg of the horizon "
                "%.2e (%zu px), worst %.2e\n",
                s.media.height_fog.falloff_per_m > 0.01f ? "ground fog" : "haze", preset_name(q),
                e.mean, e.horizon, e.horizon_n, e.worst);
            EXPECT_GT(e.horizon_n, e.n / 10);
            EXPECT_LT(e.mean, 0.01) << preset_name(q);
            EXPECT_LT(e.horizon, 0.01) << preset_name(q);
        }
    }
}

// The haze's light per pixel against the closed forms' quadrature (HeightFogTruth): the
// sun through the dual-lobe phase and the fog towards it, the ambient by the phase's
// hemisphere shares, along the pixel's own ray, beyond 10 km included. Relative error
// |L - L_exact| / max(L_exact, 0.01 mean L_exact) (light below 1% of the image's mean is
// not seen against it). What differs: the froxels' in-scatter at their centres, their
// columns' filter, corrected per pixel by the ratio of 1 - T (exact where the in-scatter
// over extinction is constant along the ray; the sun's share varies with height through
// the fog towards it), and the tail's 8-node quadrature (1e-3 at worst,
// TheTailQuadratureIsExact). Measured mean 0.53% / 0.46% / 0.37% / 0.36% (low to ultra),
// 0.87% at worst within 3 degrees of the horizon; the 3% is the bound. The share of
// the horizon sky's light that lies beyond the volume, measured 11.7%, is what the layer
// missed without the tail: four times that bound.
TEST_F(FroxelExactness, HeightFogInScatterMatchesTheClosedFormsAtEveryPreset) {
    for (Quality q : k_presets) {
        const Scene s = haze(q);
        const Rendered r = render(ctx(), s, 8);
        const HeightFogTruth truth = truth_of(s, r);
        const float pre = r.froxel.exposure.x;
        std::vector<double> want(std::size_t(s.output.width) * s.output.height);
        std::vector<double> beyond(want.size());
        double mean_want = 0.0;
        for (std::uint32_t y = 0; y < s.output.height; ++y)
            for (std::uint32_t x = 0; x < s.output.width; ++x) {
                glm::dvec3 o, d;
                double len, T;
                pixel_ray(r, x, y, o, d, len);
                const std::size_t i = std::size_t(y) * s.output.width + x;
                want[i] = truth.in_scatter(o, d, len, T, 1024).g;
                // What lies beyond the volume's far end, seen through the fog in front.
                const double far = double(r.froxel.depth.f) /
                                   glm::dot(d, glm::dvec3(glm::vec3(r.froxel.camera_forward)));
                if (len > far) {
                    double T_front;
                    const double front = truth.in_scatter(o, d, far, T_front, 1024).g;
                    beyond[i] = (want[i] - front) / std::max(want[i], 1e-30);
                }
                mean_want += want[i];
            }
        mean_want /= double(want.size());
        Errors e;
        double share = 0.0;
        std::size_t share_n = 0;
        for (std::uint32_t y = 0; y < s.output.height; ++y)
            for (std::uint32_t x = 0; x < s.output.width; ++x) {
                glm::dvec3 o, d;
                double len;
                pixel_ray(r, x, y, o, d, len);
                const std::size_t i = std::size_t(y) * s.output.width + x;
                const double got = r.in_scatter.at(x, y)[1] / pre;
                const bool horizon = at_horizon(d);
                e.add(std::abs(got - want[i]) / std::max(want[i], 0.01 * mean_want), horizon);
                if (horizon && std::isinf(len)) {
                    share += beyond[i];
                    ++share_n;
                }
            }
        e.finish();
        share /= double(std::max<std::size_t>(share_n, 1));
        std::printf(
            "haze, %s: in-scatter relative error mean %.2e, within 3 deg of the horizon %.2e "
            "(%zu px), worst %.2e; beyond 10 km: %.1f%% of the horizon sky's light\n",
            preset_name(q), e.mean, e.horizon, e.horizon_n, e.worst, 100.0 * share);
        EXPECT_GT(share, 0.06) << "the scene should hold its light beyond the volume";
        EXPECT_LT(e.mean, 0.03) << preset_name(q);
        EXPECT_LT(e.horizon, 0.03) << preset_name(q);
    }
}

// The tail's 8-node Gauss-Legendre quadrature (froxel_height_fog_tail, run on the CPU) against
// the closed forms' fine quadrature, from the volume's far end along rays from 20 degrees
// below to 30 above the horizon, open or ending 1 to 50 km further, for fogs of 20 m to 2 km
// scale height. The integrand (the sun's transmittance through the fog at each optical
// depth) is smooth in v = 1 - exp(-u); it changes most along rays that climb out of a thick
// fog of 2 km scale height, where the 8 nodes leave their worst error: measured 1.1e-3 of
// the tail's light (8 degrees up; 2e-5 for the haze and the ground fog), 8e-8 of its
// transmittance (closed form, float); 2e-3 and 1e-6 allowed.
TEST_F(FroxelExactness, TheTailQuadratureIsExact) {
    const Scene s = haze(Quality::low);
    const Rendered r = render(ctx(), s, 1);
    shd::FroxelCpu cpu;
    cpu.froxel = r.froxel;
    cpu.sky = r.sky;
    ASSERT_LT(cpu.sky.cascade_far.x, 10000.0f) << "the tail lies beyond the cascades";
    struct FogParams {
        float a, b;
    };
    double worst_L = 0.0, worst_T = 0.0;
    int n = 0;
    for (FogParams fog :
         {FogParams{2e-4f, 2e-3f}, FogParams{1e-3f, 5e-4f}, FogParams{0.02f, 0.05f}}) {
        cpu.froxel.height_fog = glm::vec4(fog.a, fog.b, 0.0f, 1.0f);
        HeightFogTruth truth = truth_of(s, r);
        truth.a = fog.a;
        truth.b = fog.b;
        for (float elevation = -20.0f; elevation <= 30.0f; elevation += 0.5f)
            for (float len : {1e3f, 5e4f, INFINITY}) {
                const float e = glm::radians(elevation);
                const glm::vec3 d(std::sin(0.3f) * std::cos(e), std::sin(e),
                                  -std::cos(0.3f) * std::cos(e));
                const glm::vec3 p = glm::vec3(0.0f, 2.0f, 0.0f) + d * 1.0e4f;
                float T_tail;
                const glm::vec3 L =
                    cpu.froxel_height_fog_tail(p, d, std::isinf(len) ? 3.0e38f : len, T_tail);
                double T_want;
                const glm::dvec3 want =
                    truth.in_scatter(glm::dvec3(p), glm::dvec3(d), double(len), T_want, 20000) *
                    double(cpu.froxel.exposure.x);
                if (want.g > 1e-12 * double(cpu.froxel.exposure.x)) {
                    worst_L = std::max(worst_L, std::abs(L.g - want.g) / want.g);
                    ++n;
                }
                worst_T = std::max(worst_T, std::abs(T_tail - T_want));
            }
    }
    std::printf("tail quadrature: worst relative error of the light %.2e (%d rays), of T %.2e\n",
                worst_L, n, worst_T);
    EXPECT_GT(n, 300);
    EXPECT_LT(worst_L, 2e-3);
    EXPECT_LT(worst_T, 1e-6);
}

// A sunlit box of fog in front of a black wall, lit by the sun and the ambient: the light it
// adds at each preset against the same media ray marched per pixel in 512 steps (the
// brute-force march: the same light model, no grid, the same converged shadow volume), after
// 24 frames of a static camera. The presets change only the grid (16 to 6 pixel tiles, 48 to
// 96 slices) and the shadow sweep's samples, which must not change the light: what remains
// is the mean extinction of the froxels the box's sides cut (exp of a mean over the column
// against the mean of exps: Jensen, largest at low, the tiles largest there) and the
// jitter's finite history. Measured 1.006 / 1.000 / 0.994 / 0.995 of the march (before the
// phase followed the history and the media were averaged over the froxels' depth: 1.30 /
// 1.15 / 1.09 / 1.10, without the box's own shadow); within 3% of the march each, and the
// presets within the 5% of each other.
TEST_F(FroxelExactness, ASunlitBoxScattersTheSameLightAtEveryPreset) {
    Scene s;
    s.source = "<sunlit box>";
    s.camera.position = {0.0f, 2.0f, 8.0f};
    s.camera.target = {0.0f, 2.0f, -10.0f};
    s.camera.fov_y_deg = 30.0f;
    s.camera.exposure_ev100 = 12.0f;
    s.sun.direction = glm::normalize(glm::vec3(0.4f, 0.7f, 0.3f));
    s.sun.illuminance_lux = 50000.0f;
    s.sky_luminance = glm::vec3(20.0f);
    s.ground_luminance = glm::vec3(5.0f);
    s.geometry.terrain.enabled = false;
    SdfPrimitive back;
    back.center = {0.0f, 0.0f, -30.0f};
    back.half_extents = {40.0f, 40.0f, 1.0f};
    back.radius_m = 0.0f;
    back.albedo = glm::vec3(0.0f);
    s.geometry.primitives = {back};
    MediumVolume box;
    box.center = {0.0f, 2.0f, -6.0f};
    box.half_extents = {3.0f, 2.0f, 3.0f};
    box.sigma_s = glm::vec3(0.08f);
    box.sigma_a = glm::vec3(0.02f);
    box.phase = {0.3f, 0.0f, 0.0f};
    s.media.volumes = {box};
    s.output = {192, 108, 1};
    auto total = [&](Quality q, std::uint32_t brute_force_steps) {
        s.quality = q;
        HostScene host(ctx(), s, s.output.width, s.output.height);
        if (brute_force_steps) host.set_fog_brute_force(brute_force_steps);
        for (std::uint32_t f = 0; f < 24u; ++f)
            test::submit_and_wait([&](VkCommandBuffer cmd) { host.record_frame(cmd, f, nullptr); });
        const io::ImageRGBA32F image = test::read_radiance(host);
        double sum = 0.0;
        for (std::size_t i = 0; i < image.pixel_count(); ++i) sum += image.pixels[i * 4 + 1];
        return sum;
    };
    const double march = total(Quality::high, 512);
    double lo = 1e30, hi = 0.0;
    for (Quality q : k_presets) {
        const double ratio = total(q, 0) / march;
        std::printf("sunlit box, %s: light %.4f of the per-pixel march\n", preset_name(q), ratio);
        EXPECT_NEAR(ratio, 1.0, 0.03) << preset_name(q);
        lo = std::min(lo, ratio);
        hi = std::max(hi, ratio);
    }
    std::printf("sunlit box: presets within %.2f%% of each other\n", 100.0 * (hi / lo - 1.0));
    EXPECT_LT(hi / lo, 1.05);
}

}  // namespace
}  // namespace brume
