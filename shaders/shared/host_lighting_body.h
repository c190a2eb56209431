// The demo host's lighting of opaque surfaces: the sun and the moon, the one the cascades
// follow with PCF-filtered shadows (the other is below the horizon, or by day the moon at
// 1e-6 of the sun, unshadowed like the ambient), the sky ambient and point lights with
// shadow rays.
//
// A function *body* header, included after scene_sdf_body.h and host_camera_body.h. Each
// side also defines:
//   float br_cascade_texel(ivec3 texel);       stored light-axis height, layer = cascade
//   GpuPointLight br_point_light(uint index);  index < frame.counts.y
//   float br_volumetric_shadow(vec3 p);        the cascades' light's transmittance from p
//                                              through the media (the volumetric shadow
//                                              volume: shared/shadow_volume_sample_body.h)

// Fraction of 4x4 texels (tent-weighted: a 3x3 grid of bilinear PCF taps) whose stored
// occluder height is not above the receiver: soft, stable shadows of the cascades' light.
float cascade_visibility(vec3 p, vec3 n, float view_depth) {
    uint cascade = cascade_for_depth(view_depth);
    if (cascade >= BR_CASCADE_COUNT) return 1.0f;
    vec3 l = vec3(frame.cascade_light);
    vec4 c = frame.cascade_center[cascade];
    float res = frame.cascade_params.x;
    float texel_m = 2.0f * c.w / res;
    // Normal offset and a slope-scaled bias of a couple of texels keep surfaces from
    // shadowing themselves at the map's resolution.
    float n_dot_l = clamp(dot(n, l), 0.0f, 1.0f);
    vec3 q = p + n * (1.5f * texel_m);
    float slope = sqrt(max(1.0f - n_dot_l * n_dot_l, 0.0f)) / max(n_dot_l, 0.1f);
    float bias = texel_m * (1.0f + 2.0f * min(slope, 4.0f));
    float h = dot(q, l) + bias;
    vec2 texel = cascade_texel_coord(q, l, c, res);
    vec2 base = floor(texel);
    vec2 f = texel - base;
    int max_texel = int(res) - 1;
    // Rows/columns -1..2 around base, tent weights from the fractional position.
    float wx[4];
    float wy[4];
    wx[0] = 1.0f - f.x;
    wx[1] = 1.0f;
    wx[2] = 1.0f;
    wx[3] = f.x;
    wy[0] = 1.0f - f.y;
    wy[1] = 1.0f;
    wy[2] = 1.0f;
    wy[3] = f.y;
    float lit = 0.0f;
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) {
            ivec2 t = ivec2(int(base.x) + i - 1, int(base.y) + j - 1);
            float occluder = -BR_FAR_DISTANCE;
            if (t.x >= 0 && t.y >= 0 && t.x <= max_texel && t.y <= max_texel)
                occluder = br_cascade_texel(ivec3(t.x, t.y, int(cascade)));
            lit += (occluder <= h ? 1.0f : 0.0f) * wx[i] * wy[j];
        }
    }
    return lit / 9.0f;
}

// Irradiance on a surface of normal n from the constant sky and ground (see shade_surface).
vec3 ambient_irradiance(vec3 n) {
    return (vec3(frame.sky_luminance) * (1.0f + n.y) + vec3(frame.ground_luminance) * (1.0f - n.y)) *
           (0.5f * BR_PI);
}

// A directional light's illuminance reaching p (unit direction l towards it, illuminance
// e), before its cosine and the scene's shadows: e, or with an atmosphere
// (BR_HOST_ATMOSPHERE: the includer includes atmosphere.h and atmosphere_lut_body.h first
// and defines AtmosphereParams br_atmosphere()) e at the top of the atmosphere times the
// transmittance towards the light from p, the planet hiding it below the horizon.
vec3 host_light_illuminance(vec3 p, vec3 l, vec3 e) {
#ifdef BR_HOST_ATMOSPHERE
    AtmosphereParams atm = br_atmosphere();
    float r = atm.radii.x + atmosphere_altitude_of(atm, p);
    vec3 c = vec3(p.x, atm.radii.x + (atm.scene.x + p.y), p.z);
    float mu_s = atmosphere_clamp_cosine(dot(c, l) / length(c));
    return e * atmosphere_transmittance_to_sun(atm, r, mu_s);
#else
    BR_UNUSED(p);
    BR_UNUSED(l);
    return e;
#endif
}

vec3 host_sun_illuminance(vec3 p) {
    return host_light_illuminance(p, vec3(frame.sun_direction), vec3(frame.sun_illuminance));
}

