// Detail noise (talk: "Detail Noise", after Nubis Cubed): Alligator and Curly-Alligator noise
// summed over fBm octaves, exactly tileable with a period of 1 in texture coordinates.
//
// Alligator noise (after SideFX's HDK example): each lattice cell holds one feature point at a
// random position with a random weight; over the 3x3x3 cells around a point x the feature
// points closer than one cell contribute weight * smoothstep(1 - distance), and the noise is
// the largest contribution minus the second largest (billowy cells with soft creases where
// two cells meet). Curly-Alligator is Alligator noise of a point displaced by a curl field
// (the curl of a value-noise vector potential, with analytic derivatives), which turns the
// billows into wisps.
//
// Tiling is by construction: an octave of F cells per period hashes its cells modulo F, the
// curl potential is hashed on the same wrapped lattice, and every position is carried as an
// integer cell plus a local offset in [0, 1) so that the float work never sees the period:
// the value at p and at p + 1 is computed from identical bits. Everything is deterministic
// for a seed: an integer hash (pcg4d), no random engine.
#ifndef BRUME_SHARED_DETAIL_NOISE_H
#define BRUME_SHARED_DETAIL_NOISE_H

#include "shared/common.h"

BR_NAMESPACE_BEGIN

BR_CONST uint DETAIL_NOISE_ALLIGATOR = 0u;
BR_CONST uint DETAIL_NOISE_CURLY_ALLIGATOR = 1u;
BR_CONST int DETAIL_NOISE_MAX_OCTAVES = 8;
BR_CONST int DETAIL_NOISE_CHANNELS = 4;

// One channel of the noise texture (std430; src/assets/noise_config.h fills it from JSON).
struct DetailNoiseChannel {
    uint kind;            // DETAIL_NOISE_ALLIGATOR or DETAIL_NOISE_CURLY_ALLIGATOR
    int frequency;        // cells per period of the first octave (>= 1)
    int octaves;          // 1 .. DETAIL_NOISE_MAX_OCTAVES
    int lacunarity;       // integer frequency ratio between octaves, so that every octave tiles
    float gain;           // amplitude ratio between octaves
    float curl_strength;  // Curly-Alligator: displacement in cells per unit of the curl
    float remap_lo;       // the fBm value mapped to 0 ...
    float remap_hi;       // ... and the one mapped to 1 (clamped outside)
    uint seed;
    uint channel;  // 0 .. 3: decorrelates the channels of one seed
    uint pad0;
    uint pad1;
};
BR_STATIC_ASSERT_SIZE(DetailNoiseChannel, 48);

// pcg4d (Jarzynski & Olano, "Hash Functions for GPU Rendering", 2020): four 32-bit outputs
// with good avalanche from four inputs; unsigned arithmetic wraps the same in GLSL and C++.
BR_INLINE uvec4 detail_noise_hash(uvec4 v) {
    v = v * 1664525u + 1013904223u;
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    v = v ^ (v >> 16u);
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    return v;
}

// The top 24 bits of each output as a float in [0, 1): exact in float, so both sides agree.
BR_INLINE vec4 detail_noise_unit(uvec4 h) {
    return vec4(h >> 8u) * (1.0f / 16777216.0f);
}

// The hash stream of one octave's feature points (purpose 0) or curl potential (purpose 1).
BR_INLINE uint detail_noise_stream(uint seed, uint channel, uint octave, uint purpose) {
    return detail_noise_hash(uvec4(seed, channel, octave, purpose)).x;
}

// i modulo period in [0, period), with only non-negative operands (GLSL leaves % of negative
// numbers undefined).
BR_INLINE int detail_noise_wrap(int i, int period) {
    return i >= 0 ? i % period : period - 1 - ((-i - 1) % period);
}

// A cell index already wrapped, moved by at most one cell, wrapped again (no division).
BR_INLINE int detail_noise_wrap_step(int i, int period) {
    return i < 0 ? i + period : (i >= period ? i - period : i);
}

