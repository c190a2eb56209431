// The atmosphere functions that read the transmittance LUT: transmittance between points and
// to the sun, the single-scattering integrals the scattering LUT stores, and Hillaire's
// multiple-scattering transfer the multiple-scattering LUT stores. The maths they build on
// (parameters, profiles, geometry, LUT mappings) is in atmosphere.h, which must be included
// first.
//
// This is a function *body* header (no include guard, no namespace): GLSL includes it at
// global scope, C++ inside a class body (as src/host/host_reference.h does with
// scene_sdf_body.h) so that the accessors are members. Before including it, each side
// defines:
//   vec3 br_transmittance_lut(vec2 uv);         bilinear, clamp-to-edge read of the
//                                               transmittance LUT at uv
// and, only to get atmosphere_multiple_scattering() and the orders >= 2 along a ray below,
// defines the macro BR_ATMOSPHERE_MULTIPLE_SCATTERING_LUT and
//   vec3 br_multiple_scattering_lut(vec2 uv);   bilinear read of the Psi_ms LUT
// and, only to get the sky radiance and irradiance from the 3D tables, the macro
// BR_ATMOSPHERE_SCATTERING_LUT and
//   void br_scattering_lut(vec3 uvw, out vec3 rayleigh, out vec3 mie, out vec3 multiple);
//   vec3 br_sky_irradiance_lut(vec2 uv);
//
// Every result is per unit of solar irradiance at the top of the atmosphere.

// ---- Transmittance from the LUT -----------------------------------------------------------

// Transmittance from r along mu to the top; valid for rays that do not hit the ground.
vec3 atmosphere_transmittance_to_top(AtmosphereParams atm, float r, float mu) {
    return br_transmittance_lut(atmosphere_transmittance_uv(atm, r, mu));
}

// Transmittance over the distance d along (r, mu) (Bruneton 2017): the ratio of the
// transmittances to the top of the segment's two ends, through the reversed (upward) ray
// when the ray hits the ground, since only rays that miss the ground are tabulated. Capped
// at 1 against the ratio of two interpolated values exceeding it.
vec3 atmosphere_transmittance(AtmosphereParams atm, float r, float mu, float d,
                              bool ray_r_mu_intersects_ground) {
    float r_d = atmosphere_radius_along_ray(atm, r, mu, d);
    float mu_d = atmosphere_clamp_cosine((r * mu + d) / r_d);
    if (ray_r_mu_intersects_ground) {
        return min(atmosphere_transmittance_to_top(atm, r_d, -mu_d) /
                       atmosphere_transmittance_to_top(atm, r, -mu),
                   vec3(1.0f));
    }
    return min(atmosphere_transmittance_to_top(atm, r, mu) /
                   atmosphere_transmittance_to_top(atm, r_d, mu_d),
               vec3(1.0f));
}

// Transmittance to the sun from r with the sun at mu_s, times the fraction of its disk
// above the horizon (0 in the planet's shadow). Below the horizon the LUT clamps to its
// horizon texel, the transmittance of the disk's visible part.
vec3 atmosphere_transmittance_to_sun(AtmosphereParams atm, float r, float mu_s) {
    float visible = atmosphere_sun_visible_fraction(atm, r, mu_s);
    if (visible <= 0.0f) return vec3(0.0f);
    return atmosphere_transmittance_to_top(atm, r, mu_s) * visible;
}

// ---- Single scattering (phase NOT applied) -----------------------------------------------

// The single-scattering integrand at distance d along (r, mu), the sun at (mu_s, nu):
// transmittance from the sun to the point and on to r, times the Rayleigh and the Mie
// density (the ground coefficients are applied by the integral). The sun's zenith cosine
// at the point follows from the sun direction's fixed components:
// mu_s(d) = (r mu_s + d nu) / r(d).
void atmosphere_single_scattering_integrand(AtmosphereParams atm, float r, float mu, float mu_s,
                                            float nu, float d, bool ray_r_mu_intersects_ground,
                                            BR_OUT(vec3) rayleigh, BR_OUT(vec3) mie) {
    float r_d = atmosphere_radius_along_ray(atm, r, mu, d);
    float h_d = atmosphere_altitude_along_ray(atm, r, mu, d);
    float mu_s_d = atmosphere_clamp_cosine((r * mu_s + d * nu) / r_d);
    vec3 transmittance = atmosphere_transmittance(atm, r, mu, d, ray_r_mu_intersects_ground) *
                         atmosphere_transmittance_to_sun(atm, r_d, mu_s_d);
    rayleigh = transmittance * atmosphere_rayleigh_density(atm, h_d);
    mie = transmittance * atmosphere_mie_density(atm, h_d);
}

