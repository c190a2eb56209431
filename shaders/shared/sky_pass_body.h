// The sky pass's reading of the host's cascades for points in the air. A function *body*
// header (see scene_sdf_body.h); the includer defines
//   SkyConstants sky;                     the pass's constants
//   float br_cascade_texel(ivec3 texel);  stored light-axis height, layer = cascade

// Fraction of the cascades' light (the sun, or the moon at night) reaching the point p in
// the air: bilinear over the four cascade texels around it, the receiver moved a texel
// towards the light; lit outside every cascade and beyond a map's edge.
float sky_cascade_visibility(vec3 p) {
    float view_depth = dot(p - vec3(sky.camera_position), vec3(sky.camera_forward));
    uint cascade = cascade_for_view_depth(sky.cascade_far, view_depth);
    if (cascade >= 4u) return 1.0f;
    vec4 q = sky.cascade_matrix[cascade] * vec4(p.x, p.y, p.z, 1.0f);
    vec3 s = vec3(q) / q.w;
    float bias = sky.cascade_bias[cascade];
    // sign +1: larger stored depth is nearer the light (compare as heights towards it)
    float toward = bias >= 0.0f ? 1.0f : -1.0f;
    float h = toward * s.z + abs(bias);
    vec2 size = vec2(sky.cascade_map.x, sky.cascade_map.y);
    vec2 texel = (vec2(s.x, s.y) * 0.5f + vec2(0.5f)) * size - vec2(0.5f);
    vec2 base = floor(texel);
    vec2 f = texel - base;
    ivec2 max_texel = ivec2(size) - ivec2(1);
    float lit = 0.0f;
    for (int j = 0; j < 2; ++j) {
        for (int i = 0; i < 2; ++i) {
            ivec2 t = ivec2(int(base.x) + i, int(base.y) + j);
            float w = (i == 0 ? 1.0f - f.x : f.x) * (j == 0 ? 1.0f - f.y : f.y);
            bool inside = t.x >= 0 && t.y >= 0 && t.x <= max_texel.x && t.y <= max_texel.y;
            if (!inside || toward * br_cascade_texel(ivec3(t.x, t.y, int(cascade))) <= h) lit += w;
        }
    }
    return lit;
}
