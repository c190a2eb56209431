#include "atmosphere/atmosphere_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <string>

#include <tbb/parallel_for.h>

#include "brume/error.h"

namespace brume::atmosphere {
namespace {

using glm::dvec3;
constexpr double k_pi = std::numbers::pi;
constexpr double k_inv_four_pi = 1.0 / (4.0 * k_pi);

int even_at_least(int n, int minimum) {
    n = std::max(n, minimum);
    return n + (n & 1);
}

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on the Legendre recurrence; exact
// for polynomials of degree 2n - 1).
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
    x.assign(n, 0.0);
    w.assign(n, 0.0);
    for (int i = 0; i < n; ++i) {
        double z = std::cos(k_pi * (i + 0.75) / (n + 0.5));
        double dp = 1.0;
        for (int iter = 0; iter < 100; ++iter) {
            double p0 = 1.0, p1 = 0.0;
            for (int k = 1; k <= n; ++k) {
                double p2 = p1;
                p1 = p0;
                p0 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p2) / k;
            }
            dp = n * (z * p0 - p1) / (z * z - 1.0);
            double dz = p0 / dp;
            z -= dz;
            if (std::abs(dz) < 1e-15) break;
        }
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
}

double rayleigh_phase(double nu) {
    return 3.0 / (16.0 * k_pi) * (1.0 + nu * nu);
}

double hg_phase(double nu, double g) {
    double denom = 1.0 + g * g - 2.0 * g * nu;
    return k_inv_four_pi * (1.0 - g * g) / (denom * std::sqrt(denom));
}

}  // namespace

// ---- AtmosphereModel ------------------------------------------------------------------

AtmosphereModel::AtmosphereModel(const AtmosphereDesc& desc, double sun_angular_radius_rad)
    : desc_(desc),
      R_(desc.bottom_radius_m),
      Rt_(desc.top_radius_m),
      H_(std::sqrt((desc.top_radius_m - desc.bottom_radius_m) *
                   (desc.top_radius_m + desc.bottom_radius_m))),
      sun_radius_(sun_angular_radius_rad),
      rayleigh_(desc.rayleigh_scattering),
      mie_s_(desc.mie_scattering),
      mie_t_(desc.mie_extinction),
      ozone_(desc.ozone_absorption),
      h_r_(desc.rayleigh_scale_height_m),
      h_m_(desc.mie_scale_height_m),
      ozone_peak_(desc.ozone_peak_altitude_m),
      ozone_half_width_(desc.ozone_half_width_m) {}

dvec3 AtmosphereModel::rayleigh_scattering(double h) const {
    return rayleigh_ * std::exp(-h / h_r_);
}
dvec3 AtmosphereModel::mie_scattering(double h) const {
    return mie_s_ * std::exp(-h / h_m_);
}
double AtmosphereModel::ozone_density(double h) const {
    if (!(ozone_half_width_ > 0.0)) return 0.0;
    return std::max(0.0, 1.0 - std::abs(h - ozone_peak_) / ozone_half_width_);
}
dvec3 AtmosphereModel::extinction(double h) const {
    return rayleigh_ * std::exp(-h / h_r_) + mie_t_ * std::exp(-h / h_m_) +
           ozone_ * ozone_density(h);
}

bool AtmosphereModel::ray_intersects_ground(double r, double mu) const {
    return mu < 0.0 && (r * mu) * (r * mu) - (r - R_) * (r + R_) >= 0.0;
}

double AtmosphereModel::distance_to_top(double r, double mu) const {
    double disc = (r * mu) * (r * mu) + (Rt_ - r) * (Rt_ + r);
    double s = std::sqrt(std::max(disc, 0.0));
    double d = mu > 0.0 ? (Rt_ - r) * (Rt_ + r) / (r * mu + s) : s - r * mu;
    return std::max(d, 0.0);
}

double AtmosphereModel::distance_to_ground(double r, double mu) const {
    if (!ray_intersects_ground(r, mu)) return std::numeric_limits<double>::infinity();
    double disc = (r * mu) * (r * mu) - (r - R_) * (r + R_);
    double den = std::sqrt(std::max(disc, 0.0)) - r * mu;
    return den > 0.0 ? std::max((r - R_) * (r + R_), 0.0) / den : 0.0;
}

