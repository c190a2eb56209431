#include "atmosphere/atmosphere_params.h"

#include <cmath>
#include <numbers>

namespace brume::atmosphere {

namespace {
double deg_to_rad(double deg) {
    return deg * std::numbers::pi / 180.0;
}
}  // namespace

shd::AtmosphereParams make_atmosphere_params(const AtmosphereDesc& a, const SunDesc& sun,
                                             const MoonDesc& moon) {
    shd::AtmosphereParams p{};
    const double R = a.bottom_radius_m, Rt = a.top_radius_m;
    const double H = std::sqrt((Rt - R) * (Rt + R));
    p.radii = glm::vec4(float(R), float(Rt), float(H), shd::BR_ATMOSPHERE_MU_S_MIN);
    p.rayleigh_scattering = glm::vec4(a.rayleigh_scattering, a.rayleigh_scale_height_m);
    p.mie_scattering = glm::vec4(a.mie_scattering, a.mie_scale_height_m);
    p.mie_extinction = glm::vec4(a.mie_extinction, a.mie_g);
    p.ozone_absorption = glm::vec4(a.ozone_absorption, 0.0f);
    p.ozone_profile = glm::vec4(a.ozone_peak_altitude_m, a.ozone_half_width_m, 0.0f, 0.0f);
    p.ground_albedo = glm::vec4(a.ground_albedo, 0.0f);
    p.light_disks = glm::vec4(float(deg_to_rad(sun.angular_radius_deg)),
                              float(deg_to_rad(moon.angular_radius_deg)), 0.0f, 0.0f);
    p.scene = glm::vec4(a.origin_altitude_m, 0.0f, 0.0f, 0.0f);
    p.transmittance_lut =
        glm::vec4(float(shd::BR_TRANSMITTANCE_LUT_WIDTH), float(shd::BR_TRANSMITTANCE_LUT_HEIGHT),
                  float(shd::BR_MULTIPLE_SCATTERING_LUT_SIZE), 0.0f);
    p.scattering_lut =
        glm::vec4(float(shd::BR_SCATTERING_LUT_MU_S_SIZE), float(shd::BR_SCATTERING_LUT_MU_SIZE),
                  float(shd::BR_SCATTERING_LUT_R_SIZE), 0.0f);
    return p;
}

}  // namespace brume::atmosphere
