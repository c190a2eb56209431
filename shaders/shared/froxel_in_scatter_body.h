// The in-scatter & extinction pass's work for one froxel, shared with its CPU reference.
// A function body header; the includer has `FroxelConstants froxel` and `SkyConstants sky`
// (the directional lights and which one the cascades follow), and with BR_FROXEL_ATMOSPHERE
// the atmosphere's body (atmosphere_lut_body.h with the multiple-scattering and
// sky-irradiance tables) and `AtmosphereParams br_atmosphere()`.

#include "shared/froxel_light_body.h"

// At p seen along view_dir, from the populate pass's media, radiance and phase there
// (froxel_in_scatter: at froxel f's centre): in_scatter = (all in-scatter
// per metre) / (RGB extinction), pre-exposed; extinction = RGB extinction (media plus, with
// an atmosphere, its Rayleigh, Mie and ozone) x BR_FROXEL_MEDIA_SCALE. At the froxel's
// centre: the directional lights' phase depends on the view angle, and nothing of this
// pass is accumulated over frames (it would smear as the camera turns).
void froxel_in_scatter_at(vec3 p, vec3 view_dir, vec4 media, vec4 radiance, vec3 phase,
                          BR_OUT(vec4) in_scatter, BR_OUT(vec4) extinction) {
    vec3 sigma_s = vec3(media) * (1.0f / BR_FROXEL_MEDIA_SCALE);
    float sigma_t = media.w * (1.0f / BR_FROXEL_MEDIA_SCALE);
    float visibility = radiance.w;
    bool moon_key = sky.cascade_light.w > 0.5f;
    bool moon = sky.moon_illuminance.x + sky.moon_illuminance.y + sky.moon_illuminance.z > 0.0f;
    vec3 S = vec3(radiance) * (sigma_t / froxel.exposure.x);
    // The directional lights reach p past the cascades and through the media: the one the
    // cascades follow by the populate's visibility (the cascades times the volumetric
    // shadow volume, which holds the fog volumes, the voxel fog and the height fog's closed
    // form, averaged over the froxel's media), the other through the height fog alone
    // (closed form).
    vec3 l = vec3(sky.sun_direction);
    float sun_fog = moon_key ? froxel_height_fog_transmittance(froxel, p, l, 1.0e5f) : 1.0f;
    S += sigma_s * froxel_light_illuminance(p, l, vec3(sky.sun_illuminance)) *
         (dual_hg_phase(dot(view_dir, l), phase.x, phase.y, phase.z) * (moon_key ? 1.0f : visibility) * sun_fog);
    vec3 m = vec3(sky.moon_direction);
    float moon_fog = moon_key ? 1.0f : froxel_height_fog_transmittance(froxel, p, m, 1.0e5f);
    if (moon)
        S += sigma_s * froxel_light_illuminance(p, m, vec3(sky.moon_illuminance)) *
             (dual_hg_phase(dot(view_dir, m), phase.x, phase.y, phase.z) * (moon_key ? visibility : 1.0f) *
              moon_fog);
    vec3 sigma_t_rgb = vec3(sigma_t);
#ifdef BR_FROXEL_ATMOSPHERE
    // Aerial perspective: the air's own scattering and extinction, the same maths and
    // coefficients as the tables.
    AtmosphereParams atm = br_atmosphere();
    vec3 air_extinction;
    S += atmosphere_in_scatter_at(atm, p, view_dir, l, vec3(sky.sun_illuminance),
                                  (moon_key ? 1.0f : visibility) * sun_fog, air_extinction);
    if (moon) {
        vec3 unused;
        S += atmosphere_in_scatter_at(atm, p, view_dir, m, vec3(sky.moon_illuminance),
                                      (moon_key ? visibility : 1.0f) * moon_fog, unused);
    }
    sigma_t_rgb += air_extinction;
    S += sigma_s * froxel_sky_ambient(p, view_dir, phase);
#endif
    vec3 over_t = vec3(0.0f);
    for (int c = 0; c < 3; ++c) over_t[c] = sigma_t_rgb[c] > 0.0f ? S[c] / sigma_t_rgb[c] : 0.0f;
    in_scatter = froxel_sanitize(vec4(over_t * froxel.exposure.x, 0.0f));
    extinction = froxel_sanitize(vec4(sigma_t_rgb * BR_FROXEL_MEDIA_SCALE, 0.0f));
}

void froxel_in_scatter(ivec3 f, vec4 media, vec4 radiance, vec3 phase, BR_OUT(vec4) in_scatter,
                       BR_OUT(vec4) extinction) {
    vec3 p = froxel_world_position(froxel, vec3(f) + vec3(0.5f));
    froxel_in_scatter_at(p, normalize(p - vec3(froxel.camera_position)), media, radiance, phase, in_scatter,
                         extinction);
}