double AtmosphereModel::distance_to_boundary(double r, double mu) const {
    return ray_intersects_ground(r, mu) ? distance_to_ground(r, mu) : distance_to_top(r, mu);
}

double AtmosphereModel::radius_at(double r, double mu, double t) const {
    return std::sqrt(std::max(t * (t + 2.0 * r * mu) + r * r, 0.0));
}

double AtmosphereModel::horizon_mu(double r) const {
    return -std::sqrt(std::max((r - R_) * (r + R_), 0.0)) / r;
}

std::vector<double> AtmosphereModel::breakpoints(double r, double mu, double d) const {
    std::vector<double> t{0.0, d};
    if (ozone_half_width_ > 0.0) {
        for (double hk :
             {ozone_peak_ - ozone_half_width_, ozone_peak_, ozone_peak_ + ozone_half_width_}) {
            double rk = R_ + hk;
            double disc = (r * mu) * (r * mu) - (r - rk) * (r + rk);
            if (!(disc > 0.0)) continue;
            double s = std::sqrt(disc);
            for (double root : {-r * mu - s, -r * mu + s})
                if (root > 0.0 && root < d) t.push_back(root);
        }
    }
    std::sort(t.begin(), t.end());
    return t;
}

dvec3 AtmosphereModel::optical_depth(double r, double mu, double d, int steps) const {
    if (!(d > 0.0)) return dvec3(0.0);
    const std::vector<double> t = breakpoints(r, mu, d);
    dvec3 tau(0.0);
    for (std::size_t k = 0; k + 1 < t.size(); ++k) {
        const double a = t[k], b = t[k + 1];
        if (!(b > a)) continue;
        const int n = even_at_least(int(std::lround(steps * (b - a) / d)), 8);
        const double dt = (b - a) / n;
        dvec3 sum = extinction(altitude_at(r, mu, a)) + extinction(altitude_at(r, mu, b));
        for (int i = 1; i < n; ++i)
            sum += extinction(altitude_at(r, mu, a + i * dt)) * ((i & 1) ? 4.0 : 2.0);
        tau += sum * (dt / 3.0);
    }
    return tau;
}

dvec3 AtmosphereModel::transmittance(double r, double mu, double d, int steps) const {
    return glm::exp(-optical_depth(r, mu, d, steps));
}

dvec3 AtmosphereModel::transmittance_to_top(double r, double mu, int steps) const {
    if (ray_intersects_ground(r, mu)) return dvec3(0.0);
    return transmittance(r, mu, distance_to_top(r, mu), steps);
}

double AtmosphereModel::sun_visible_fraction(double r, double mu_s) const {
    const double elevation =
        std::acos(std::clamp(horizon_mu(r), -1.0, 1.0)) - std::acos(std::clamp(mu_s, -1.0, 1.0));
    if (!(sun_radius_ > 0.0)) return elevation >= 0.0 ? 1.0 : 0.0;
    const double x = elevation / sun_radius_;  // disk centre above the horizon, in radii
    if (x >= 1.0) return 1.0;
    if (x <= -1.0) return 0.0;
    // The part of the unit disk above a line x below its centre: 1 - cap / pi.
    return 1.0 - (std::acos(x) - x * std::sqrt(1.0 - x * x)) / k_pi;
}

dvec3 AtmosphereModel::transmittance_to_sun(double r, double mu_s, int steps) const {
    const double f = sun_visible_fraction(r, mu_s);
    if (!(f > 0.0)) return dvec3(0.0);
    const double mu = std::max(mu_s, horizon_mu(r));
    return glm::exp(-optical_depth(r, mu, distance_to_top(r, mu), steps)) * f;
}