// Single scattering along (r, mu) up to the ground or the top, trapezoid rule over `steps`
// intervals (Bruneton uses 50):
//   rayleigh = sigma_R(0) int rho_R(h) T(x, y) T_sun(y) dt,  mie likewise with sigma_M(0).
// Multiply by the phase functions of nu (atmosphere_apply_phases) and the solar irradiance
// to get radiance. An observer above the top is moved to where its ray enters (zero if it
// misses the atmosphere). The ground flag is the caller's (a LUT texel's half), see
// atmosphere_ray_intersects_ground.
void atmosphere_single_scattering(AtmosphereParams atm, float r, float mu, float mu_s, float nu,
                                  bool ray_r_mu_intersects_ground, uint steps,
                                  BR_OUT(vec3) rayleigh, BR_OUT(vec3) mie) {
    rayleigh = vec3(0.0f);
    mie = vec3(0.0f);
    if (!atmosphere_move_to_top(atm, r, mu, mu_s, nu)) return;
    float dx = atmosphere_distance_to_nearest_boundary(atm, r, mu, ray_r_mu_intersects_ground) /
               float(steps);
    for (uint i = 0u; i <= steps; ++i) {
        vec3 rayleigh_i;
        vec3 mie_i;
        atmosphere_single_scattering_integrand(atm, r, mu, mu_s, nu, float(i) * dx,
                                               ray_r_mu_intersects_ground, rayleigh_i, mie_i);
        float w = (i == 0u || i == steps) ? 0.5f : 1.0f;
        rayleigh += rayleigh_i * w;
        mie += mie_i * w;
    }
    rayleigh *= dx * vec3(atm.rayleigh_scattering);
    mie *= dx * vec3(atm.mie_scattering);
}

// What the 3D scattering LUT stores for (r, mu, mu_s): the single scattering averaged over
// the sun-view azimuth phi, with nu = mu mu_s + cos(phi) sqrt(1 - mu^2) sqrt(1 - mu_s^2).
// Without a nu axis the table cannot hold the integral for every azimuth; the phase
// factors out exactly (nu is constant along a ray), and what depends on phi (the sun's
// zenith angle along the ray, hence the planet's shadow) is replaced by its mean over phi,
// the value closest to all of them in the least-squares sense. The Earth's shadow is
// therefore smeared over the azimuths ("ignored"); that is the price of dropping nu
// (Elek 2009). Midpoint rule over [0, pi] (the integrand is even in phi), azimuth_steps
// nodes; azimuth_steps = 1 is the single azimuth phi = pi / 2, nu = mu mu_s.
void atmosphere_single_scattering_azimuth_mean(AtmosphereParams atm, float r, float mu, float mu_s,
                                               bool ray_r_mu_intersects_ground, uint steps,
                                               uint azimuth_steps, BR_OUT(vec3) rayleigh,
                                               BR_OUT(vec3) mie) {
    rayleigh = vec3(0.0f);
    mie = vec3(0.0f);
    float sin_mu_sin_mu_s = sqrt(max(0.0f, (1.0f - mu * mu) * (1.0f - mu_s * mu_s)));
    for (uint k = 0u; k < azimuth_steps; ++k) {
        float phi = BR_PI * (float(k) + 0.5f) / float(azimuth_steps);
        float nu = atmosphere_clamp_cosine(mu * mu_s + cos(phi) * sin_mu_sin_mu_s);
        vec3 rayleigh_k;
        vec3 mie_k;
        atmosphere_single_scattering(atm, r, mu, mu_s, nu, ray_r_mu_intersects_ground, steps,
                                     rayleigh_k, mie_k);
        rayleigh += rayleigh_k;
        mie += mie_k;
    }
    rayleigh /= float(azimuth_steps);
    mie /= float(azimuth_steps);
}