#ifdef BR_HOST_ATMOSPHERE
// The irradiance a directional light (l, e) gives a surface at p of normal n through the
// atmosphere's sky (the includer defines vec3 br_sky_irradiance_lut(vec2 uv)): the sky
// irradiance table on the sky's view factor (1 + n.y) / 2 and, on the rest, the planet's
// ground lit by the light and that sky.
vec3 host_sky_ambient(vec3 p, vec3 n, vec3 l, vec3 e) {
    AtmosphereParams atm = br_atmosphere();
    float r = atm.radii.x + atmosphere_altitude_of(atm, p);
    vec3 c = vec3(p.x, atm.radii.x + (atm.scene.x + p.y), p.z);
    float mu_s = atmosphere_clamp_cosine(dot(c, l) / length(c));
    vec3 sky = e * br_sky_irradiance_lut(atmosphere_sky_irradiance_uv(atm, r, mu_s));
    vec3 ground = vec3(atm.ground_albedo) * (host_light_illuminance(p, l, e) * max(mu_s, 0.0f) + sky);
    return sky * (0.5f * (1.0f + n.y)) + ground * (0.5f * (1.0f - n.y));
}
#endif

// Ambient irradiance on a surface at p with normal n: the constant sky and ground, plus
// with an atmosphere the sky and planet lit by the sun and the moon (host_sky_ambient).
vec3 host_ambient_irradiance(vec3 p, vec3 n) {
    vec3 e = ambient_irradiance(n);
#ifdef BR_HOST_ATMOSPHERE
    e += host_sky_ambient(p, n, vec3(frame.sun_direction), vec3(frame.sun_illuminance));
    if (frame.moon_illuminance.x + frame.moon_illuminance.y + frame.moon_illuminance.z > 0.0f)
        e += host_sky_ambient(p, n, vec3(frame.moon_direction), vec3(frame.moon_illuminance));
#else
    BR_UNUSED(p);
#endif
    return e;
}

// Radiance of a ray that leaves the scene: the sky above the horizon, the ground below.
vec3 background_radiance(vec3 dir) {
    return dir.y >= 0.0f ? vec3(frame.sky_luminance) : vec3(frame.ground_luminance);
}

// Smooth end of a point light's influence at its range: (1 - (d/R)^4)^2.
float range_window(float dist, float range) {
    float x = dist / range;
    float x2 = x * x;
    float w = clamp(1.0f - x2 * x2, 0.0f, 1.0f);
    return w * w;
}

// Visibility of the cascades' light from a surface: shadowed by the cascades, and 0
// facing away from it.
float surface_cascade_visibility(vec3 p, vec3 n, float view_depth) {
    float n_dot_l = dot(n, vec3(frame.cascade_light));
    return n_dot_l > 0.0f ? cascade_visibility(p, n, view_depth) : 0.0f;
}

// Outgoing radiance of a Lambertian surface at p (normal n, albedo a) towards the camera.
vec3 shade_surface(vec3 p, vec3 n, vec3 albedo, float view_depth) {
    // The sun and the moon; the cascades and the media (the volumetric shadow volume: fog
    // volumes and height fog between the surface and the light) shadow the one they follow.
    float shadowed = surface_cascade_visibility(p, n, view_depth);
    if (shadowed > 0.0f) shadowed *= br_volumetric_shadow(p);
    bool moon_key = frame.cascade_light.w > 0.5f;
    vec3 l = vec3(frame.sun_direction);
    vec3 irradiance = host_sun_illuminance(p) * max(dot(n, l), 0.0f) * (moon_key ? 1.0f : shadowed);
    if (frame.moon_illuminance.x + frame.moon_illuminance.y + frame.moon_illuminance.z > 0.0f) {
        vec3 m = vec3(frame.moon_direction);
        irradiance += host_light_illuminance(p, m, vec3(frame.moon_illuminance)) *
                      max(dot(n, m), 0.0f) * (moon_key ? shadowed : 1.0f);
    }
    // Uniform sky over the upper hemisphere and ground over the lower: a plane tilted by
    // theta sees the view factor (1 + cos theta) / 2 of the sky and the rest of the ground,
    // so E = pi (L_sky (1 + n.y) + L_ground (1 - n.y)) / 2.
    irradiance += host_ambient_irradiance(p, n);
    for (uint i = 0u; i < frame.counts.y; ++i) {
        GpuPointLight light = br_point_light(i);
        vec3 to_light = vec3(light.position_range) - p;
        float dist = length(to_light);
        if (dist >= light.position_range.w || dist < 1e-4f) continue;
        vec3 dir = to_light / dist;
        float cos_i = dot(n, dir);
        if (cos_i <= 0.0f) continue;
        float visibility = 1.0f;
        if (light.intensity.w > 0.5f) {
            float offset = max(hit_epsilon(dist), 2e-3f) * 4.0f;
            visibility = segment_visibility(p + n * offset, dir, dist - offset, frame.counts.w);
        }
        irradiance += vec3(light.intensity) * (cos_i / (dist * dist)) *
                      range_window(dist, light.position_range.w) * visibility;
    }
    return albedo * BR_INV_PI * irradiance;
}