RayleighMie AtmosphereModel::single_scattering(double r, double mu, double mu_s, double nu,
                                               int steps, int sun_steps) const {
    RayleighMie out;
    if (r > Rt_) {
        const double disc = (r * mu) * (r * mu) - (r - Rt_) * (r + Rt_);
        if (mu >= 0.0 || disc < 0.0) return out;
        const double d = (r - Rt_) * (r + Rt_) / (std::sqrt(disc) - r * mu);
        mu = std::clamp((r * mu + d) / Rt_, -1.0, 1.0);
        mu_s = std::clamp((r * mu_s + d * nu) / Rt_, -1.0, 1.0);
        r = Rt_;
    }
    const double t_end = distance_to_boundary(r, mu);
    if (!(t_end > 0.0)) return out;
    const int n = even_at_least(steps, 2);
    const double dt = t_end / n;
    dvec3 tau(0.0);
    dvec3 ext_prev = extinction(altitude_at(r, mu, 0.0));
    for (int i = 0; i <= n; ++i) {
        const double t = i * dt;
        const double h = altitude_at(r, mu, t);
        if (i > 0) {
            const dvec3 ext = extinction(h);
            // Simpson on [t - dt, t] with its midpoint: the view transmittance to O(dt^4).
            tau +=
                (ext_prev + 4.0 * extinction(altitude_at(r, mu, t - 0.5 * dt)) + ext) * (dt / 6.0);
            ext_prev = ext;
        }
        const double r_t = radius_at(r, mu, t);
        const double mu_s_t = std::clamp((r * mu_s + t * nu) / r_t, -1.0, 1.0);
        const dvec3 trans = glm::exp(-tau) * transmittance_to_sun(r_t, mu_s_t, sun_steps);
        const double w = (i == 0 || i == n) ? 1.0 : ((i & 1) ? 4.0 : 2.0);
        out.rayleigh += trans * (w * std::exp(-h / h_r_));
        out.mie += trans * (w * std::exp(-h / h_m_));
    }
    out.rayleigh *= rayleigh_ * (dt / 3.0);
    out.mie *= mie_s_ * (dt / 3.0);
    return out;
}

RayleighMie AtmosphereModel::single_scattering_azimuth_mean(double r, double mu, double mu_s,
                                                            int azimuth_steps, int steps,
                                                            int sun_steps) const {
    RayleighMie out;
    const double s = std::sqrt(std::max(0.0, (1.0 - mu * mu) * (1.0 - mu_s * mu_s)));
    for (int k = 0; k < azimuth_steps; ++k) {
        const double phi = k_pi * (k + 0.5) / azimuth_steps;
        const double nu = std::clamp(mu * mu_s + std::cos(phi) * s, -1.0, 1.0);
        const RayleighMie one = single_scattering(r, mu, mu_s, nu, steps, sun_steps);
        out.rayleigh += one.rayleigh;
        out.mie += one.mie;
    }
    out.rayleigh /= double(azimuth_steps);
    out.mie /= double(azimuth_steps);
    return out;
}

MultipleScattering AtmosphereModel::solve_multiple_scattering(
    const MultipleScatteringOptions& options) const {
    MultipleScattering ms(*this, options);
    ms.solve();
    return ms;
}

// ---- MultipleScattering ----------------------------------------------------------------

namespace {
constexpr int k_table_mu = 256;
constexpr int k_table_r = 64;
constexpr int k_table_steps = 256;
}  // namespace

MultipleScattering::MultipleScattering(const AtmosphereModel& model,
                                       const MultipleScatteringOptions& options)
    : model_(model), options_(options) {
    options_.max_order = std::max(options_.max_order, 1);
}

double MultipleScattering::grid_x_r(double r) const {
    const double R = model_.bottom_radius(), Rt = model_.top_radius();
    return std::sqrt(std::clamp((r - R) / (Rt - R), 0.0, 1.0));
}

dvec3 MultipleScattering::sun_transmittance(double r, double mu_s) const {
    const double f = model_.sun_visible_fraction(r, mu_s);
    if (!(f > 0.0)) return dvec3(0.0);
    const double R = model_.bottom_radius(), Rt = model_.top_radius();
    const double H = std::sqrt((Rt - R) * (Rt + R));
    const double mu = std::max(mu_s, model_.horizon_mu(r));
    const double rho = std::sqrt(std::max((r - R) * (r + R), 0.0));
    const double d = model_.distance_to_top(r, mu);
    const double d_min = Rt - r, d_max = rho + H;
    const double x_mu = d_max > d_min ? std::clamp((d - d_min) / (d_max - d_min), 0.0, 1.0) : 0.0;
    const double x_r = std::clamp(rho / H, 0.0, 1.0);
    const double fx = x_mu * (table_mu_ - 1), fy = x_r * (table_r_ - 1);
    const int ix = std::min(int(fx), table_mu_ - 2), iy = std::min(int(fy), table_r_ - 2);
    const double ax = fx - ix, ay = fy - iy;
    auto at = [&](int x, int y) { return optical_depth_table_[std::size_t(y) * table_mu_ + x]; };
    const dvec3 tau = (at(ix, iy) * (1.0 - ax) + at(ix + 1, iy) * ax) * (1.0 - ay) +
                      (at(ix, iy + 1) * (1.0 - ax) + at(ix + 1, iy + 1) * ax) * ay;
    return glm::exp(-tau) * f;
}

