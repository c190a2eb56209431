#version 460
// Runtime BC3 compression of an RGBA8 volume (the world volume's scatter albedo and material
// id: detail noise type and danger class): BC4-style alpha and a four-colour BC1 colour block, as brume::bc::encode_bc3.
// The source is 8-bit: each channel is read back to its exact integer.
#include "voxel/block_compress_common.glsl"

void main() {
    uint index;
    ivec3 origin;
    if (!block_compress_target(index, origin)) return;
    float r[16], g[16], b[16], a[16];
    bool constant = true;
    for (uint i = 0u; i < 16u; ++i) {
        vec4 t = floor(clamp(block_compress_texel(origin, i), 0.0f, 1.0f) * 255.0f + 0.5f);
        r[i] = t.r;
        g[i] = t.g;
        b[i] = t.b;
        a[i] = t.a;
        constant = constant && r[i] == r[0] && g[i] == g[0] && b[i] == b[0];
    }
    uvec3 q0 = uvec3(0u), q1 = uvec3(0u);
    if (constant) {  // the per-channel optimum (the CPU reads the same search from a table)
        uvec3 v = uvec3(r[0], g[0], b[0]);
        uvec2 qr = bc1_single_channel(v.x, 5u), qg = bc1_single_channel(v.y, 6u);
        uvec2 qb = bc1_single_channel(v.z, 5u);
        q0 = uvec3(qr.x, qg.x, qb.x);
        q1 = uvec3(qr.y, qg.y, qb.y);
    }
    uvec2 alpha = bc4_encode_block(a), colour = bc1_encode_block(r, g, b, q0, q1, constant);
    blocks[4u * index] = alpha.x;
    blocks[4u * index + 1u] = alpha.y;
    blocks[4u * index + 2u] = colour.x;
    blocks[4u * index + 3u] = colour.y;
}
