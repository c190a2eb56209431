// The atmosphere's GPU parameter block filled from its description (the runtime half of
// the atmosphere's CPU code; the double-precision model of atmosphere_model.h is the
// tests' and the reference's).
#pragma once

#include "brume/scene.h"
#include "shared/atmosphere.h"

namespace brume::atmosphere {

// The description's coefficients, H = sqrt(R_t^2 - R^2) (in double, then rounded), the
// light disks' angular radii in radians, the default LUT sizes of atmosphere.h and
// mu_s_min = cos(102 deg).
shd::AtmosphereParams make_atmosphere_params(const AtmosphereDesc& atmosphere, const SunDesc& sun,
                                             const MoonDesc& moon = MoonDesc{});

}  // namespace brume::atmosphere