// A cell wrapped into [0, period)^3 (three divisions: once per lookup, not per neighbour).
BR_INLINE ivec3 detail_noise_wrap_cell(ivec3 cell, int period) {
    return ivec3(detail_noise_wrap(cell.x, period), detail_noise_wrap(cell.y, period),
                 detail_noise_wrap(cell.z, period));
}

// The random values of the cell `wrapped + o` (wrapped in [0, period)^3, o in {-1, 0, 1}^3)
// of the lattice wrapped with `period` cells.
BR_INLINE vec4 detail_noise_cell(ivec3 wrapped, ivec3 o, int period, uint stream) {
    ivec3 c = wrapped + o;
    return detail_noise_unit(detail_noise_hash(
        uvec4(uint(detail_noise_wrap_step(c.x, period)), uint(detail_noise_wrap_step(c.y, period)),
              uint(detail_noise_wrap_step(c.z, period)), stream)));
}

// Alligator noise at cell + local (local in [0, 1]^3), in [0, 1).
BR_INLINE float alligator_noise(ivec3 cell, vec3 local, int period, uint stream) {
    ivec3 wrapped = detail_noise_wrap_cell(cell, period);
    float first = 0.0f;
    float second = 0.0f;
    for (int k = -1; k <= 1; ++k) {
        for (int j = -1; j <= 1; ++j) {
            for (int i = -1; i <= 1; ++i) {
                ivec3 o = ivec3(i, j, k);
                // The cell's nearest point is a unit or more away: no point in it can count.
                vec3 gap = max(max(vec3(o) - local, local - vec3(o) - 1.0f), vec3(0.0f));
                if (dot(gap, gap) >= 1.0f) continue;
                vec4 r = detail_noise_cell(wrapped, o, period, stream);
                // Feature point r.xyz inside cell + o; weight r.w.
                vec3 d = vec3(o) + vec3(r) - local;
                float d2 = dot(d, d);
                if (d2 < 1.0f) {
                    float t = 1.0f - sqrt(d2);
                    float v = r.w * (t * t * (3.0f - 2.0f * t));
                    if (v > first) {
                        second = first;
                        first = v;
                    } else if (v > second) {
                        second = v;
                    }
                }
            }
        }
    }
    return first - second;
}

// The curl of a value-noise vector potential psi on the wrapped lattice (quintic fade, so the
// curl is continuous across cells), at cell + local. Each component of psi is in [-1, 1].
BR_INLINE vec3 detail_noise_curl_lattice(ivec3 cell, vec3 local, int period, uint stream) {
    ivec3 wrapped = detail_noise_wrap_cell(cell, period);
    vec3 u = local * local * local * (local * (local * 6.0f - 15.0f) + 10.0f);
    vec3 du = 30.0f * local * local * (local * (local - 2.0f) + 1.0f);
    vec3 grad_x = vec3(0.0f);  // gradient of psi.x
    vec3 grad_y = vec3(0.0f);
    vec3 grad_z = vec3(0.0f);
    for (int k = 0; k <= 1; ++k) {
        for (int j = 0; j <= 1; ++j) {
            for (int i = 0; i <= 1; ++i) {
                vec3 psi =
                    vec3(detail_noise_cell(wrapped, ivec3(i, j, k), period, stream)) * 2.0f - 1.0f;
                float wx = i == 1 ? u.x : 1.0f - u.x;
                float wy = j == 1 ? u.y : 1.0f - u.y;
                float wz = k == 1 ? u.z : 1.0f - u.z;
                float dwx = i == 1 ? du.x : -du.x;
                float dwy = j == 1 ? du.y : -du.y;
                float dwz = k == 1 ? du.z : -du.z;
                vec3 dw = vec3(dwx * wy * wz, wx * dwy * wz, wx * wy * dwz);
                grad_x += psi.x * dw;
                grad_y += psi.y * dw;
                grad_z += psi.z * dw;
            }
        }
    }
    return vec3(grad_z.y - grad_y.z, grad_x.z - grad_z.x, grad_y.x - grad_x.y);
}

