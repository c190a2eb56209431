// Block compression maths shared by the bake's C++ encoders (src/assets/block_encode.cpp),
// the world volume's GPU encoders (shaders/voxel/compress_*.comp) and the decoders
// (src/voxel/block_decode.cpp): endpoint expansion, palettes, the BC1 scalar weights,
// index selection and the endpoint searches. docs/block_compression.md has the formats and
// the precision each encoder reaches.
//
// A block is 4x4 texels, texel i at (i % 4, i / 4). Blocks are returned packed the way they
// sit in memory, little-endian: a BC1 or BC4 block as uvec2 (bytes 0-3, 4-7), a BC3 or BC5
// block as uvec4.
//
// Decoding. The Vulkan specification ("Block-Compressed Image Formats") defines the
// interpolants as real numbers: (2 e0 + e1) / 3 and so on. An 8-bit result must round them,
// and implementations differ (Giesen 2021). Brume's 8-bit decoders (BC1, BC3) are the one
// lavapipe runs (Mesa's 8-bit lerp, measured: tests/compress/block_decode_gpu_test.cpp):
//   BC1 endpoints expand by bit replication (r << 3 | r >> 2);
//   an interpolant at k / n of the way from e0 to e1 is ((256 - w) e0 + w e1) >> 8 with the
//   8-bit weight w = floor(255 k / n) (85, 170 for thirds; 36 .. 218 for sevenths);
//   the three-colour BC1 midpoint is (e0 + e1 + 1) >> 1.
// The result is within 2.85 8-bit steps of the real value (1.6 measured). BC4 / BC5 decode
// to float at the specification's real value (bc4_palette); lavapipe returns
// bc4_palette_u8 / 255.
#ifndef BRUME_SHARED_BLOCK_COMPRESSION_H
#define BRUME_SHARED_BLOCK_COMPRESSION_H

#include "shared/common.h"

// GLSL `precise` (SPIR-V NoContraction): a driver may otherwise fuse a multiply and an add
// into one rounding, which C++ on baseline x86-64 never does; the scalar encoding's search
// compares values a few ulps apart, so its arithmetic must round the same on both sides.
#ifdef __cplusplus
#define BC_PRECISE
#else
#define BC_PRECISE precise
#endif
// The search loops stay loops on the GPU: unrolled, their bodies would multiply the shader's
// size for no gain (GL_EXT_control_flow_attributes). Not on the short palette loops: lavapipe
// (Mesa 22.3) miscompiled [[dont_unroll]] on bc1_scalar_index's four-entry loop.
#ifdef __cplusplus
#define BC_DONT_UNROLL
#else
#define BC_DONT_UNROLL [[dont_unroll]]
#endif

BR_NAMESPACE_BEGIN

// The BC1 scalar encoding (Malan, "BCn compression tricks"): a scalar in [0,1] is
// dot(rgb_unorm, BC1_SCALAR_WEIGHTS). R is coarse, G spans one R step and B one G step, so
// an endpoint carries about 16 bits; the weights sum to 1 so white decodes to 1.
BR_CONST vec3 BC1_SCALAR_WEIGHTS = vec3(0.96414679f, 0.03518212f, 0.00067109f);

// An encoder's input value in [0,1]; NaN reads as 0 (a comparison with NaN is false).
BR_INLINE float bc_unit(float x) { return x >= 0.0f ? min(x, 1.0f) : 0.0f; }

// floor of x >= 0 by truncation: a conversion the CPU vectorises (floor is a library call on
// baseline x86-64) and the GPU does in one instruction.
BR_INLINE float bc_floor_pos(float x) { return float(int(x)); }

// --- Endpoints and palettes ----------------------------------------------------------------

BR_INLINE uint bc_expand5(uint v) { return (v << 3u) | (v >> 2u); }
BR_INLINE uint bc_expand6(uint v) { return (v << 2u) | (v >> 4u); }

// A 5:6:5 endpoint (R in the top bits) as 8-bit RGB.
BR_INLINE uvec3 bc1_endpoint_rgb8(uint c) {
    return uvec3(bc_expand5((c >> 11u) & 31u), bc_expand6((c >> 5u) & 63u), bc_expand5(c & 31u));
}

BR_INLINE uint bc1_pack565(uvec3 q) { return (q.x << 11u) | (q.y << 5u) | q.z; }

// An 8-bit interpolant k / n of the way from a to b, as the decoder rounds it (see above).
BR_INLINE uint bc_lerp8(uint a, uint b, uint k, uint n) {
    uint w = 255u * k / n;
    return ((256u - w) * a + w * b) >> 8u;
}
BR_INLINE uvec3 bc_lerp8(uvec3 a, uvec3 b, uint k, uint n) {
    uint w = 255u * k / n;
    return ((256u - w) * a + w * b) >> 8u;
}

// Palette entry i (0..3) of a BC1 block, 8-bit RGB, as the decoder rounds it; four: the
// four-colour mode (c0 > c1, or any BC3 colour block). Index 3 of the three-colour mode is
// black (transparent in BC1 RGBA).
BR_INLINE uvec3 bc1_palette_rgb8(uvec3 e0, uvec3 e1, uint i, bool four) {
    if (i == 0u) return e0;
    if (i == 1u) return e1;
    if (four) return bc_lerp8(e0, e1, i - 1u, 3u);
    return i == 2u ? (e0 + e1 + 1u) >> 1u : uvec3(0u);
}

