// The sky pass's reading of the host's cascades for points in the air. A function *body*
// header (see scene_sdf_body.h); the includer defines
//   SkyConstants sky;                     the pass's constants
//   float br_cascade_texel(ivec3 texel);  stored light-axis height, layer = cascade

// Fraction of the cascades' light (the sun, or the moon at night) reaching the point p in
// the air: bilinear over the four cascade texels around it, with a texel of bias along the
// light; lit outside every cascade.
float sky_cascade_visibility(vec3 p) {
    float view_depth = dot(p - vec3(sky.camera_position), vec3(sky.camera_forward));
    uint cascade = cascade_for_view_depth(sky.cascade_far, view_depth);
    if (cascade >= 4u) return 1.0f;
    vec4 c = sky.cascade_center[cascade];
    float res = sky.cascade_params.x;
    vec3 l = vec3(sky.cascade_light);
    float h = dot(p, l) + 2.0f * c.w / res;
    vec2 texel = cascade_texel_coord(p, l, c, res);
    vec2 base = floor(texel);
    vec2 f = texel - base;
    int max_texel = int(res) - 1;
    float lit = 0.0f;
    for (int j = 0; j < 2; ++j) {
        for (int i = 0; i < 2; ++i) {
            ivec2 t = ivec2(int(base.x) + i, int(base.y) + j);
            float occluder = -1.0e30f;
            if (t.x >= 0 && t.y >= 0 && t.x <= max_texel && t.y <= max_texel)
                occluder = br_cascade_texel(ivec3(t.x, t.y, int(cascade)));
            float w = (i == 0 ? 1.0f - f.x : f.x) * (j == 0 ? 1.0f - f.y : f.y);
            lit += (occluder <= h ? 1.0f : 0.0f) * w;
        }
    }
    return lit;
}
