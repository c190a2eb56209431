#version 460
// Runtime BC4 compression of a volume's red channel (the world volume's density layer), the
// GPU twin of brume::bc::encode_bc4: the same search, from shared/block_compression.h.
#include "voxel/block_compress_common.glsl"

void main() {
    uint index;
    ivec3 origin;
    if (!block_compress_target(index, origin)) return;
    float v[16];
    for (uint i = 0u; i < 16u; ++i) v[i] = bc_unit(block_compress_texel(origin, i).r) * 255.0f;
    uvec2 b = bc4_encode_block(v);
    blocks[2u * index] = b.x;
    blocks[2u * index + 1u] = b.y;
}