// The same entry at the specification's real value (8-bit units).
BR_INLINE vec3 bc1_palette_real(uvec3 e0, uvec3 e1, uint i, bool four) {
    if (i == 0u) return vec3(e0);
    if (i == 1u) return vec3(e1);
    // integer sums are exact; one division rounds
    if (four) return vec3(i == 2u ? 2u * e0 + e1 : e0 + 2u * e1) / 3.0f;
    return i == 2u ? vec3(e0 + e1) * 0.5f : vec3(0.0f);
}

// The scalar a BC1 colour encodes (BC1 scalar encoding), from 8-bit RGB.
BR_INLINE float bc1_scalar_of_rgb8(uvec3 rgb8) {
    BC_PRECISE vec3 w = vec3(rgb8) * (1.0f / 255.0f) * BC1_SCALAR_WEIGHTS;
    BC_PRECISE float s = (w.x + w.y) + w.z;
    return s;
}

// The scalar of a colour at the specification's real palette value (8-bit units, float).
BR_INLINE float bc1_scalar_of_real(vec3 rgb) {
    BC_PRECISE vec3 w = rgb * (1.0f / 255.0f) * BC1_SCALAR_WEIGHTS;
    BC_PRECISE float s = (w.x + w.y) + w.z;
    return s;
}

// BC4 palette entry i (0..7) in 8-bit units, the specification's real value.
BR_INLINE float bc4_palette(uint r0, uint r1, uint i) {
    if (i == 0u) return float(r0);
    if (i == 1u) return float(r1);
    if (r0 > r1) return float((8u - i) * r0 + (i - 1u) * r1) / 7.0f;
    if (i == 6u) return 0.0f;
    if (i == 7u) return 255.0f;
    return float((6u - i) * r0 + (i - 1u) * r1) / 5.0f;
}

// The same entry as the 8-bit decoder rounds it (lavapipe; BC3's alpha).
BR_INLINE uint bc4_palette_u8(uint r0, uint r1, uint i) {
    if (i == 0u) return r0;
    if (i == 1u) return r1;
    if (r0 > r1) return bc_lerp8(r0, r1, i - 1u, 7u);
    if (i == 6u) return 0u;
    if (i == 7u) return 255u;
    return bc_lerp8(r0, r1, i - 1u, 5u);
}

// --- BC4 --------------------------------------------------------------------------------
// Index selection is arithmetic: the specification's interpolants are evenly spaced, so the
// nearest one to v is the rounded position of v along the segment (no search over the 8).

// Best index of v (8-bit units) for endpoints (r0, r1); writes the squared error.
BR_INLINE uint bc4_index(float v, uint r0, uint r1, BR_OUT(float) err) {
    float a = float(r0), b = float(r1);
    if (r0 > r1) {  // eight values: position j = 0 (r1) .. 7 (r0) in sevenths
        float j = bc_floor_pos(clamp((v - b) * (7.0f / (a - b)) + 0.5f, 0.0f, 7.0f));
        float p = (j * a + (7.0f - j) * b) / 7.0f;
        err = (v - p) * (v - p);
        uint ji = uint(j);
        return ji == 7u ? 0u : (ji == 0u ? 1u : 8u - ji);
    }
    // six values between r0 and r1 (fifths), plus 0 and 255
    float j = a == b ? 0.0f : bc_floor_pos(clamp((v - a) * (5.0f / (b - a)) + 0.5f, 0.0f, 5.0f));
    float p = ((5.0f - j) * a + j * b) / 5.0f;
    uint ji = uint(j);
    uint best = ji == 0u ? 0u : (ji == 5u ? 1u : ji + 1u);
    err = (v - p) * (v - p);
    if (v * v < err) {
        err = v * v;
        best = 6u;
    }
    if ((255.0f - v) * (255.0f - v) < err) {
        err = (255.0f - v) * (255.0f - v);
        best = 7u;
    }
    return best;
}

// The sum of 16 values in a fixed pairwise order (vectorisable, and the same order on the
// CPU and the GPU).
BR_INLINE float bc_sum16(float e[16]) {
    vec4 q = (vec4(e[0], e[1], e[2], e[3]) + vec4(e[4], e[5], e[6], e[7])) +
             (vec4(e[8], e[9], e[10], e[11]) + vec4(e[12], e[13], e[14], e[15]));
    return (q.x + q.y) + (q.z + q.w);
}

// Squared error of endpoints (r0, r1) over a block (8-bit units). Branch-free per texel
// (the same nearest-interpolant rule as bc4_index) so that the loop vectorises.
BR_INLINE float bc4_cost(float v[16], uint r0, uint r1) {
    float a = float(r0), b = float(r1);
    float e[16];
    if (r0 > r1) {
        float s = 7.0f / (a - b), step = (a - b) / 7.0f;
        for (uint i = 0u; i < 16u; ++i) {
            float x = (v[i] - b) * s + 0.5f;
            float j = bc_floor_pos(clamp(x, 0.0f, 7.0f));
            float d = v[i] - (b + j * step);
            float d2 = d * d;
            e[i] = d2;
        }
        return bc_sum16(e);
    }
    float s = a == b ? 0.0f : 5.0f / (b - a), step = (b - a) / 5.0f;
    for (uint i = 0u; i < 16u; ++i) {
        float x = (v[i] - a) * s + 0.5f;
        float j = bc_floor_pos(clamp(x, 0.0f, 5.0f));
        float d = v[i] - (a + j * step);
        float d2 = d * d;
        float lo2 = v[i] * v[i];
        float hi2 = (255.0f - v[i]) * (255.0f - v[i]);
        e[i] = min(d2, min(lo2, hi2));
    }
    return bc_sum16(e);
}

