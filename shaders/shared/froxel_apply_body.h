// The apply pass's work per pixel, shared with its CPU reference: the lookup of the
// integrated volume, its height fog made exact along the pixel's own ray, and the height
// fog beyond the volume's far end. A function body header, included after
// froxel_light_body.h (or froxel_in_scatter_body.h, which includes it) and
// sky_pass_body.h; the includer has `FroxelConstants froxel` and `SkyConstants sky` and
// defines
//   void br_integrated(vec3 uvw, out vec4 L, out vec4 T);   trilinear, clamped to the edge
// (rgb the integrated light and transmittance, alphas the height fog's own 1 - A and A
// along the columns: integrate.comp).

// Trilinear lookup at slice coordinate z01: texel k holds the value at the far end of
// slice k, i.e. at z01 = (k + 1) / D; before the first slice's end the value is blended
// from the camera's (nothing gathered: L = 0, T = 1).
void froxel_lookup_trilinear(vec2 uv, float z01, BR_OUT(vec4) L, BR_OUT(vec4) T) {
    float D = float(froxel.grid.z);
    float k = z01 * D - 1.0f;  // continuous texel index
    br_integrated(vec3(uv.x, uv.y, (max(k, 0.0f) + 0.5f) / D), L, T);
    if (k < 0.0f) {
        float a = k + 1.0f;  // in [0, 1): fraction of the first slice
        L = L * a;
        T = mix(vec4(1.0f), T, a);
    }
}

// The volume seen by the host pixel centre `pixel` (in pixels) at device depth
// `device_depth`: cubic B-spline across the froxel columns (Sigg and Hadwiger's four
// bilinear taps), linear in depth; L and T as br_integrated gives them.
void froxel_lookup(vec2 pixel, float device_depth, BR_OUT(vec4) L, BR_OUT(vec4) T) {
    // Within a slice, blend its two ends linearly in depth, not in the slice coordinate
    // (the optical depth grows linearly with depth there; the slice coordinate is
    // logarithmic in it).
    float depth = froxel_scene_depth(froxel, pixel, device_depth);
    float D = float(froxel.grid.z);
    float slice = min(floor(clamp(froxel_z01_from_depth(froxel.depth, depth), 0.0f, 1.0f) * D), D - 1.0f);
    float d0 = froxel_slice_depth(froxel, slice / D);
    float d1 = froxel_slice_depth(froxel, (slice + 1.0f) / D);
    float z01 = (slice + clamp((depth - d0) / max(d1 - d0, 1e-6f), 0.0f, 1.0f)) / D;
    vec2 size = vec2(float(froxel.grid.x), float(froxel.grid.y));
    vec2 x = pixel / float(froxel.grid.w) - vec2(0.5f);  // in froxel texels, centres at integers
    vec2 i = floor(x);
    vec2 f = x - i;
    vec2 f2 = f * f;
    vec2 f3 = f2 * f;
    vec2 w0 = (vec2(1.0f) - 3.0f * f + 3.0f * f2 - f3) / 6.0f;
    vec2 w1 = (vec2(4.0f) - 6.0f * f2 + 3.0f * f3) / 6.0f;
    vec2 w2 = (vec2(1.0f) + 3.0f * f + 3.0f * f2 - 3.0f * f3) / 6.0f;
    vec2 w3 = f3 / 6.0f;
    vec2 g0 = w0 + w1;
    vec2 g1 = w2 + w3;
    vec2 h0 = (i - vec2(1.0f) + w1 / g0 + vec2(0.5f)) / size;
    vec2 h1 = (i + vec2(1.0f) + w3 / g1 + vec2(0.5f)) / size;
    vec4 L00;
    vec4 T00;
    vec4 L10;
    vec4 T10;
    vec4 L01;
    vec4 T01;
    vec4 L11;
    vec4 T11;
    froxel_lookup_trilinear(vec2(h0.x, h0.y), z01, L00, T00);
    froxel_lookup_trilinear(vec2(h1.x, h0.y), z01, L10, T10);
    froxel_lookup_trilinear(vec2(h0.x, h1.y), z01, L01, T01);
    froxel_lookup_trilinear(vec2(h1.x, h1.y), z01, L11, T11);
    L = g0.y * (g0.x * L00 + g1.x * L10) + g1.y * (g0.x * L01 + g1.x * L11);
    T = g0.y * (g0.x * T00 + g1.x * T10) + g1.y * (g0.x * T01 + g1.x * T11);
}