// The scattering LUT texel at uvw (the single-scattering pass's body).
void atmosphere_single_scattering_texel(AtmosphereParams atm, vec3 uvw, uint steps,
                                        uint azimuth_steps, BR_OUT(vec3) rayleigh,
                                        BR_OUT(vec3) mie) {
    float r;
    float mu;
    float mu_s;
    bool ground;
    atmosphere_scattering_r_mu_mu_s_from_uvw(atm, uvw, r, mu, mu_s, ground);
    atmosphere_single_scattering_azimuth_mean(atm, r, mu, mu_s, ground, steps, azimuth_steps,
                                              rayleigh, mie);
}

// ---- Multiple scattering (Hillaire 2020) ---------------------------------------------
//
// Assuming every scattering event after the first light path segment is isotropic and
// that the light reaching the points around x is the light reaching x, the in-scattered
// radiance of all orders >= 2 at x is a geometric series in the transfer f_ms:
//   L_2nd = int_4pi p_u L_1(x, w) dw,   L_1 = int sigma_s T(x, y) p_u T_sun(y) dt
//                                              + T(x, p) (albedo / pi) mu_s(p) T_sun(p),
//   f_ms  = int_4pi p_u int sigma_s T(x, y) dt dw,
//   Psi_ms = L_2nd (1 + f_ms + f_ms^2 + ...) = L_2nd / (1 - f_ms),
// added along a view ray as sigma_s(y) Psi_ms(y) per metre (no phase: it is in Psi_ms).
// p_u = 1 / (4 pi). f_ms has no ground term (Hillaire's choice).
//
// Directions: zenith_count x azimuth_count samples, each weighted by the solid angle of its
// cell, so the weights sum to exactly 4 pi whatever the counts. A cell is a band of
// z = cos(zenith) times an azimuth sector, and a band's solid angle is 2 pi dz (Archimedes:
// a sphere zone's area is proportional to its height). Equal weights on a grid uniform in
// the zenith ANGLE (no sin(theta)) is the known peer bug: it oversamples the zenith and the
// nadir. Departing from Hillaire's uniform 8 x 8 grid, for accuracy at the same count:
// - half the bands cover the directions that hit the ground, z in [-1, mu_h], half the sky,
//   z in [mu_h, 1], mu_h = -rho / r the horizon: a band straddling it samples the jump
//   between a short ground ray and a long grazing sky ray at one point;
// - on each side the bands narrow towards the horizon, z = mu_h -/+ extent u^2 with u at
//   the midpoints of [0, 1], where the radiance behaves like sqrt(|z - mu_h|) (the
//   lengths of rays to the ground and of grazing rays), which is smooth in u;
// - the azimuth samples are the midpoints of [0, pi], each standing for its cell and the
//   mirror cell (the radiance is even in the azimuth from the sun's plane): twice the
//   resolution of spreading them over [0, 2 pi).
// Against the double-precision model's J_2 (tests) the worst daytime error of 8 x 8 goes
// from 20% (uniform grid, red, 5 km) to 10% (red, 20 km), and 32 x 2 (the recommended
// BR_MULTIPLE_SCATTERING_* counts, also 64 samples) is within 0.5%. zenith_count >= 2
// (even is best).
// Steps: `steps` equal segments to the ground or the top, each integrated with the
// piecewise-constant, energy-conserving step of integration.h at the segment's midpoint
// (Hillaire uses 20, which costs ~1% near the ground, where Mie's 1.2 km scale height spans
// a few steps; 40 is recommended).

