// The composite: the one place the engine's colour changes. Each of Brume's layers holds,
// per pixel, the light it adds in front of what lies behind it (L, pre-exposed like the
// colour) and the transmittance through it (T); applied from the farthest to the nearest,
// colour' = colour T + L for each. The layers, far to near: the sky (the air beyond the
// froxel volume, or the sky itself with T = 0 where no surface is), then the fog (the
// froxel volume, and the passes that later add to its layer).
#ifndef BRUME_SHARED_COMPOSITE_H
#define BRUME_SHARED_COMPOSITE_H

#include "shared/common.h"

BR_NAMESPACE_BEGIN

// One layer over what lies behind it. The half-float colour target saturates at its
// largest value rather than overflowing to Inf.
BR_INLINE vec3 composite_layer(vec3 behind, vec3 in_scatter, vec3 transmittance) {
    return min(behind * transmittance + in_scatter, vec3(65504.0f));
}

BR_NAMESPACE_END

#endif