dvec3 MultipleScattering::source_on_grid(int order, double r, double mu_s) const {
    check_order(order, 2, options_.max_order, "source_on_grid");
    const std::vector<dvec3>& grid = sources_[std::size_t(order - 2)];
    const int nr = options_.altitude_count, ns = options_.sun_count;
    const double fy = grid_x_r(r) * (nr - 1);
    const double fx = (std::clamp(mu_s, -1.0, 1.0) + 1.0) * 0.5 * (ns - 1);
    const int iy = std::min(int(fy), nr - 2), ix = std::min(int(fx), ns - 2);
    const double ay = fy - iy, ax = fx - ix;
    auto at = [&](int x, int y) { return grid[std::size_t(y) * ns + x]; };
    return (at(ix, iy) * (1.0 - ax) + at(ix + 1, iy) * ax) * (1.0 - ay) +
           (at(ix, iy + 1) * (1.0 - ax) + at(ix + 1, iy + 1) * ax) * ay;
}

dvec3 MultipleScattering::ground_irradiance(int order, double mu_s) const {
    if (order == 0) return sun_transmittance(model_.bottom_radius(), mu_s) * std::max(mu_s, 0.0);
    const std::vector<dvec3>& e = ground_[std::size_t(order)];
    const int ns = options_.sun_count;
    const double fx = (std::clamp(mu_s, -1.0, 1.0) + 1.0) * 0.5 * (ns - 1);
    const int ix = std::min(int(fx), ns - 2);
    const double ax = fx - ix;
    return e[ix] * (1.0 - ax) + e[ix + 1] * ax;
}

dvec3 MultipleScattering::in_scatter(int order, const dvec3& rayleigh, const dvec3& mie, double r,
                                     double mu_s, double nu) const {
    if (order == 0) return rayleigh + mie;
    if (order == 1) {
        const dvec3 sun = sun_transmittance(r, mu_s);
        if (options_.isotropic_first_event) return (rayleigh + mie) * sun * k_inv_four_pi;
        return (rayleigh * rayleigh_phase(nu) + mie * hg_phase(nu, model_.desc().mie_g)) * sun;
    }
    return (rayleigh + mie) * source_on_grid(order, r, mu_s);
}

dvec3 MultipleScattering::march(int order, double r, double mu, double mu_s, double nu,
                                int steps) const {
    const double R = model_.bottom_radius();
    const bool ground = model_.ray_intersects_ground(r, mu);
    const double t_end = model_.distance_to_boundary(r, mu);
    const int n = even_at_least(steps, 2);
    const double dt = t_end / n;
    const AtmosphereDesc& desc = model_.desc();
    const dvec3 sigma_r(desc.rayleigh_scattering), sigma_ms(desc.mie_scattering),
        sigma_mt(desc.mie_extinction), sigma_o(desc.ozone_absorption);
    dvec3 tau(0.0), sum(0.0);
    dvec3 ext_prev(0.0);
    for (int i = 0; i <= n && t_end > 0.0; ++i) {
        const double t = i * dt;
        const double r_t = model_.radius_at(r, mu, t);
        const double h = r_t - R;
        const double rho_r = std::exp(-h / desc.rayleigh_scale_height_m);
        const double rho_m = std::exp(-h / desc.mie_scale_height_m);
        const dvec3 ext = sigma_r * rho_r + sigma_mt * rho_m + sigma_o * model_.ozone_density(h);
        // Trapezoid for the optical depth: its (dt / H)^2 / 12 relative error is ~2% of the
        // Mie depth (5e-3) on the steepest rays, 1e-4 of T; Simpson for the in-scatter.
        if (i > 0) tau += (ext_prev + ext) * (0.5 * dt);
        ext_prev = ext;
        const double mu_s_t = std::clamp((r * mu_s + t * nu) / r_t, -1.0, 1.0);
        const double w = (i == 0 || i == n) ? 1.0 : ((i & 1) ? 4.0 : 2.0);
        sum += glm::exp(-tau) *
               in_scatter(order, sigma_r * rho_r, sigma_ms * rho_m, r_t, mu_s_t, nu) * w;
    }
    dvec3 L = sum * (dt / 3.0);
    if (ground && order > 0) {
        const double mu_s_p = std::clamp((r * mu_s + t_end * nu) / R, -1.0, 1.0);
        L += glm::exp(-tau) * dvec3(model_.desc().ground_albedo) / k_pi *
             ground_irradiance(order - 1, mu_s_p);
    }
    return L;
}