vec3 atmosphere_multiple_scattering_psi(AtmosphereParams atm, float r, float mu_s,
                                        uint zenith_count, uint azimuth_count, uint steps,
                                        BR_OUT(vec3) l_2nd, BR_OUT(vec3) f_ms) {
    l_2nd = vec3(0.0f);
    f_ms = vec3(0.0f);
    float sin_mu_s = sqrt(max(0.0f, 1.0f - mu_s * mu_s));
    vec3 ground_brdf = vec3(atm.ground_albedo) * BR_INV_PI;
    float mu_h = -atmosphere_rho(atm, r) / r;
    uint bands_below = max(zenith_count / 2u, 1u);
    uint bands_above = max(zenith_count - bands_below, 1u);
    for (uint iz = 0u; iz < bands_below + bands_above; ++iz) {
        // The band's side fixes the ground flag: its midpoint is strictly inside it.
        bool ground = iz < bands_below;
        // z = mu_h -/+ extent u^2 with u at the band midpoints: the bands narrow towards
        // the horizon, where the radiance behaves like sqrt(|z - mu_h|) (path lengths to the
        // ground and along grazing rays), which is smooth in u.
        float extent = ground ? mu_h + 1.0f : 1.0f - mu_h;
        float n_side = float(ground ? bands_below : bands_above);
        float u = (float(ground ? iz : iz - bands_below) + 0.5f) / n_side;
        float mu = ground ? mu_h - extent * u * u : mu_h + extent * u * u;
        float dz = extent * 2.0f * u / n_side;
        // p_u times the cell's solid angle dz 2 pi / azimuth_count.
        float weight = dz / (2.0f * float(azimuth_count));
        float sin_mu = sqrt(max(0.0f, 1.0f - mu * mu));
        float t_max = atmosphere_distance_to_nearest_boundary(atm, r, mu, ground);
        float dt = t_max / float(steps);
        for (uint ia = 0u; ia < azimuth_count; ++ia) {
            float phi = BR_PI * (float(ia) + 0.5f) / float(azimuth_count);
            float nu = mu * mu_s + cos(phi) * sin_mu * sin_mu_s;
            vec3 L = vec3(0.0f);
            vec3 f = vec3(0.0f);
            vec3 T = vec3(1.0f);
            for (uint s = 0u; s < steps; ++s) {
                float t = (float(s) + 0.5f) * dt;
                float h = atmosphere_altitude_along_ray(atm, r, mu, t);
                float r_t = atmosphere_radius_along_ray(atm, r, mu, t);
                float mu_s_t = atmosphere_clamp_cosine((r * mu_s + t * nu) / r_t);
                vec3 sigma_s = atmosphere_scattering(atm, h);
                vec3 x = atmosphere_extinction(atm, h) * dt;
                // int_0^dt exp(-sigma_t t') dt' = dt (1 - exp(-x)) / x, exact for a
                // constant medium and finite as sigma_t -> 0.
                vec3 seg = T * (dt * br_one_minus_exp_over_x(x));
                L += seg * sigma_s *
                     (atmosphere_transmittance_to_sun(atm, r_t, mu_s_t) * BR_INV_FOUR_PI);
                f += seg * sigma_s;
                T *= exp(-x);
            }
            if (ground) {
                float mu_s_p = atmosphere_clamp_cosine((r * mu_s + t_max * nu) / atm.radii.x);
                L += T * atmosphere_transmittance_to_sun(atm, atm.radii.x, mu_s_p) *
                     (max(mu_s_p, 0.0f) * ground_brdf);
            }
            l_2nd += L * weight;
            f_ms += f * weight;
        }
    }
    // f_ms < 1 by construction: per direction sum(T sigma_s w) <= sum(T sigma_t w) =
    // 1 - T(end), and half the directions hit the ground at r = R.
    return l_2nd / (vec3(1.0f) - f_ms);
}

// The multiple-scattering LUT texel at uv (the multiple-scattering pass's body).
vec3 atmosphere_multiple_scattering_texel(AtmosphereParams atm, vec2 uv, uint zenith_count,
                                          uint azimuth_count, uint steps) {
    float r;
    float mu_s;
    atmosphere_multiple_scattering_r_mu_s_from_uv(atm, uv, r, mu_s);
    vec3 l_2nd;
    vec3 f_ms;
    return atmosphere_multiple_scattering_psi(atm, r, mu_s, zenith_count, azimuth_count, steps,
                                              l_2nd, f_ms);
}

#ifdef BR_ATMOSPHERE_MULTIPLE_SCATTERING_LUT
// Psi_ms at (r, mu_s) from the LUT: multiply by sigma_s(h) and the solar irradiance for the
// per-metre in-scatter of all orders >= 2.
vec3 atmosphere_multiple_scattering(AtmosphereParams atm, float r, float mu_s) {
    return br_multiple_scattering_lut(atmosphere_multiple_scattering_uv(atm, r, mu_s));
}