// The packed block for endpoints (r0, r1): bytes r0, r1, then 16 three-bit indices.
BR_INLINE uvec2 bc4_pack(float v[16], uint r0, uint r1) {
    uvec2 block = uvec2(r0 | (r1 << 8u), 0u);
    for (uint i = 0u; i < 16u; ++i) {
        float e;
        uint bit = 16u + 3u * i;
        uint k = bc4_index(v[i], r0, r1, e);
        if (bit < 32u) block.x |= k << bit;
        if (bit + 3u > 32u) block.y |= bit >= 32u ? k << (bit - 32u) : k >> (32u - bit);
    }
    return block;
}

// Least-squares endpoints for the positions the texels take with (r0, r1) along their
// segment (sevenths, or fifths in the six-value mode, where texels at the exact 0 and 255
// are left out). Returns (r0, r1) unrounded; (-1, -1) when undetermined.
BR_INLINE vec2 bc4_least_squares(float v[16], uint r0, uint r1) {
    float aa = 0.0f, ab = 0.0f, bb = 0.0f, av = 0.0f, bv = 0.0f;
    bool mode8 = r0 > r1;
    float n = mode8 ? 7.0f : 5.0f;
    for (uint i = 0u; i < 16u; ++i) {
        float e;
        uint k = bc4_index(v[i], r0, r1, e);
        if (k >= 6u && !mode8) continue;
        // the position of code k from r0 (0) to r1 (1)
        float w = k == 0u ? 0.0f : (k == 1u ? 1.0f : float(k - 1u) / n);
        aa += (1.0f - w) * (1.0f - w);
        ab += w * (1.0f - w);
        bb += w * w;
        av += (1.0f - w) * v[i];
        bv += w * v[i];
    }
    float det = aa * bb - ab * ab;
    if (abs(det) < 1e-6f) return vec2(-1.0f);
    vec2 r = vec2((av * bb - bv * ab) / det, (bv * aa - av * ab) / det);
    return r;
}

BR_INLINE uint bc4_endpoint(float x) { return uint(clamp(x + 0.5f, 0.0f, 255.0f)); }

// Best pair in a window around (r0, r1): r0 within +-radius0, r1 within +-radius1; mode8
// keeps r0 > r1, else r0 <= r1. best = (r0, r1, cost bits).
BR_INLINE uvec3 bc4_window(float v[16], uint r0, uint r1, int radius0, int radius1, bool mode8,
                           uvec3 best) {
    BC_DONT_UNROLL
    for (int d0 = -radius0; d0 <= radius0; ++d0) {
        BC_DONT_UNROLL
        for (int d1 = -radius1; d1 <= radius1; ++d1) {
            int a = int(r0) + d0, b = int(r1) + d1;
            if (a < 0 || b < 0 || a > 255 || b > 255) continue;
            if (mode8 ? a <= b : a > b) continue;
            float c = bc4_cost(v, uint(a), uint(b));
            if (c < uintBitsToFloat(best.z)) best = uvec3(uint(a), uint(b), floatBitsToUint(c));
        }
    }
    return best;
}

// Least-squares refinement from `start` in its mode, then a +-1 window, until it settles.
BR_INLINE uvec3 bc4_refine(float v[16], uvec2 start, uvec3 best) {
    bool mode8 = start.x > start.y;
    uvec2 at = start;
    BC_DONT_UNROLL
    for (uint it = 0u; it < 3u; ++it) {
        vec2 ls = bc4_least_squares(v, at.x, at.y);
        if (ls.x < 0.0f) break;
        uint a = bc4_endpoint(ls.x), b = bc4_endpoint(ls.y);
        if (mode8 ? a <= b : a > b) break;
        uvec3 before = best;
        best = bc4_window(v, a, b, 1, 1, mode8, best);
        if (best == before) break;
        at = uvec2(best.x, best.y);
    }
    return best;
}

// Coordinate descent from best (in its mode): each endpoint swept +-4 with the other fixed,
// alternately, until neither moves (noisy blocks whose optimum lies beyond the least-squares
// fit's +-1).
BR_INLINE uvec3 bc4_descend(float v[16], uvec3 best) {
    bool mode8 = best.x > best.y;
    BC_DONT_UNROLL
    for (uint it = 0u; it < 4u; ++it) {
        uvec3 before = best;
        best = bc4_window(v, best.x, best.y, 4, 0, mode8, best);
        best = bc4_window(v, best.x, best.y, 0, 4, mode8, best);
        if (best == before) break;
    }
    return best;
}

