// The atmosphere on the CPU: a double-precision model of the same physics that the float LUT code
// (shaders/shared/atmosphere.h, atmosphere_lut_body.h) is tested against. The model shares
// no code with the shaders: its own geometry, its own quadratures (composite Simpson split
// at the ozone tent's kinks, many steps), no LUT except where stated, so an error in the
// shared maths cannot cancel out of a comparison.
//
// Conventions are atmosphere.h's: (r, mu, mu_s, nu), metres, 1/m, results per unit solar
// irradiance at the top of the atmosphere, Rayleigh / Mie single scattering without phase.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "atmosphere/atmosphere_params.h"
#include "brume/scene.h"
#include "shared/atmosphere.h"

namespace brume::atmosphere {

// Rayleigh and Mie parts of a single-scattering integral (phase not applied).
struct RayleighMie {
    glm::dvec3 rayleigh{0.0};
    glm::dvec3 mie{0.0};
};

class MultipleScattering;
struct MultipleScatteringOptions;

class AtmosphereModel {
public:
    // sun_angular_radius_rad: the disk whose visible fraction the sun transmittance uses.
    explicit AtmosphereModel(const AtmosphereDesc& desc, double sun_angular_radius_rad = 0.004675);

    const AtmosphereDesc& desc() const { return desc_; }
    double bottom_radius() const { return R_; }
    double top_radius() const { return Rt_; }

    // ---- Media at the altitude h (m) ----
    glm::dvec3 rayleigh_scattering(double h) const;
    glm::dvec3 mie_scattering(double h) const;
    glm::dvec3 scattering(double h) const { return rayleigh_scattering(h) + mie_scattering(h); }
    glm::dvec3 extinction(double h) const;
    double ozone_density(double h) const;

    // ---- Geometry ----
    bool ray_intersects_ground(double r, double mu) const;
    double distance_to_top(double r, double mu) const;       // exit point, r <= R_t
    double distance_to_ground(double r, double mu) const;    // where it hits, else +inf
    double distance_to_boundary(double r, double mu) const;  // ground if hit, else top
    double radius_at(double r, double mu, double t) const;
    double altitude_at(double r, double mu, double t) const { return radius_at(r, mu, t) - R_; }
    // cos of the horizon's zenith angle at r: -sqrt(1 - (R / r)^2).
    double horizon_mu(double r) const;

    // ---- Transmittance ----
    // Optical depth along (r, mu) over [0, d], composite Simpson with `steps` intervals in
    // all, split where the ray crosses the ozone tent's three kinks (its error is then
    // O(step^4) on smooth pieces: below 1e-9 relative for 4096 steps, tested).
    glm::dvec3 optical_depth(double r, double mu, double d, int steps = 4096) const;
    glm::dvec3 transmittance(double r, double mu, double d, int steps = 4096) const;
    // To the top; 0 for rays that hit the ground (the ground blocks them).
    glm::dvec3 transmittance_to_top(double r, double mu, int steps = 4096) const;
    // Exact fraction of the sun's disk above the horizon (circle segment; the horizon is
    // a straight line at the disk's scale).
    double sun_visible_fraction(double r, double mu_s) const;
    // Sun transmittance times that fraction; the visible part's transmittance is the one
    // along max(mu_s, horizon), as the float code's clamped LUT.
    glm::dvec3 transmittance_to_sun(double r, double mu_s, int steps = 512) const;

    // ---- Single scattering (phase not applied) ----
    // Along (r, mu) to the ground or the top, Simpson with `steps` intervals; the
    // transmittance along the view ray by Simpson on the same nodes (with midpoints), the
    // one to the sun by a separate integral (`sun_steps`) at every node, shadowed by the
    // planet. Observers above the top are moved to the entry point (0 if the ray misses).
    RayleighMie single_scattering(double r, double mu, double mu_s, double nu, int steps = 1024,
                                  int sun_steps = 256) const;
    // The scattering LUT's content: the mean over the sun-view azimuth (midpoint rule on
    // [0, pi]); see atmosphere_single_scattering_azimuth_mean.
    RayleighMie single_scattering_azimuth_mean(double r, double mu, double mu_s,
                                               int azimuth_steps = 16, int steps = 512,
                                               int sun_steps = 128) const;

    // ---- Multiple scattering (slow; for tests) ----
    MultipleScattering solve_multiple_scattering(const MultipleScatteringOptions& options) const;

private:
    // Ozone kinks crossed in (0, d), sorted, with 0 and d at the ends.
    std::vector<double> breakpoints(double r, double mu, double d) const;