// The air's in-scatter per metre at the scene point p towards a viewer looking along dir,
// from a directional light (unit direction l, illuminance e at the top of the atmosphere)
// of which the fraction `visibility` reaches p past the scene: single scattering with the
// Rayleigh and Mie phases through the transmittance to the light, plus the orders >= 2 of
// Hillaire's table (diffuse, unshadowed). `extinction` is the air's at p. This is one step
// of atmosphere_in_scatter_march, for the froxel volume's aerial perspective.
vec3 atmosphere_in_scatter_at(AtmosphereParams atm, vec3 p, vec3 dir, vec3 l, vec3 e,
                              float visibility, BR_OUT(vec3) extinction) {
    float h = atmosphere_altitude_of(atm, p);
    float r = atm.radii.x + h;
    vec3 c = vec3(p.x, atm.radii.x + (atm.scene.x + p.y), p.z);
    float mu_s = atmosphere_clamp_cosine(dot(c, l) / length(c));
    float nu = atmosphere_clamp_cosine(dot(dir, l));
    vec3 sigma_r;
    vec3 sigma_m;
    atmosphere_scattering_rayleigh_mie(atm, h, sigma_r, sigma_m);
    float rc = atmosphere_clamp_radius(atm, r);
    vec3 sun = atmosphere_transmittance_to_sun(atm, rc, mu_s) * visibility;
    extinction = atmosphere_extinction(atm, h);
    return e * ((sigma_r * rayleigh_phase(nu) + sigma_m * atmosphere_mie_phase(atm, nu)) * sun +
                (sigma_r + sigma_m) * atmosphere_multiple_scattering(atm, rc, mu_s));
}

// The orders >= 2 seen along (r, mu) with the sun at (mu_s, nu): the integral to the ground
// or the top of T(x, y) sigma_s(y) Psi_ms(y) dt, with the energy-conserving step of
// integration.h at each of `steps` segments' midpoint (the transmittance accumulated along
// the way). Isotropic: no phase to apply. Per unit of solar irradiance.
vec3 atmosphere_multiple_scattering_along_ray(AtmosphereParams atm, float r, float mu,
                                              float mu_s, float nu,
                                              bool ray_r_mu_intersects_ground, uint steps) {
    if (!atmosphere_move_to_top(atm, r, mu, mu_s, nu)) return vec3(0.0f);
    float dt = atmosphere_distance_to_nearest_boundary(atm, r, mu, ray_r_mu_intersects_ground) /
               float(steps);
    vec3 L = vec3(0.0f);
    vec3 T = vec3(1.0f);
    for (uint s = 0u; s < steps; ++s) {
        float t = (float(s) + 0.5f) * dt;
        float h = atmosphere_altitude_along_ray(atm, r, mu, t);
        float r_t = atmosphere_radius_along_ray(atm, r, mu, t);
        float mu_s_t = atmosphere_clamp_cosine((r * mu_s + t * nu) / r_t);
        vec3 x = atmosphere_extinction(atm, h) * dt;
        L += T * (dt * br_one_minus_exp_over_x(x)) * atmosphere_scattering(atm, h) *
             atmosphere_multiple_scattering(atm, r_t, mu_s_t);
        T *= exp(-x);
    }
    return L;
}

// What the third 3D table stores for a texel: the orders >= 2 averaged over the sun-view
// azimuth, like the single-scattering tables (atmosphere_single_scattering_azimuth_mean).
vec3 atmosphere_multiple_scattering_ray_texel(AtmosphereParams atm, vec3 uvw, uint steps,
                                              uint azimuth_steps) {
    float r;
    float mu;
    float mu_s;
    bool ground;
    atmosphere_scattering_r_mu_mu_s_from_uvw(atm, uvw, r, mu, mu_s, ground);
    float sin_mu_sin_mu_s = sqrt(max(0.0f, (1.0f - mu * mu) * (1.0f - mu_s * mu_s)));
    vec3 L = vec3(0.0f);
    for (uint k = 0u; k < azimuth_steps; ++k) {
        float phi = BR_PI * (float(k) + 0.5f) / float(azimuth_steps);
        float nu = atmosphere_clamp_cosine(mu * mu_s + cos(phi) * sin_mu_sin_mu_s);
        L += atmosphere_multiple_scattering_along_ray(atm, r, mu, mu_s, nu, ground, steps);
    }
    return L / float(azimuth_steps);
}
#endif