dvec3 MultipleScattering::integrate_sphere(int order, double r, double mu_s, int zenith,
                                           int azimuth, int steps) const {
    std::vector<double> x, w;
    gauss_legendre(zenith, x, w);
    const double mu_h = model_.horizon_mu(r);
    const double sin_s = std::sqrt(std::max(0.0, 1.0 - mu_s * mu_s));
    const double dphi = k_pi / azimuth;
    dvec3 sum(0.0);
    // Below and above the horizon separately: the radiance jumps there.
    for (int part = 0; part < 2; ++part) {
        const double a = part == 0 ? -1.0 : mu_h, b = part == 0 ? mu_h : 1.0;
        for (int i = 0; i < zenith; ++i) {
            const double mu = 0.5 * (a + b) + 0.5 * (b - a) * x[i];
            const double wmu = 0.5 * (b - a) * w[i];
            const double sin_v = std::sqrt(std::max(0.0, 1.0 - mu * mu));
            for (int k = 0; k < azimuth; ++k) {
                const double nu =
                    std::clamp(mu * mu_s + std::cos((k + 0.5) * dphi) * sin_v * sin_s, -1.0, 1.0);
                // 2 dphi: the mirror azimuth -phi has the same radiance.
                sum += march(order, r, mu, mu_s, nu, steps) * (wmu * 2.0 * dphi);
            }
        }
    }
    return sum * k_inv_four_pi;
}

dvec3 MultipleScattering::integrate_hemisphere(int order, double r, double mu_s, bool facing_up,
                                               int zenith, int azimuth, int steps) const {
    std::vector<double> x, w;
    gauss_legendre(zenith, x, w);
    const double mu_h = model_.horizon_mu(r);
    const double sin_s = std::sqrt(std::max(0.0, 1.0 - mu_s * mu_s));
    const double dphi = k_pi / azimuth;
    dvec3 sum(0.0);
    for (int part = 0; part < 2; ++part) {
        // Facing up: [0, 1] in two halves (no horizon there). Facing down: split at it.
        double a, b;
        if (facing_up) {
            a = part == 0 ? 0.0 : 0.5;
            b = part == 0 ? 0.5 : 1.0;
        } else {
            a = part == 0 ? -1.0 : mu_h;
            b = part == 0 ? mu_h : 0.0;
        }
        if (!(b > a)) continue;
        for (int i = 0; i < zenith; ++i) {
            const double mu = 0.5 * (a + b) + 0.5 * (b - a) * x[i];
            const double wmu = 0.5 * (b - a) * w[i] * std::abs(mu);
            const double sin_v = std::sqrt(std::max(0.0, 1.0 - mu * mu));
            for (int k = 0; k < azimuth; ++k) {
                const double nu =
                    std::clamp(mu * mu_s + std::cos((k + 0.5) * dphi) * sin_v * sin_s, -1.0, 1.0);
                sum += march(order, r, mu, mu_s, nu, steps) * (wmu * 2.0 * dphi);
            }
        }
    }
    return sum;
}

