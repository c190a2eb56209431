#version 460
// Runtime BC5 compression of a volume's red and green channels (the world volume's density
// and extinction layer): two BC4 blocks, as brume::bc::encode_bc5. One loop over the two
// channels, so the encoder is compiled once, not twice.
#include "voxel/block_compress_common.glsl"

void main() {
    uint index;
    ivec3 origin;
    if (!block_compress_target(index, origin)) return;
    [[dont_unroll]] for (uint channel = 0u; channel < 2u; ++channel) {
        float v[16];
        for (uint i = 0u; i < 16u; ++i)
            v[i] = bc_unit(block_compress_texel(origin, i)[channel]) * 255.0f;
        uvec2 b = bc4_encode_block(v);
        blocks[4u * index + 2u * channel] = b.x;
        blocks[4u * index + 2u * channel + 1u] = b.y;
    }
}
