// Device depth in the host's convention -> Brume's own. Brume's passes read reverse-Z
// infinite depth, d_brume = near / view_depth (1 at the near plane, 0 where there is no
// surface); an engine may hand it reverse-Z finite or forward-Z depth. For any perspective
// projection with clip.z = A view_z + B and clip.w = -view_z, device depth d gives
// view_depth = B / (d + A), so d_brume = near (d + A) / B: an affine map, exact for
// reverse-Z infinite (scale 1, offset 0). The clear value (no surface) maps to 0.
#ifndef BRUME_SHARED_DEPTH_CONVENTION_H
#define BRUME_SHARED_DEPTH_CONVENTION_H

#include "shared/common.h"

BR_NAMESPACE_BEGIN

struct DepthConversion {
    vec4 params;  // x scale near / B, y offset near A / B, z the clear value (no surface), w unused
    uvec4 size;   // width, height of the depth image; zw unused
};
BR_STATIC_ASSERT_SIZE(DepthConversion, 32);

BR_INLINE float brume_depth_from_host(DepthConversion c, float d) {
    if (d == c.params.z) return 0.0f;
    return max(d * c.params.x + c.params.y, 0.0f);
}

BR_NAMESPACE_END

#endif