#ifdef BR_ATMOSPHERE_SCATTERING_LUT
// Sky radiance per unit of solar irradiance toward an observer at r looking along mu, the
// sun at mu_s and nu, from the three 3D tables (phases applied here). The includer defines
//   void br_scattering_lut(vec3 uvw, out vec3 rayleigh, out vec3 mie, out vec3 multiple);
vec3 atmosphere_sky_radiance(AtmosphereParams atm, float r, float mu, float mu_s, float nu) {
    bool ground = atmosphere_ray_intersects_ground(atm, r, mu);
    vec3 rayleigh;
    vec3 mie;
    vec3 multiple;
    br_scattering_lut(atmosphere_scattering_uvw(atm, r, mu, mu_s, ground), rayleigh, mie, multiple);
    return atmosphere_apply_phases(atm, rayleigh, mie, nu) + multiple;
}

// (The sky irradiance table is read through the includer's
//   vec3 br_sky_irradiance_lut(vec2 uv);
// defined with the other BR_ATMOSPHERE_SCATTERING_LUT accessors.)
//
// What lies behind the air along (r, mu) with the light at (mu_s, nu), per unit of its
// illuminance at the top of the atmosphere: below the horizon the planet's ground
// (Bruneton 2017: Lambertian, lit by the light through the air and by the sky, seen
// through the air); above it the light's disk (angular radius acos(cos_radius)) of uniform
// radiance 1 / solid angle, dimmed by the transmittance, where the ray sees it.
vec3 atmosphere_sky_background(AtmosphereParams atm, float r, float mu, float mu_s, float nu,
                               float cos_radius) {
    if (atmosphere_ray_intersects_ground(atm, r, mu)) {
        float d = atmosphere_distance_to_ground(atm, r, mu);
        float r_g = atm.radii.x;
        float mu_s_g = atmosphere_clamp_cosine((r * mu_s + d * nu) / r_g);
        vec3 irradiance = atmosphere_transmittance_to_sun(atm, r_g, mu_s_g) * max(mu_s_g, 0.0f) +
                          br_sky_irradiance_lut(atmosphere_sky_irradiance_uv(atm, r_g, mu_s_g));
        return atmosphere_transmittance(atm, r, mu, d, true) * vec3(atm.ground_albedo) * BR_INV_PI *
               irradiance;
    }
    if (nu > cos_radius) {
        float solid_angle = BR_TWO_PI * (1.0f - cos_radius);
        return (1.0f / solid_angle) *
               atmosphere_transmittance_to_top(atm, atmosphere_clamp_radius(atm, r), mu);
    }
    return vec3(0.0f);
}

// Radiance of the sky seen from the scene position p along the unit direction dir, lit by
// a directional light (unit direction l towards it, illuminance e at the top of the
// atmosphere, disk of angular radius acos(cos_radius)): the scattered light of all orders
// from the tables, plus the disk or the ground behind (atmosphere_sky_background). The
// tables hold each integral's mean over the sun-view azimuth (Elek 2009), which is exact
// for irradiance but not per direction: towards a sun near the horizon the far air is lit
// longer than the mean says, away from it shorter (10% at a sun 5 degrees up, 3x in
// twilight). atmosphere_sky_seen_from_marched has no such error.
vec3 atmosphere_sky_seen_from(AtmosphereParams atm, vec3 p, vec3 dir, vec3 l, vec3 e,
                              float cos_radius) {
    float r;
    float mu;
    atmosphere_r_mu_of(atm, p, dir, r, mu);
    vec3 c = vec3(p.x, atm.radii.x + (atm.scene.x + p.y), p.z);
    float mu_s = atmosphere_clamp_cosine(dot(c, l) / length(c));
    float nu = atmosphere_clamp_cosine(dot(dir, l));
    vec3 L = e * atmosphere_sky_background(atm, r, mu, mu_s, nu, cos_radius);
    // From above the atmosphere the air is seen from where the ray enters it; a ray that
    // misses it sees no air at all.
    if (atmosphere_move_to_top(atm, r, mu, mu_s, nu)) L += e * atmosphere_sky_radiance(atm, r, mu, mu_s, nu);
    return L;
}