// BC4 encoder, both palettes. Eight values: a window around the extremes with the upper
// endpoint swept +-4 (smooth fields whose values fall between the levels of the tight fit
// often settle on a wider range), least-squares refinement against the specification's
// interpolants, then coordinate descent. Six values, when the block holds an exact 0 or 255:
// the same from two starts. Values in 8-bit units (0..255).
BR_INLINE uvec2 bc4_encode_block(float v[16]) {
    float lo = 255.0f, hi = 0.0f, ilo = 255.0f, ihi = 0.0f;
    for (uint i = 0u; i < 16u; ++i) {
        lo = min(lo, v[i]);
        hi = max(hi, v[i]);
        if (v[i] > 0.5f && v[i] < 254.5f) {  // the six-value palette holds 0 and 255 exactly
            ilo = min(ilo, v[i]);
            ihi = max(ihi, v[i]);
        }
    }
    uint qlo = bc4_endpoint(lo), qhi = bc4_endpoint(hi);
    // a constant block on the 8-bit grid is exact with one endpoint (six-value mode, index 0)
    uvec3 best = uvec3(qlo, qlo, floatBitsToUint(bc4_cost(v, qlo, qlo)));
    if (uintBitsToFloat(best.z) == 0.0f) return bc4_pack(v, qlo, qlo);
    // eight values (r0 > r1): around the extremes, the hi end swept wider
    uint a = max(qhi, min(qlo + 1u, 255u)), b = min(qlo, a - 1u);
    best = bc4_window(v, a, b, 4, 1, true, best);
    best = bc4_refine(v, uvec2(best.x, best.y), best);
    if (best.x > best.y) best = bc4_descend(v, best);
    // six values between the interior extremes, 0 and 255 taken exactly: worth a search only
    // when the block holds texels at 0 or 255 (otherwise its six levels lose to eight)
    if (ilo <= ihi && (lo <= 0.5f || hi >= 254.5f)) {
        // from the interior extremes, and from the extremes of the texels an eighth of the way
        // in from 0 and 255 (those outside may round to the exact 0 and 255 instead)
        float cut_lo = 0.125f * ihi, cut_hi = 255.0f - 0.125f * (255.0f - ilo);
        float jlo = 255.0f, jhi = 0.0f;
        for (uint i = 0u; i < 16u; ++i) {
            if (v[i] >= cut_lo && v[i] <= cut_hi) {
                jlo = min(jlo, v[i]);
                jhi = max(jhi, v[i]);
            }
        }
        BC_DONT_UNROLL
        for (uint start = 0u; start < 2u; ++start) {
            if (start == 1u && (jlo > jhi || (jlo == ilo && jhi == ihi))) break;
            uint a6 = bc4_endpoint(start == 0u ? ilo : jlo);
            uint b6 = bc4_endpoint(start == 0u ? ihi : jhi);
            uvec3 six = bc4_window(v, a6, b6, 1, 1, false, uvec3(0u, 0u, floatBitsToUint(1e30f)));
            six = bc4_refine(v, uvec2(six.x, six.y), six);
            six = bc4_descend(v, six);
            if (uintBitsToFloat(six.z) < uintBitsToFloat(best.z)) best = six;
        }
    }
    return bc4_pack(v, best.x, best.y);
}

// BC4, fast: the block's extremes as the eight-value endpoints and the nearest interpolant
// per texel, two passes over the block (what stb_dxt's BC4 does, with the exact nearest
// index instead of its threshold approximation): for runtime compression, previews and
// bakes that trade ~2 dB for ~40x the speed of bc4_encode_block. Values in 8-bit units.
BR_INLINE uvec2 bc4_encode_block_fast(float v[16]) {
    float lo = v[0], hi = v[0];
    for (uint i = 1u; i < 16u; ++i) {
        lo = min(lo, v[i]);
        hi = max(hi, v[i]);
    }
    uint r0 = bc4_endpoint(hi), r1 = bc4_endpoint(lo);
    if (r0 == r1) return bc4_pack(v, r0, r0);  // constant on the 8-bit grid: index 0 everywhere
    float b = float(r1), s = 7.0f / (float(r0) - b);
    uint k[16];
    for (uint i = 0u; i < 16u; ++i) {
        // position j = 0 (r1) .. 7 (r0) in sevenths, as bc4_index; its code is 8 - j, with
        // the two endpoints' codes swapped (0 is r0, 1 is r1)
        uint j = uint(clamp((v[i] - b) * s + 0.5f, 0.0f, 7.0f));
        uint c = (8u - j) & 7u;
        k[i] = c ^ uint(c < 2u);
    }
    // index i sits at bit 16 + 3 i of the 64-bit block
    uvec2 block = uvec2(r0 | (r1 << 8u) | ((k[5] & 1u) << 31u), k[5] >> 1u);
    for (uint i = 0u; i < 5u; ++i) block.x |= k[i] << (16u + 3u * i);
    for (uint i = 6u; i < 16u; ++i) block.y |= k[i] << (3u * i - 16u);
    return block;
}

// --- BC1 colour ---------------------------------------------------------------------------

// Nearest 5:6:5 endpoint of an 8-bit colour (float, 0..255).
BR_INLINE uvec3 bc1_quantise565(vec3 c) {
    vec3 s =
        clamp(c, vec3(0.0f), vec3(255.0f)) * vec3(31.0f / 255.0f, 63.0f / 255.0f, 31.0f / 255.0f);
    return uvec3(s + 0.5f);  // truncation of s + 0.5 >= 0: round to nearest
}

