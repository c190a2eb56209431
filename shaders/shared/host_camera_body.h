// The demo host's camera and shadow-cascade maths: camera rays through pixel centres,
// reverse-Z depth, motion vectors, and the sun's shadow cascades cast against the scene's
// distance field (as an engine would rasterise them).
//
// A function *body* header like scene_sdf_body.h, included after it; needs nothing more.

// Camera ray through a pixel centre (the jitter is inside the matrices).
void camera_ray(vec2 pixel, BR_OUT(vec3) origin, BR_OUT(vec3) dir) {
    vec2 ndc = (pixel + vec2(0.5f)) * vec2(frame.resolution.z, frame.resolution.w) * 2.0f -
               vec2(1.0f);
    // Reverse-Z: the near plane is at NDC depth 1.
    vec4 near_point = frame.inv_view_proj * vec4(ndc.x, ndc.y, 1.0f, 1.0f);
    origin = vec3(frame.camera_position);
    dir = normalize(vec3(near_point) / near_point.w - origin);
}

// Reverse-Z infinite depth: near / view-axis distance; 0 is the sky.
float device_depth_from_t(float t, vec3 dir) {
    if (t < 0.0f) return 0.0f;
    return frame.camera_position.w / max(t * dot(dir, vec3(frame.camera_forward)), 1e-6f);
}

vec2 clip_to_pixel(vec4 clip) {
    vec2 ndc = vec2(clip.x, clip.y) / clip.w;
    return (ndc * 0.5f + vec2(0.5f)) * vec2(frame.resolution.x, frame.resolution.y);
}

// Screen motion of a static world point (w = 1) or sky direction (w = 0), in pixels,
// current minus previous, without jitter.
vec2 motion_vector(vec4 world) {
    return clip_to_pixel(frame.view_proj_unjittered * world) -
           clip_to_pixel(frame.prev_view_proj_unjittered * world);
}

// Orthonormal basis of the shadow maps of the cascades' light (the sun, or the moon at
// night); `right` and `up` span the map's square.
void cascade_light_basis(BR_OUT(vec3) right, BR_OUT(vec3) up) {
    cascade_basis(vec3(frame.cascade_light), right, up);
}

// Shadow-cascade texel: cast from the top of the scene along -light; store the light-axis
// height dot(hit, light) of the first surface, or -BR_FAR_DISTANCE where nothing is hit.
float cascade_texel_height(uint cascade, ivec2 texel) {
    vec3 right, up;
    cascade_light_basis(right, up);
    vec3 l = vec3(frame.cascade_light);
    vec4 c = frame.cascade_center[cascade];
    float res = frame.cascade_params.x;
    vec2 uv = (vec2(texel) + vec2(0.5f)) / res * 2.0f - vec2(1.0f);
    vec3 p = vec3(c) + right * (uv.x * c.w) + up * (uv.y * c.w);
    float top = frame.cascade_params.y;
    vec3 origin = p + l * (top - dot(p, l));
    float t = trace_scene(origin, -l, 0.0f, frame.trace.x, frame.counts.w);
    return t < 0.0f ? -BR_FAR_DISTANCE : top - t;
}

uint cascade_for_depth(float view_depth) {
    return cascade_for_view_depth(frame.cascade_far, view_depth);
}

