// The sun's shadow cascades as Brume reads them: each cascade is a square of half size w
// centred on c, in the plane orthogonal to the sun direction l, holding per texel the
// sun-axis height dot(x, l) of the first surface along -l. Pure maths, shared by the host
// (which makes and reads them) and the volumetric passes (which read them).
#ifndef BRUME_SHARED_SHADOW_CASCADES_H
#define BRUME_SHARED_SHADOW_CASCADES_H

#include "shared/common.h"

BR_NAMESPACE_BEGIN

// Orthonormal basis of the cascades' squares; `right` and `up` span them.
BR_INLINE void cascade_basis(vec3 l, BR_OUT(vec3) right, BR_OUT(vec3) up) {
    vec3 ref = abs(l.y) > 0.99f ? vec3(1.0f, 0.0f, 0.0f) : vec3(0.0f, 1.0f, 0.0f);
    right = normalize(cross(ref, l));
    up = cross(l, right);
}

// Continuous texel coordinate of p in the cascade (centre xyz, half size w) of `res`
// texels a side (texel centres at integers).
BR_INLINE vec2 cascade_texel_coord(vec3 p, vec3 l, vec4 cascade, float res) {
    vec3 right;
    vec3 up;
    cascade_basis(l, right, up);
    vec3 d = p - vec3(cascade);
    return (vec2(dot(d, right), dot(d, up)) / cascade.w * 0.5f + vec2(0.5f)) * res - vec2(0.5f);
}

// The cascade (centre xyz, half size w) as a world -> clip matrix of the kind an engine
// hands Brume: x, y in [-1, 1] across the square, z the light-axis height dot(p, l) that
// the map stores (larger is nearer the light), w 1.
BR_INLINE mat4 cascade_world_to_clip(vec3 l, vec4 cascade) {
    vec3 right;
    vec3 up;
    cascade_basis(l, right, up);
    float inv = 1.0f / cascade.w;
    vec3 c = vec3(cascade);
    return mat4(vec4(right.x * inv, up.x * inv, l.x, 0.0f), vec4(right.y * inv, up.y * inv, l.y, 0.0f),
                vec4(right.z * inv, up.z * inv, l.z, 0.0f),
                vec4(-dot(right, c) * inv, -dot(up, c) * inv, 0.0f, 1.0f));
}

// The first cascade whose far distance covers view_depth (4 when none does).
BR_INLINE uint cascade_for_view_depth(vec4 cascade_far, float view_depth) {
    for (uint i = 0u; i < 4u; ++i)
        if (view_depth <= cascade_far[i]) return i;
    return 4u;
}

BR_NAMESPACE_END

#endif
