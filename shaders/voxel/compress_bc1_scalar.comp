#version 460
// Runtime BC1 scalar-encoding compression of a volume's red channel (the world volume's
// signed distance layer), as brume::bc::encode_bc1_scalar; conservative != 0 keeps every
// decoded texel at or below its source, so a march never oversteps.
#include "voxel/block_compress_common.glsl"

layout(push_constant) uniform Push { uint conservative; };

void main() {
    uint index;
    ivec3 origin;
    if (!block_compress_target(index, origin)) return;
    float t[16];
    for (uint i = 0u; i < 16u; ++i) t[i] = bc_unit(block_compress_texel(origin, i).r);
    uvec2 b = bc1_scalar_encode_block(t, conservative != 0u);
    blocks[2u * index] = b.x;
    blocks[2u * index + 1u] = b.y;
}