// Indices (packed two bits per texel) and squared error of the palette of c0 >= c1 (four
// colours; equal endpoints decode as that colour at indices 0 .. 2, and 0 is chosen). The
// colours come as three planes (r, g, b), so that the CPU vectorises over texels.
BR_INLINE uint bc1_match(float r[16], float g[16], float b[16], uint c0, uint c1,
                         BR_OUT(float) err) {
    uvec3 e0 = bc1_endpoint_rgb8(c0), e1 = bc1_endpoint_rgb8(c1);
    vec3 p0 = vec3(e0), p1 = vec3(e1);
    vec3 p2 = vec3(bc1_palette_rgb8(e0, e1, 2u, true));
    vec3 p3 = vec3(bc1_palette_rgb8(e0, e1, 3u, true));
    uint k[16];
    float e[16];
    for (uint i = 0u; i < 16u; ++i) {  // branch-free selects
        float r0 = r[i] - p0.x, g0 = g[i] - p0.y, b0 = b[i] - p0.z;
        float r1 = r[i] - p1.x, g1 = g[i] - p1.y, b1 = b[i] - p1.z;
        float r2 = r[i] - p2.x, g2 = g[i] - p2.y, b2 = b[i] - p2.z;
        float r3 = r[i] - p3.x, g3 = g[i] - p3.y, b3 = b[i] - p3.z;
        float s0 = (r0 * r0 + g0 * g0) + b0 * b0, s1 = (r1 * r1 + g1 * g1) + b1 * b1;
        float s2 = (r2 * r2 + g2 * g2) + b2 * b2, s3 = (r3 * r3 + g3 * g3) + b3 * b3;
        float s = s0;
        uint ki = 0u;
        ki = s2 < s ? 2u : ki;
        s = min(s, s2);
        ki = s3 < s ? 3u : ki;
        s = min(s, s3);
        ki = s1 < s ? 1u : ki;
        s = min(s, s1);
        k[i] = ki;
        e[i] = s;
    }
    uint indices = 0u;
    for (uint i = 0u; i < 16u; ++i) indices |= k[i] << (2u * i);
    err = bc_sum16(e);
    return indices;
}

// Least-squares endpoints for the current indices, against the decoder's palette weights
// (1, 0, 2/3, 1/3 of e0). Returns false when the indices leave them undetermined.
BR_INLINE bool bc1_least_squares(float r[16], float g[16], float b[16], uint indices,
                                 BR_OUT(vec3) e0, BR_OUT(vec3) e1) {
    // each sum as a map into t[] and a fixed-order bc_sum16: both vectorise on the CPU
    float w[16], t[16];
    for (uint i = 0u; i < 16u; ++i) {
        // index 0, 1, 2, 3 -> weight 1, 0, 2/3, 1/3 of e0, without branches
        float k = float((indices >> (2u * i)) & 3u);
        w[i] = k < 2.0f ? 1.0f - k : (4.0f - k) * (1.0f / 3.0f);
    }
    for (uint i = 0u; i < 16u; ++i) t[i] = w[i] * w[i];
    float aa = bc_sum16(t);
    for (uint i = 0u; i < 16u; ++i) t[i] = w[i] * (1.0f - w[i]);
    float ab = bc_sum16(t);
    for (uint i = 0u; i < 16u; ++i) t[i] = (1.0f - w[i]) * (1.0f - w[i]);
    float bb = bc_sum16(t);
    vec3 ax, bx;
    for (uint i = 0u; i < 16u; ++i) t[i] = w[i] * r[i];
    ax.x = bc_sum16(t);
    for (uint i = 0u; i < 16u; ++i) t[i] = w[i] * g[i];
    ax.y = bc_sum16(t);
    for (uint i = 0u; i < 16u; ++i) t[i] = w[i] * b[i];
    ax.z = bc_sum16(t);
    for (uint i = 0u; i < 16u; ++i) t[i] = (1.0f - w[i]) * r[i];
    bx.x = bc_sum16(t);
    for (uint i = 0u; i < 16u; ++i) t[i] = (1.0f - w[i]) * g[i];
    bx.y = bc_sum16(t);
    for (uint i = 0u; i < 16u; ++i) t[i] = (1.0f - w[i]) * b[i];
    bx.z = bc_sum16(t);
    float det = aa * bb - ab * ab;
    if (abs(det) < 1e-4f) return false;
    e0 = (ax * bb - bx * ab) / det;
    e1 = (bx * aa - ax * ab) / det;
    return true;
}

// The block of codes c0 >= c1 and their indices; equal endpoints use index 0 throughout.
BR_INLINE uvec2 bc1_pack_four(uint c0, uint c1, uint indices) {
    return uvec2(c0 | (c1 << 16u), c0 == c1 ? 0u : indices);
}