    AtmosphereDesc desc_;
    double R_, Rt_, H_;
    double sun_radius_;
    glm::dvec3 rayleigh_, mie_s_, mie_t_, ozone_;
    double h_r_, h_m_, ozone_peak_, ozone_half_width_;
};

// The scattering orders of a model in which light paths' first event is physical (the
// sun's light scattered with the Rayleigh and HG phase functions, or reflected by the
// Lambertian ground) and every later scattering event is isotropic, Hillaire's first
// assumption for the orders >= 2. Under it, the in-scatter source of order n >= 2,
//   J_n(x) = p_u int_4pi L_{n-1}(x, w) dw,
// depends on (r, mu_s) only, and is solved order by order on a grid, brute force (no
// assumption that light is the same at neighbouring points, Hillaire's second):
//   L_n(x, w) = int T(x, y) sigma_s(y) J_n(y) dt + T(x, p) (albedo / pi) E_{n-1}(p),
//   E_n(p) = int_up L_n(p, w) cos dw (the ground's irradiance; E_0 the direct sun),
//   J_1(y) = [sigma_R p_R(nu) + sigma_M p_HG(nu)] T_sun(y) / sigma_s(y).
// With isotropic_first_event the first event is isotropic too (sigma_s p_u T_sun, what
// Hillaire's L_2nd integrates), so J_2 equals L_2nd exactly and sum_{n>=2} J_n is what
// Psi_ms approximates. The sun's transmittance comes from a double-precision table of
// optical depth to the top (Bruneton's parameterisation, 256 x 64 nodes, bilinear: below
// 1e-3 of T where T > 0.05, 1% for grazing suns; tested); everything else is integrated
// directly.
// Against a solve with 2x the grid, 2x the directions and 3x the steps (Earth defaults,
// black ground), at the ground with mu_s >= 0.5 the defaults are within 0.2% for J_2, 1.5%
// for J_3 .. J_7 and 0.4% for their sum; at mu_s = 0.1 within 3% for J_3, J_4 and 1% for
// the sum. The terminator converges slowest (J_2 at 30 km, mu_s = 0: 8%). A solve takes
// ~0.15 s on two cores.
struct MultipleScatteringOptions {
    int max_order = 6;  // J_2 .. J_max_order are solved on the grid
    bool isotropic_first_event = true;
    int altitude_count = 10;  // grid over sqrt(h / (R_t - R))
    int sun_count = 17;       // grid over mu_s in [-1, 1]
    int zenith_count = 6;     // Gauss-Legendre nodes below AND above the horizon
    int azimuth_count = 6;    // midpoint nodes over [0, pi] (mirror symmetry)
    int steps = 64;           // Simpson intervals per ray
};

class MultipleScattering {
public:
    int max_order() const { return options_.max_order; }
    const MultipleScatteringOptions& options() const { return options_; }

    // J_order(r, mu_s) for 2 <= order <= max_order + 1, evaluated at the point itself from
    // the grid of order - 1 (J_2 from the sun directly, no grid at all), with `refine`
    // times the grid's direction and step counts.
    glm::dvec3 source(int order, double r, double mu_s, int refine = 1) const;
    // The grid's J_order (bilinear), 2 <= order <= max_order.
    glm::dvec3 source_on_grid(int order, double r, double mu_s) const;
    // L_order(x, w) arriving at (r) from the direction (mu, nu) with the sun at mu_s,
    // 1 <= order <= max_order (order 1: single scattering with the first event's phase,
    // plus the sunlit ground).
    glm::dvec3 radiance(int order, double r, double mu, double mu_s, double nu) const;
    // Irradiance on a horizontal surface at r facing up (the sky's, the cloud ambient
    // LUT's content) or down, from the scattered orders 1..max_order (no direct sun), with
    // `refine` times the grid's direction and step counts.
    glm::dvec3 irradiance(double r, double mu_s, bool facing_up, int max_order,
                          int refine = 1) const;
    glm::dvec3 sky_irradiance(double r, double mu_s, int max_order, int refine = 1) const {
        return irradiance(r, mu_s, true, max_order, refine);
    }
    // What Hillaire's f_ms is: p_u int_4pi int sigma_s T dt dw, the in-scatter at r of a
    // unit isotropic source filling the atmosphere (no ground), by the same quadrature as
    // the orders. Depends on r only.
    glm::dvec3 uniform_source_transfer(double r, int refine = 1) const;
    // E_order at the ground (order 0: the direct sun on a horizontal surface).
    glm::dvec3 ground_irradiance(int order, double mu_s) const;

    // The sun's transmittance (with the visible fraction) from the optical-depth table.
    glm::dvec3 sun_transmittance(double r, double mu_s) const;

private:
    friend class AtmosphereModel;
    MultipleScattering(const AtmosphereModel& model, const MultipleScatteringOptions& options);
    void solve();

    // Per-metre in-scatter of order `order` at a point of radius r, sun mu_s, given its
    // Rayleigh and Mie scattering coefficients; nu (to the sun) matters for order 1 only.
    // Order 0 is a unit source (uniform_source_transfer), with no ground term.
    glm::dvec3 in_scatter(int order, const glm::dvec3& rayleigh, const glm::dvec3& mie, double r,
                          double mu_s, double nu) const;
    glm::dvec3 march(int order, double r, double mu, double mu_s, double nu, int steps) const;
    glm::dvec3 integrate_sphere(int order, double r, double mu_s, int zenith, int azimuth,
                                int steps) const;
    glm::dvec3 integrate_hemisphere(int order, double r, double mu_s, bool facing_up, int zenith,
                                    int azimuth, int steps) const;
    double grid_x_r(double r) const;
    // Throws brume::Error when order is outside [lo, hi].
    void check_order(int order, int lo, int hi, const char* what) const;

    AtmosphereModel model_;
    MultipleScatteringOptions options_;
    // Optical depth to the top on (x_mu, x_r) nodes i / (n - 1).
    int table_mu_ = 0, table_r_ = 0;
    std::vector<glm::dvec3> optical_depth_table_;
    // J_n on the grid, n = 2 .. max_order: [n - 2][i_r * sun_count + i_mu_s].
    std::vector<std::vector<glm::dvec3>> sources_;
    // E_n at the ground over the mu_s grid, n = 0 .. max_order - 1.
    std::vector<std::vector<glm::dvec3>> ground_;
};

}  // namespace brume::atmosphere
