// The composite (shared/composite.h) over the engine's colour, in place. Which layers the
// frame has is fixed per pipeline: composite_sky.comp, composite_fog.comp and
// composite_sky_fog.comp define BR_SKY_LAYER and / or BR_FOG_LAYER before including this.
#include "shared/composite.h"
layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba16f, set = 0, binding = 0) uniform image2D color;
#ifdef BR_SKY_LAYER
layout(rgba16f, set = 0, binding = 1) readonly uniform image2D sky_in_scatter;
layout(rgba16f, set = 0, binding = 2) readonly uniform image2D sky_transmittance;
#endif
#ifdef BR_FOG_LAYER
layout(rgba16f, set = 0, binding = 3) readonly uniform image2D fog_in_scatter;
layout(rgba16f, set = 0, binding = 4) readonly uniform image2D fog_transmittance;
#endif

void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(pixel, imageSize(color)))) return;
    vec4 engine = imageLoad(color, pixel);
    vec3 c = engine.rgb;
#ifdef BR_SKY_LAYER
    c = composite_layer(c, imageLoad(sky_in_scatter, pixel).rgb, imageLoad(sky_transmittance, pixel).rgb);
#endif
#ifdef BR_FOG_LAYER
    c = composite_layer(c, imageLoad(fog_in_scatter, pixel).rgb, imageLoad(fog_transmittance, pixel).rgb);
#endif
    imageStore(color, pixel, vec4(c, engine.a));  // the engine's alpha is its own
}