// One colour channel's best endpoint pair for a constant value v (0..255) at index 2,
// searched against the decoder's expansion and rounding; bits 5 or 6. Returns (q0, q1).
BR_INLINE uvec2 bc1_single_channel(uint v, uint bits) {
    uint top = bits == 5u ? 31u : 63u;
    uvec2 best = uvec2(0u);
    uint best_err = 1000000u;
    // e0 within +-12 and e1 within +-24 of v: index 2 sits a third of the way from e0 to e1,
    // and closer pairs reach every error a wider one does (measured: worst 1 of 255)
    BC_DONT_UNROLL
    for (uint q0 = 0u; q0 <= top; ++q0) {
        uint e0 = bits == 5u ? bc_expand5(q0) : bc_expand6(q0);
        if (e0 + 12u < v || e0 > v + 12u) continue;
        BC_DONT_UNROLL
        for (uint q1 = 0u; q1 <= top; ++q1) {
            uint e1 = bits == 5u ? bc_expand5(q1) : bc_expand6(q1);
            if (e1 + 24u < v || e1 > v + 24u) continue;
            uint p = bc_lerp8(e0, e1, 1u, 3u);
            uint d = p > v ? p - v : v - p;
            // prefer close endpoints: a tie broken towards the smaller spread
            uint spread = e0 > e1 ? e0 - e1 : e1 - e0;
            uint err = d * 1024u + spread;
            if (err < best_err) {
                best_err = err;
                best = uvec2(q0, q1);
            }
        }
    }
    return best;
}

// BC1 colour encoder (four-colour mode, opaque): principal axis by power iteration on the
// covariance, endpoints at the extreme projections, then least-squares refinement against
// the decoder's own palette rounding, keeping the best block seen. Colours in 0..255.
// A constant colour (constant) also tries the per-channel optimum single_q0 / single_q1
// (bc1_single_channel: a table on the CPU, the search itself on the GPU) and keeps the better.
BR_INLINE uvec2 bc1_encode_block(float r[16], float g[16], float b[16], uvec3 single_q0,
                                 uvec3 single_q1, bool constant) {
    vec3 mean = vec3(0.0f), lo = vec3(r[0], g[0], b[0]), hi = lo;
    for (uint i = 0u; i < 16u; ++i) {
        vec3 c = vec3(r[i], g[i], b[i]);
        mean += c;
        lo = min(lo, c);
        hi = max(hi, c);
    }
    mean *= 1.0f / 16.0f;
    float xx = 0.0f, xy = 0.0f, xz = 0.0f, yy = 0.0f, yz = 0.0f, zz = 0.0f;
    for (uint i = 0u; i < 16u; ++i) {
        float dx = r[i] - mean.x, dy = g[i] - mean.y, dz = b[i] - mean.z;
        xx += dx * dx;
        xy += dx * dy;
        xz += dx * dz;
        yy += dy * dy;
        yz += dy * dz;
        zz += dz * dz;
    }
    vec3 axis = hi - lo;
    for (uint it = 0u; it < 3u; ++it) {
        vec3 n =
            vec3(axis.x * xx + axis.y * xy + axis.z * xz, axis.x * xy + axis.y * yy + axis.z * yz,
                 axis.x * xz + axis.y * yz + axis.z * zz);
        float m = max(max(abs(n.x), abs(n.y)), abs(n.z));
        if (m < 1e-6f) break;
        axis = n * (1.0f / m);
    }
    if (dot(axis, axis) < 1e-6f) axis = vec3(0.299f, 0.587f, 0.114f);
    float pmin = 1e30f, pmax = -1e30f;
    uint imin = 0u, imax = 0u;
    for (uint i = 0u; i < 16u; ++i) {
        float p = r[i] * axis.x + g[i] * axis.y + b[i] * axis.z;
        imin = p < pmin ? i : imin;
        pmin = min(p, pmin);
        imax = p > pmax ? i : imax;
        pmax = max(p, pmax);
    }
    uint ca = bc1_pack565(bc1_quantise565(vec3(r[imax], g[imax], b[imax])));
    uint cb = bc1_pack565(bc1_quantise565(vec3(r[imin], g[imin], b[imin])));
    uint c0 = max(ca, cb), c1 = min(ca, cb);
    float best_err;
    uint best_idx = bc1_match(r, g, b, c0, c1, best_err);
    uint best0 = c0, best1 = c1, idx = best_idx;
    if (constant) {  // the per-channel optimum of a constant colour, in its decoded order
        uint s0 = bc1_pack565(single_q0), s1 = bc1_pack565(single_q1);
        float err;
        uint sidx = bc1_match(r, g, b, max(s0, s1), min(s0, s1), err);
        if (err < best_err) return bc1_pack_four(max(s0, s1), min(s0, s1), sidx);
        return bc1_pack_four(best0, best1, best_idx);
    }
    BC_DONT_UNROLL
    for (uint it = 0u; it < 3u && best_err > 0.0f; ++it) {
        vec3 f0, f1;
        if (!bc1_least_squares(r, g, b, idx, f0, f1)) break;
        ca = bc1_pack565(bc1_quantise565(f0));
        cb = bc1_pack565(bc1_quantise565(f1));
        if (max(ca, cb) == c0 && min(ca, cb) == c1) break;
        c0 = max(ca, cb);
        c1 = min(ca, cb);
        float err;
        idx = bc1_match(r, g, b, c0, c1, err);
        if (err < best_err) {
            best_err = err;
            best0 = c0;
            best1 = c1;
            best_idx = idx;
        }
    }
    return bc1_pack_four(best0, best1, best_idx);
}

// --- BC1 scalar encoding ------------------------------------------------------------------

BR_INLINE float bc1_scalar_of_code(uint c) { return bc1_scalar_of_rgb8(bc1_endpoint_rgb8(c)); }

