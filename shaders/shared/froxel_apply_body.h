// The apply pass's lookup of the integrated volume, shared with its CPU reference. The
// includer has `FroxelConstants froxel` and defines
//   void br_integrated(vec3 uvw, out vec3 L, out vec3 T);   trilinear, clamped to the edge

// Trilinear lookup at slice coordinate z01: texel k holds the value at the far end of
// slice k, i.e. at z01 = (k + 1) / D; before the first slice's end the value is blended
// from the camera's (nothing gathered: L = 0, T = 1).
void froxel_lookup_trilinear(vec2 uv, float z01, BR_OUT(vec3) L, BR_OUT(vec3) T) {
    float D = float(froxel.grid.z);
    float k = z01 * D - 1.0f;  // continuous texel index
    br_integrated(vec3(uv.x, uv.y, (max(k, 0.0f) + 0.5f) / D), L, T);
    if (k < 0.0f) {
        float a = k + 1.0f;  // in [0, 1): fraction of the first slice
        L = L * a;
        T = mix(vec3(1.0f), T, a);
    }
}

// The volume seen by the host pixel centre `pixel` (in pixels) at device depth
// `device_depth`: cubic B-spline across the froxel columns (Sigg and Hadwiger's four
// bilinear taps), linear in depth.
void froxel_lookup(vec2 pixel, float device_depth, BR_OUT(vec3) L, BR_OUT(vec3) T) {
    // Within a slice, blend its two ends linearly in depth, not in the slice coordinate
    // (the optical depth grows linearly with depth there; the slice coordinate is
    // logarithmic in it).
    float depth = froxel_scene_depth(froxel, pixel, device_depth);
    float D = float(froxel.grid.z);
    float slice = min(floor(clamp(froxel_z01_from_depth(froxel.depth, depth), 0.0f, 1.0f) * D), D - 1.0f);
    float d0 = froxel_slice_depth(froxel, slice / D);
    float d1 = froxel_slice_depth(froxel, (slice + 1.0f) / D);
    float z01 = (slice + clamp((depth - d0) / max(d1 - d0, 1e-6f), 0.0f, 1.0f)) / D;
    vec2 size = vec2(float(froxel.grid.x), float(froxel.grid.y));
    vec2 x = pixel / float(froxel.grid.w) - vec2(0.5f);  // in froxel texels, centres at integers
    vec2 i = floor(x);
    vec2 f = x - i;
    vec2 f2 = f * f;
    vec2 f3 = f2 * f;
    vec2 w0 = (vec2(1.0f) - 3.0f * f + 3.0f * f2 - f3) / 6.0f;
    vec2 w1 = (vec2(4.0f) - 6.0f * f2 + 3.0f * f3) / 6.0f;
    vec2 w2 = (vec2(1.0f) + 3.0f * f + 3.0f * f2 - 3.0f * f3) / 6.0f;
    vec2 w3 = f3 / 6.0f;
    vec2 g0 = w0 + w1;
    vec2 g1 = w2 + w3;
    vec2 h0 = (i - vec2(1.0f) + w1 / g0 + vec2(0.5f)) / size;
    vec2 h1 = (i + vec2(1.0f) + w3 / g1 + vec2(0.5f)) / size;
    vec3 L00;
    vec3 T00;
    vec3 L10;
    vec3 T10;
    vec3 L01;
    vec3 T01;
    vec3 L11;
    vec3 T11;
    froxel_lookup_trilinear(vec2(h0.x, h0.y), z01, L00, T00);
    froxel_lookup_trilinear(vec2(h1.x, h0.y), z01, L10, T10);
    froxel_lookup_trilinear(vec2(h0.x, h1.y), z01, L01, T01);
    froxel_lookup_trilinear(vec2(h1.x, h1.y), z01, L11, T11);
    L = g0.y * (g0.x * L00 + g1.x * L10) + g1.y * (g0.x * L01 + g1.x * L11);
    T = g0.y * (g0.x * T00 + g1.x * T10) + g1.y * (g0.x * T01 + g1.x * T11);
}