// Gauss-Legendre on [0, 1], 8 nodes: node i's abscissa and weight (symmetric pairs).
void froxel_tail_node(int i, BR_OUT(float) x, BR_OUT(float) w) {
    int k = i < 4 ? i : 7 - i;
    float d = k == 0 ? 0.4801449282f : (k == 1 ? 0.3983332387f : (k == 2 ? 0.2627662050f : 0.0917173212f));
    w = k == 0 ? 0.0506142681f : (k == 1 ? 0.1111905172f : (k == 2 ? 0.1568533229f : 0.1813418917f));
    x = i < 4 ? 0.5f - d : 0.5f + d;
}

// The height fog beyond the froxel volume: from p (where the view ray leaves the volume)
// along the unit dir over len metres (to the pixel's surface, the planet's ground, or open
// sky), its transmittance (closed form) and the light it scatters towards the camera,
// pre-exposed, seen from p. Written in the fog's own optical depth u from p,
//   L = albedo int_0^tau e^-u S(u) du = albedo int_0^(1 - T) S(v) dv,   v = 1 - e^-u,
// with S the light per unit scattering at the point of optical depth u, the same lights as
// the froxels' (froxel_in_scatter_at): the constant ambient (and, under an atmosphere, the
// sky's) through the phase's hemisphere shares, the sun and the moon through the dual-lobe
// phase, the height fog towards them (closed form) and the cascades' visibility. The
// constant ambient's integral is closed (its S does not vary); the rest is Gauss-Legendre
// in v over 8 nodes, the point of each found by inverting the closed-form optical depth
// (tests/froxel measures the error). Point lights are the volume's (their range ends
// within it).
vec3 froxel_height_fog_tail(vec3 p, vec3 dir, float len, BR_OUT(float) T_tail) {
    T_tail = 1.0f;
    if (!(froxel.height_fog.w > 0.5f) || !(len > 0.0f)) return vec3(0.0f);
    float a = froxel.height_fog.x;
    float b = froxel.height_fog.y;
    float h0 = froxel.height_fog.z;
    // An open ray is followed a million kilometres: every fog that thins upwards has
    // given all it holds long before (and one that does not is opaque there).
    float tau = height_fog_optical_depth(p, dir, min(len, 1.0e9f), a, b, h0);
    T_tail = exp(-tau);
    float v_max = -br_expm1(-tau);  // 1 - T_tail, without its rounding for thin fog
    if (!(v_max > 0.0f)) return vec3(0.0f);
    vec3 phase = vec3(froxel.height_fog_phase);
    float up = froxel_upper_share(phase, dir.y);
    vec3 S = vec3(froxel.sky_luminance) * up + vec3(froxel.ground_luminance) * (1.0f - up);
    vec3 l = vec3(sky.sun_direction);
    vec3 m = vec3(sky.moon_direction);
    bool moon_key = sky.cascade_light.w > 0.5f;
    bool moon = sky.moon_illuminance.x + sky.moon_illuminance.y + sky.moon_illuminance.z > 0.0f;
    float sun_phase = dual_hg_phase(dot(dir, l), phase.x, phase.y, phase.z);
    float moon_phase = dual_hg_phase(dot(dir, m), phase.x, phase.y, phase.z);
    float sigma0 = height_fog_density(p.y, a, b, h0);
    float k = b * dir.y;  // d(sigma)/dt = -k sigma along the ray
    vec3 lit = vec3(0.0f);
    for (int i = 0; i < 8; ++i) {
        float x;
        float w;
        froxel_tail_node(i, x, w);
        float v = v_max * x;
        float u = -br_log1p(-v);  // optical depth from p
        // sigma0 (1 - e^(-k t)) / k = u, so t = (u / sigma0) (-log(1 - y) / y), y = u k / sigma0.
        float y = u * k / sigma0;
        float stretch = abs(y) < 1e-3f ? 1.0f + y * (0.5f + y * (1.0f / 3.0f)) : -br_log1p(-y) / y;
        vec3 q = p + dir * min(u / sigma0 * stretch, min(len, 1.0e9f));
        float visibility = sky_cascade_visibility(q);
        vec3 Sq = froxel_light_illuminance(q, l, vec3(sky.sun_illuminance)) *
                  (sun_phase * (moon_key ? 1.0f : visibility) * froxel_height_fog_transmittance(froxel, q, l, 1.0e5f));
        if (moon)
            Sq += froxel_light_illuminance(q, m, vec3(sky.moon_illuminance)) *
                  (moon_phase * (moon_key ? visibility : 1.0f) * froxel_height_fog_transmittance(froxel, q, m, 1.0e5f));
#ifdef BR_FROXEL_ATMOSPHERE
        Sq += froxel_sky_ambient(q, dir, phase);
#endif
        lit += Sq * w;
    }
    return vec3(froxel.height_fog_albedo) * (S + lit) * (v_max * froxel.exposure.x);
}