// The 5:6:5 code whose scalar is the largest <= t (code 0, scalar 0, when t < 0). R is fixed
// first: only the largest R below t and the one under it can hold the answer, since G and B
// together span a little more than one R step (0.0359 against 0.0311). Then G likewise (B
// spans about one G step), then the largest B that stays <= t. Every step is checked with
// the decoder's own scalar, so the result is exact whatever the float rounding.
BR_INLINE uint bc1_scalar_code_at_most(float t) {
    uint best = 0u;
    float best_v = 0.0f;
    // scalar of R alone is ~0.03110 r: 32.2 t overestimates r by at most two
    BC_PRECISE float rt = t * 32.2f;
    int r_top = clamp(int(floor(rt)) + 1, 0, 31);
    BC_DONT_UNROLL
    for (int r = r_top; r >= max(r_top - 3, 0); --r) {
        uint base_r = uint(r) << 11u;
        float vr = bc1_scalar_of_code(base_r);
        if (vr > t) continue;
        // G alone is ~0.000559 g (G8 = 4.05 g)
        BC_PRECISE float gt = (t - vr) * (1.0f / 0.000555f);
        int g_top = clamp(int(floor(gt)) + 1, 0, 63);
        BC_DONT_UNROLL
        for (int g = g_top; g >= max(g_top - 3, 0); --g) {
            uint base_g = base_r | (uint(g) << 5u);
            float vg = bc1_scalar_of_code(base_g);
            if (vg > t) continue;
            // B alone is ~0.0000217 b
            BC_PRECISE float bt = (t - vg) * (1.0f / 0.0000215f);
            int b = clamp(int(floor(bt)) + 1, 0, 31);
            for (uint k = 0u; k < 32u && b > 0 && bc1_scalar_of_code(base_g | uint(b)) > t; ++k)
                --b;
            uint code = base_g | uint(b);
            float v = bc1_scalar_of_code(code);
            if (v <= t && v >= best_v) {
                best_v = v;
                best = code;
            }
            if (g < g_top - 1) break;  // two feasible G candidates suffice
        }
    }
    return best;
}

// The decoded order of codes (a, b): four colours need c0 > c1, three c0 <= c1 (equal
// codes are always the three-colour palette). Returns (c0, c1).
BR_INLINE uvec2 bc1_scalar_order(uint a, uint b, bool three) {
    return three ? uvec2(min(a, b), max(a, b)) : uvec2(max(a, b), min(a, b));
}

// The scalar palette of codes (a, b) in their decoded order, as the 8-bit decoder returns it.
BR_INLINE vec4 bc1_scalar_palette(uint a, uint b, bool three) {
    uvec2 c = bc1_scalar_order(a, b, three);
    uvec3 e0 = bc1_endpoint_rgb8(c.x), e1 = bc1_endpoint_rgb8(c.y);
    bool four = c.x > c.y;
    return vec4(bc1_scalar_of_rgb8(e0), bc1_scalar_of_rgb8(e1),
                bc1_scalar_of_rgb8(bc1_palette_rgb8(e0, e1, 2u, four)),
                bc1_scalar_of_rgb8(bc1_palette_rgb8(e0, e1, 3u, four)));
}

// The bound a conservative encoding keeps below its source: each entry the larger of the
// 8-bit decoder's value (p) and the specification's real value, so that it stays
// conservative on both kinds of decoder.
BR_INLINE vec4 bc1_scalar_bound(uint a, uint b, bool three, vec4 p) {
    uvec2 c = bc1_scalar_order(a, b, three);
    uvec3 e0 = bc1_endpoint_rgb8(c.x), e1 = bc1_endpoint_rgb8(c.y);
    bool four = c.x > c.y;
    return vec4(p.x, p.y, max(p.z, bc1_scalar_of_real(bc1_palette_real(e0, e1, 2u, four))),
                max(p.w, bc1_scalar_of_real(bc1_palette_real(e0, e1, 3u, four))));
}

// Index of t in a scalar palette p; at_most: the nearest entry whose bound is <= t (returns
// 4u when none is). Writes the squared error against p.
BR_INLINE uint bc1_scalar_index(float t, vec4 p, vec4 bound, bool at_most, BR_OUT(float) err) {
    uint best = 4u;
    err = 1e30f;
    for (uint k = 0u; k < 4u; ++k) {
        BC_PRECISE float d = t - p[k];
        BC_PRECISE float d2 = d * d;
        if (at_most && bound[k] > t) continue;
        if (d2 < err) {
            err = d2;
            best = k;
        }
    }
    return best;
}

// Squared error of a palette over a block (1e30 when at_most cannot be met).
BR_INLINE float bc1_scalar_cost(float t[16], vec4 p, vec4 bound, bool at_most) {
    float e[16];
    for (uint i = 0u; i < 16u; ++i) {
        if (bc1_scalar_index(t[i], p, bound, at_most, e[i]) == 4u) return 1e30f;
    }
    return bc_sum16(e);
}

