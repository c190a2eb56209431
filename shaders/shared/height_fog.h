// Exponential height fog, shared by the compute shaders and the CPU.
//
// Extinction sigma_t(h) = a exp(-b (h - h0)): a is the extinction (1/m) at the reference
// height h0 (m, world y), b the falloff (1/m; b > 0 thins upwards, b = 0 is constant fog).
// Along p(t) = o + t dir (dir unit) the exponent is linear in t, so the optical depth over
// [0, L] has the closed form
//   tau = a exp(-b (o.y - h0)) L (1 - exp(-x)) / x,   x = b dir.y L,
// whose x -> 0 limit (horizontal rays, b = 0, L = 0) is a exp(-b (o.y - h0)) L.
#ifndef BRUME_SHARED_HEIGHT_FOG_H
#define BRUME_SHARED_HEIGHT_FOG_H

#include "shared/common.h"
#include "shared/integration.h"

BR_NAMESPACE_BEGIN

// Extinction of the fog at height h.
BR_INLINE float height_fog_density(float h, float a, float b, float h0) {
    return a * exp(-b * (h - h0));
}

// Optical depth from o along the unit direction dir over the length L. Where the fog is
// denser than a float holds (deep below h0, where exp(z0) overflows) the answer is the
// largest float, opaque, never Inf - Inf = NaN.
BR_INLINE float height_fog_optical_depth(vec3 o, vec3 dir, float L, float a, float b, float h0) {
    if (!(a > 0.0f) || !(L > 0.0f)) return 0.0f;
    float x = b * dir.y * L;     // exponent drop over the ray
    float z0 = -b * (o.y - h0);  // log(sigma_t(o.y) / a)
    float tau;
    // Near-horizontal rays, thin layers, b = 0: the series of (1 - exp(-x)) / x (to x^7,
    // truncation < 1.1e-8 relative for |x| < 0.5, well inside float) avoids the 0 / 0.
    if (abs(x) < 0.5f) {
        tau = a * exp(z0) * L * br_one_minus_exp_over_x(x);
    } else {
        // Otherwise the difference of the densities at both ends, a L (e^z0 - e^(z0 - x)) / x:
        // factoring e^z0 out would overflow exp(-x) on long downward rays from high up even
        // when the fog along the ray is finite.
        tau = a * L * (exp(z0) - exp(z0 - x)) / x;
    }
    return tau <= 3.0e38f ? tau : 3.0e38f;  // NaN fails the test too
}

// Transmittance exp(-tau) along the same ray.
BR_INLINE float height_fog_transmittance(vec3 o, vec3 dir, float L, float a, float b, float h0) {
    return exp(-height_fog_optical_depth(o, dir, L, a, b, h0));
}

BR_NAMESPACE_END

#endif