// The fog layer at the host pixel centre `pixel` (pixels) of reverse-Z `device_depth`: the
// light L (pre-exposed) and transmittance T from the camera to the pixel's surface (to
// open sky: as far as the fog reaches).
//
// Within the volume the height fog is made exact along the pixel's own ray: the columns'
// filtered lookup holds it as the columns saw it (A, their closed form), so the pixel's
// closed form T_h replaces it, T = T_vol T_h / A, leaving every other medium's
// transmittance as the froxels have it. The light follows with the same ray: it is scaled
// by (1 - T) / (1 - T_vol), exact where the in-scatter over extinction is constant along
// the ray (the froxels' own integration is exact there too), written with the unrounded
// 1 - A and 1 - T_h so that thin fog keeps its precision. Beyond the volume's far end
// (froxel_scene_depth ends there) the height fog's tail (froxel_height_fog_tail) is added
// behind: L += T tail light, T *= its transmittance. Under an atmosphere the sky pass
// holds the air beyond (composited behind this layer): the two media are added, each
// once, the tail's fog in front of the air it mixes with.
void froxel_apply(vec2 pixel, float device_depth, BR_OUT(vec3) L, BR_OUT(vec3) T) {
    vec4 L_vol;
    vec4 T_vol;
    froxel_lookup(pixel, device_depth, L_vol, T_vol);
    L = vec3(L_vol);
    T = vec3(T_vol);
    if (!(froxel.height_fog.w > 0.5f)) return;
    vec3 dir = froxel_pixel_ray(froxel, pixel);
    vec3 cam = vec3(froxel.camera_position);
    float cos_view = max(dot(dir, vec3(froxel.camera_forward)), 1e-4f);
    float t_volume = froxel_scene_depth(froxel, pixel, device_depth) / cos_view;
    float tau = height_fog_optical_depth(cam, dir, t_volume, froxel.height_fog.x, froxel.height_fog.y,
                                         froxel.height_fog.z);
    float one_minus_exact = -br_expm1(-tau);
    float A = T_vol.w;
    float one_minus_A = L_vol.w;
    if (A > 0.0f) {
        float q = exp(-tau) / A;
        for (int c = 0; c < 3; ++c) {
            float t_other = min(T[c] / A, 1.0f);  // the other media's transmittance
            float opacity = max(1.0f - T[c], one_minus_A);
            if (opacity > 0.0f) L[c] *= max(1.0f + t_other * (one_minus_exact - one_minus_A) / opacity, 0.0f);
            T[c] = min(T[c] * q, 1.0f);
        }
    }
    // The tail: from the volume's far end to the surface, the ground, or open sky.
    float t_far = froxel.depth.f / cos_view;
    float t_end = device_depth > 0.0f ? froxel.camera_position.w / device_depth / cos_view
                                      : froxel_planet_distance(froxel, dir);
    if (t_end > t_far) {
        float T_tail;
        vec3 L_tail = froxel_height_fog_tail(cam + dir * t_far, dir, t_end - t_far, T_tail);
        L += T * L_tail;
        T *= T_tail;
    }
}