// The packed block for codes (a, b), in the four-colour mode (three: the three-colour one).
BR_INLINE uvec2 bc1_scalar_pack(float t[16], uint a, uint b, bool three, bool at_most) {
    uvec2 c = bc1_scalar_order(a, b, three);
    vec4 p = bc1_scalar_palette(a, b, three);
    vec4 bound = bc1_scalar_bound(a, b, three, p);
    uint indices = 0u;
    for (uint i = 0u; i < 16u; ++i) {
        float e;
        indices |= min(bc1_scalar_index(t[i], p, bound, at_most, e), 3u) << (2u * i);
    }
    return uvec2(c.x | (c.y << 16u), indices);
}

// Candidate codes: scalars spaced ~one code apart (1.5e-5: 16 bits over [0,1]) around lo and
// hi, each pair tried in both palettes against the decoder's real rounding.
BR_CONST int BC1_SCALAR_WINDOW = 3;  // codes tried each side of a target (6 gains < 0.1% RMS)
BR_CONST float BC1_SCALAR_STEP = 1.5e-5f;  // the typical spacing of the codes' scalars

// The best pair in the window around targets (lo, hi); best = (a, b, three, cost bits).
BR_INLINE uvec4 bc1_scalar_window(float t[16], float lo, float hi, bool at_most, uvec4 best) {
    uint lo_codes[2 * BC1_SCALAR_WINDOW + 1];
    uint hi_codes[2 * BC1_SCALAR_WINDOW + 1];
    BC_DONT_UNROLL
    for (int k = -BC1_SCALAR_WINDOW; k <= BC1_SCALAR_WINDOW; ++k) {
        BC_PRECISE float lo_k = lo + float(k) * BC1_SCALAR_STEP;
        BC_PRECISE float hi_k = hi + float(k) * BC1_SCALAR_STEP;
        lo_codes[k + BC1_SCALAR_WINDOW] = bc1_scalar_code_at_most(lo_k);
        hi_codes[k + BC1_SCALAR_WINDOW] = bc1_scalar_code_at_most(hi_k);
    }
    BC_DONT_UNROLL
    for (int i = 0; i <= 2 * BC1_SCALAR_WINDOW; ++i) {
        if (i > 0 && lo_codes[i] == lo_codes[i - 1]) continue;
        BC_DONT_UNROLL
        for (int j = 0; j <= 2 * BC1_SCALAR_WINDOW; ++j) {
            if (j > 0 && hi_codes[j] == hi_codes[j - 1]) continue;
            for (uint m = 0u; m < 2u; ++m) {
                vec4 p = bc1_scalar_palette(lo_codes[i], hi_codes[j], m == 1u);
                vec4 bound = at_most ? bc1_scalar_bound(lo_codes[i], hi_codes[j], m == 1u, p) : p;
                float c = bc1_scalar_cost(t, p, bound, at_most);
                if (c < uintBitsToFloat(best.w))
                    best = uvec4(lo_codes[i], hi_codes[j], m, floatBitsToUint(c));
            }
        }
    }
    return best;
}

// BC1 scalar encoder: a window search around the block's extremes, then around the
// least-squares endpoints of the best four-colour fit. Scalars in [0,1].
BR_INLINE uvec2 bc1_scalar_encode_block(float t[16], bool at_most) {
    float lo = t[0], hi = t[0];
    for (uint i = 1u; i < 16u; ++i) {
        lo = min(lo, t[i]);
        hi = max(hi, t[i]);
    }
    uvec4 best = uvec4(0u, 0u, 1u, floatBitsToUint(1e30f));
    // black (index 3 of three colours) is <= every scalar: a block that always meets at_most
    best = bc1_scalar_window(t, lo, hi, at_most, best);
    BC_DONT_UNROLL
    for (uint it = 0u; it < 2u; ++it) {
        if (best.z == 1u || best.x == best.y || uintBitsToFloat(best.w) == 0.0f) break;
        // least squares on the four-colour weights (1, 0, 2/3, 1/3 of the first endpoint)
        vec4 p = bc1_scalar_palette(best.x, best.y, false);
        vec4 bound = at_most ? bc1_scalar_bound(best.x, best.y, false, p) : p;
        BC_PRECISE float aa = 0.0f, ab = 0.0f, bb = 0.0f, ax = 0.0f, bx = 0.0f;
        for (uint i = 0u; i < 16u; ++i) {
            float e;
            uint k = min(bc1_scalar_index(t[i], p, bound, at_most, e), 3u);
            float w = k == 0u ? 1.0f : (k == 1u ? 0.0f : (k == 2u ? 2.0f / 3.0f : 1.0f / 3.0f));
            aa += w * w;
            ab += w * (1.0f - w);
            bb += (1.0f - w) * (1.0f - w);
            ax += w * t[i];
            bx += (1.0f - w) * t[i];
        }
        BC_PRECISE float det = aa * bb - ab * ab;
        if (abs(det) < 1e-4f) break;
        BC_PRECISE float ea = (ax * bb - bx * ab) / det;
        BC_PRECISE float eb = (bx * aa - ax * ab) / det;
        uvec4 before = best;
        best = bc1_scalar_window(t, clamp(ea, 0.0f, 1.0f), clamp(eb, 0.0f, 1.0f), at_most, best);
        if (best == before) break;
    }
    if (uintBitsToFloat(best.w) >= 1e30f) return uvec2(0u, 0xFFFFFFFFu);  // all black
    return bc1_scalar_pack(t, best.x, best.y, best.z == 1u, at_most);
}

BR_NAMESPACE_END

#endif