// Irradiance from the sky on a horizontal surface at r, the sun at mu_s, per unit of
// solar irradiance (the cloud and fog ambient table): the integral over the upper
// hemisphere of L_sky cos(theta). Gauss-Legendre in mu (8 nodes) times the midpoint rule in
// the azimuth over [0, pi] (the integrand is even in it).
vec3 atmosphere_sky_irradiance(AtmosphereParams atm, float r, float mu_s, uint azimuth_steps) {
    float xs[4];
    float ws[4];
    xs[0] = 0.183434642f; xs[1] = 0.525532410f; xs[2] = 0.796666477f; xs[3] = 0.960289856f;
    ws[0] = 0.362683783f; ws[1] = 0.313706646f; ws[2] = 0.222381034f; ws[3] = 0.101228536f;
    float sin_mu_s = sqrt(max(0.0f, 1.0f - mu_s * mu_s));
    vec3 E = vec3(0.0f);
    for (uint i = 0u; i < 8u; ++i) {
        float x = i < 4u ? -xs[3u - i] : xs[i - 4u];
        float w = i < 4u ? ws[3u - i] : ws[i - 4u];
        float mu = 0.5f + 0.5f * x;  // [0, 1]
        float sin_mu = sqrt(max(0.0f, 1.0f - mu * mu));
        for (uint k = 0u; k < azimuth_steps; ++k) {
            float phi = BR_PI * (float(k) + 0.5f) / float(azimuth_steps);
            float nu = atmosphere_clamp_cosine(mu * mu_s + cos(phi) * sin_mu * sin_mu_s);
            E += atmosphere_sky_radiance(atm, r, mu, mu_s, nu) * (mu * w);
        }
    }
    // d(omega) = dmu dphi: 0.5 (the GL interval) * 2 pi / (2 azimuth_steps) per node and
    // azimuth, counting both halves of the even azimuth range.
    return E * (0.5f * BR_TWO_PI / float(azimuth_steps));
}

vec3 atmosphere_sky_irradiance_texel(AtmosphereParams atm, vec2 uv, uint azimuth_steps) {
    float x_mu_s = atmosphere_unit_range_from_texture_coord(uv.x, float(BR_SKY_IRRADIANCE_LUT_WIDTH));
    float x_r = atmosphere_unit_range_from_texture_coord(uv.y, float(BR_SKY_IRRADIANCE_LUT_HEIGHT));
    float r = atm.radii.x + x_r * (atm.radii.y - atm.radii.x);
    float mu_s = clamp(-0.2f + x_mu_s * 1.2f, -1.0f, 1.0f);
    return atmosphere_sky_irradiance(atm, r, mu_s, azimuth_steps);
}
#endif