void MultipleScattering::solve() {
    const double R = model_.bottom_radius(), Rt = model_.top_radius();
    const double H = std::sqrt((Rt - R) * (Rt + R));

    // Optical depth to the top on Bruneton's (x_mu, x_r) nodes, by direct integration.
    table_mu_ = k_table_mu;
    table_r_ = k_table_r;
    optical_depth_table_.assign(std::size_t(table_mu_) * table_r_, dvec3(0.0));
    tbb::parallel_for(0, table_r_, [&](int j) {
        const double rho = H * j / (table_r_ - 1);
        const double r = std::sqrt(rho * rho + R * R);
        for (int i = 0; i < table_mu_; ++i) {
            const double d_min = Rt - r, d_max = rho + H;
            const double d = d_min + (d_max - d_min) * i / (table_mu_ - 1);
            const double mu =
                d == 0.0 ? 1.0
                         : std::clamp(((H - rho) * (H + rho) - d * d) / (2.0 * r * d), -1.0, 1.0);
            optical_depth_table_[std::size_t(j) * table_mu_ + i] =
                model_.optical_depth(r, mu, d, k_table_steps);
        }
    });

    const int nr = options_.altitude_count, ns = options_.sun_count;
    const int z = options_.zenith_count, a = options_.azimuth_count, st = options_.steps;
    ground_.assign(std::size_t(options_.max_order), std::vector<dvec3>(std::size_t(ns)));
    for (int j = 0; j < ns; ++j)
        ground_[0][std::size_t(j)] = ground_irradiance(0, -1.0 + 2.0 * j / (ns - 1));
    sources_.clear();
    for (int n = 2; n <= options_.max_order; ++n) {
        // J_n needs L_{n-1}: the grid of J_{n-1} and E_{n-2}; E_{n-1} needs L_{n-1} too.
        std::vector<dvec3> grid(std::size_t(nr) * std::size_t(ns));
        std::vector<dvec3> e(static_cast<std::size_t>(ns));
        tbb::parallel_for(0, nr * ns + ns, [&](int idx) {
            if (idx < nr * ns) {
                const int iy = idx / ns, ix = idx % ns;
                const double xr = double(iy) / (nr - 1);
                const double r = R + (Rt - R) * xr * xr;
                const double mu_s = -1.0 + 2.0 * ix / (ns - 1);
                grid[std::size_t(idx)] = integrate_sphere(n - 1, r, mu_s, z, a, st);
            } else {
                const int ix = idx - nr * ns;
                const double mu_s = -1.0 + 2.0 * ix / (ns - 1);
                e[std::size_t(ix)] = integrate_hemisphere(n - 1, R, mu_s, true, z, a, st);
            }
        });
        sources_.push_back(std::move(grid));
        ground_[std::size_t(n - 1)] = std::move(e);
    }
}

void MultipleScattering::check_order(int order, int lo, int hi, const char* what) const {
    if (order < lo || order > hi)
        throw Error(std::string("MultipleScattering::") + what + ": order " +
                    std::to_string(order) + " outside [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "] (max_order " + std::to_string(options_.max_order) +
                    ")");
}

dvec3 MultipleScattering::source(int order, double r, double mu_s, int refine) const {
    check_order(order, 2, options_.max_order + 1, "source");
    return integrate_sphere(order - 1, r, mu_s, options_.zenith_count * refine,
                            options_.azimuth_count * refine, options_.steps * refine);
}

dvec3 MultipleScattering::radiance(int order, double r, double mu, double mu_s, double nu) const {
    check_order(order, 1, options_.max_order, "radiance");
    return march(order, r, mu, mu_s, nu, 4 * options_.steps);
}

dvec3 MultipleScattering::irradiance(double r, double mu_s, bool facing_up, int max_order,
                                     int refine) const {
    dvec3 e(0.0);
    for (int k = 1; k <= std::min(max_order, options_.max_order); ++k)
        e += integrate_hemisphere(k, r, mu_s, facing_up, options_.zenith_count * refine,
                                  options_.azimuth_count * refine, options_.steps * refine);
    return e;
}

dvec3 MultipleScattering::uniform_source_transfer(double r, int refine) const {
    return integrate_sphere(0, r, 1.0, options_.zenith_count * refine,
                            options_.azimuth_count * refine, options_.steps * refine);
}

}  // namespace brume::atmosphere