// The value-noise curl of the lattice shifted by `shift` cells on every axis.
BR_INLINE vec3 detail_noise_curl_shifted(ivec3 cell, vec3 local, float shift, int period,
                                         uint stream) {
    vec3 shifted = local + shift;
    vec3 carry = floor(shifted);
    return detail_noise_curl_lattice(cell + ivec3(carry), shifted - carry, period, stream);
}

// The curl field that warps Curly-Alligator: the mean of two value-noise curls on lattices
// shifted by a quarter and three quarters of a cell, scaled by sqrt(2) back to the RMS of one
// (about 1.1 per component). One lattice alone has zero fade slope and curvature on each of
// its planes, which weakens the warp there and prints the lattice into the wisps; two
// lattices half a cell apart halve that, and the quarter shift keeps both off the Alligator
// lattice, so its planes (the texture's seam among them) are like any others.
BR_INLINE vec3 detail_noise_curl(ivec3 cell, vec3 local, int period, uint stream) {
    vec3 a = detail_noise_curl_shifted(cell, local, 0.25f, period, stream);
    vec3 b = detail_noise_curl_shifted(cell, local, 0.75f, period, stream ^ 0x9E3779B9u);
    return (a + b) * 0.70710678f;
}

// One octave of a channel (frequency `period` cells per period) at cell + local.
BR_INLINE float detail_noise_octave(DetailNoiseChannel c, int octave, int period, ivec3 cell,
                                    vec3 local) {
    if (c.kind == DETAIL_NOISE_CURLY_ALLIGATOR) {
        uint curl_stream = detail_noise_stream(c.seed, c.channel, uint(octave), 1u);
        vec3 w = local + c.curl_strength * detail_noise_curl(cell, local, period, curl_stream);
        vec3 carry = floor(w);
        cell += ivec3(carry);
        local = w - carry;
    }
    return alligator_noise(cell, local, period,
                           detail_noise_stream(c.seed, c.channel, uint(octave), 0u));
}

// fBm sum of the octaves, divided by the sum of their amplitudes: in [0, 1). The position is
// a texel centre of a size^3 texture, (texel + 0.5) / size in texture coordinates, split into
// cell and local offset in integers (texel >= 0), so that texel + size gives identical bits.
BR_INLINE float detail_noise_fbm_texel(DetailNoiseChannel c, ivec3 texel, int size) {
    float sum = 0.0f;
    float norm = 0.0f;
    float amplitude = 1.0f;
    int period = c.frequency;
    int den = 2 * size;
    for (int o = 0; o < DETAIL_NOISE_MAX_OCTAVES; ++o) {
        if (o >= c.octaves) break;
        ivec3 num = (2 * texel + 1) * period;
        ivec3 cell = num / den;
        vec3 local = vec3(num - cell * den) / float(den);
        sum += amplitude * detail_noise_octave(c, o, period, cell, local);
        norm += amplitude;
        amplitude *= c.gain;
        period *= c.lacunarity;
    }
    return sum / norm;
}

// The same fBm at any position p in texture coordinates (0 .. 1 is one period; |p| < 2^16).
BR_INLINE float detail_noise_fbm(DetailNoiseChannel c, vec3 p) {
    float sum = 0.0f;
    float norm = 0.0f;
    float amplitude = 1.0f;
    int period = c.frequency;
    for (int o = 0; o < DETAIL_NOISE_MAX_OCTAVES; ++o) {
        if (o >= c.octaves) break;
        vec3 x = p * float(period);
        vec3 whole = floor(x);
        sum += amplitude * detail_noise_octave(c, o, period, ivec3(whole), x - whole);
        norm += amplitude;
        amplitude *= c.gain;
        period *= c.lacunarity;
    }
    return sum / norm;
}

// The channel's output: its fBm remapped from [remap_lo, remap_hi] to [0, 1], clamped.
BR_INLINE float detail_noise_remap(DetailNoiseChannel c, float fbm) {
    return br_saturate((fbm - c.remap_lo) / (c.remap_hi - c.remap_lo));
}

// A value in [0, 1] as the UNORM8 byte that decodes nearest to it.
BR_INLINE uint detail_noise_unorm8(float v) {
    return uint(br_saturate(v) * 255.0f + 0.5f);
}

BR_NAMESPACE_END

#endif