#if defined(BR_ATMOSPHERE_AERIAL_PERSPECTIVE) && defined(BR_ATMOSPHERE_MULTIPLE_SCATTERING_LUT)
// The light the air scatters toward an observer at the scene position p looking along the
// unit direction dir, over [0, t_end], lit by a directional light (unit direction l,
// illuminance e at the top of the atmosphere): single scattering with the exact phase
// angle and the light's zenith angle at each point (Rayleigh and Mie phases), plus the
// orders >= 2 from Hillaire's table, which are diffuse. With `shadowed` the scene shadows
// the single scattering through the includer's
//   float br_light_visibility(vec3 p);   fraction of the light reaching scene point p
// (mountains cast their shadow into the air: no Mie halo through them). `steps` segments
// with the energy-conserving step at each one's midpoint; `quadratic` puts the segment
// ends at t_end (i / steps)^2, short near the observer where the air is densest, for the
// sky's rays of hundreds of kilometres; otherwise uniform. Returns the in-scattered
// radiance; `transmittance` is the air's over [0, t_end].
vec3 atmosphere_in_scatter_march(AtmosphereParams atm, vec3 p, vec3 dir, float t_end, vec3 l,
                                 vec3 e, uint steps, bool quadratic, bool shadowed,
                                 BR_OUT(vec3) transmittance) {
    float r;
    float mu;
    atmosphere_r_mu_of(atm, p, dir, r, mu);
    vec3 c = vec3(p.x, atm.radii.x + (atm.scene.x + p.y), p.z);
    float mu_s = atmosphere_clamp_cosine(dot(c, l) / length(c));
    float nu = atmosphere_clamp_cosine(dot(dir, l));
    float phase_r = rayleigh_phase(nu);
    float phase_m = atmosphere_mie_phase(atm, nu);
    float inv_steps = 1.0f / float(steps);
    vec3 L = vec3(0.0f);
    vec3 T = vec3(1.0f);
    for (uint s = 0u; s < steps; ++s) {
        float x0 = float(s) * inv_steps;
        float x1 = float(s + 1u) * inv_steps;
        float xm = 0.5f * (x0 + x1);
        float t = t_end * (quadratic ? xm * xm : xm);
        float dt = t_end * (quadratic ? x1 * x1 - x0 * x0 : inv_steps);
        float h = atmosphere_altitude_along_ray(atm, r, mu, t);
        float r_t = atmosphere_radius_along_ray(atm, r, mu, t);
        float mu_s_t = atmosphere_clamp_cosine((r * mu_s + t * nu) / r_t);
        vec3 sigma_r;
        vec3 sigma_m;
        atmosphere_scattering_rayleigh_mie(atm, h, sigma_r, sigma_m);
        vec3 sun = atmosphere_transmittance_to_sun(atm, r_t, mu_s_t);
        if (shadowed) sun *= br_light_visibility(p + dir * t);
        vec3 S = e * ((sigma_r * phase_r + sigma_m * phase_m) * sun +
                      (sigma_r + sigma_m) * atmosphere_multiple_scattering(atm, r_t, mu_s_t));
        integrate_step(S, atmosphere_extinction(atm, h), dt, L, T);
    }
    transmittance = T;
    return L;
}

// Aerial perspective: the air between the observer at p and a surface at the distance
// t_surface along dir, uniform steps, the sun shadowed by the scene.
vec3 atmosphere_aerial_perspective(AtmosphereParams atm, vec3 p, vec3 dir, float t_surface,
                                   vec3 l, vec3 e, uint steps, BR_OUT(vec3) transmittance) {
    return atmosphere_in_scatter_march(atm, p, dir, t_surface, l, e, steps, false, true,
                                       transmittance);
}

#ifdef BR_ATMOSPHERE_SCATTERING_LUT
// The sky seen from p along dir with the in-scatter marched along the ray (quadratic
// steps to the ground or the top of the atmosphere; from above it, from where the ray
// enters), the exact azimuth at every point instead of the tables' mean, plus the disk
// or the ground behind. `shadowed`: the scene shadows the light (the sun's cascades).
vec3 atmosphere_sky_seen_from_marched(AtmosphereParams atm, vec3 p, vec3 dir, vec3 l, vec3 e,
                                      float cos_radius, uint steps, bool shadowed) {
    float r;
    float mu;
    atmosphere_r_mu_of(atm, p, dir, r, mu);
    vec3 c = vec3(p.x, atm.radii.x + (atm.scene.x + p.y), p.z);
    float mu_s = atmosphere_clamp_cosine(dot(c, l) / length(c));
    float nu = atmosphere_clamp_cosine(dot(dir, l));
    vec3 L = e * atmosphere_sky_background(atm, r, mu, mu_s, nu, cos_radius);
    float t_entry = 0.0f;
    float Rt = atm.radii.y;
    if (r > Rt) {
        float disc = atmosphere_top_discriminant(atm, r, mu);
        if (mu >= 0.0f || disc < 0.0f) return L;  // the ray misses the atmosphere
        t_entry = (r - Rt) * (r + Rt) / (sqrt(disc) - r * mu);
        float r_in = Rt;
        float mu_in = atmosphere_clamp_cosine((r * mu + t_entry) / Rt);
        r = r_in;
        mu = mu_in;
    }
    float t_end = atmosphere_distance_to_nearest_boundary(
        atm, r, mu, atmosphere_ray_intersects_ground(atm, r, mu));
    vec3 T;
    L += atmosphere_in_scatter_march(atm, p + dir * t_entry, dir, t_end, l, e, steps, true,
                                     shadowed, T);
    return L;
}
#endif
#endif
