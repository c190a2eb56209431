// What every runtime block encoder binds: the source volume (read texel by texel, any float
// or UNORM format), and the blocks written as 32-bit words in the order a BC 3D image holds
// them: 4x4x1 blocks, x fastest, then y, then z. One invocation encodes one block.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "shared/block_compression.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(set = 0, binding = 0) uniform sampler3D source;
layout(std430, set = 0, binding = 1) writeonly buffer Blocks { uint blocks[]; };

// The block this invocation encodes (false past the edge of the volume): its linear index
// and its first texel; block_compress_texel reads its texel i.
bool block_compress_target(out uint index, out ivec3 origin) {
    ivec3 size = textureSize(source, 0);
    ivec3 b = ivec3(gl_GlobalInvocationID);
    ivec3 count = ivec3(size.x / 4, size.y / 4, size.z);
    if (any(greaterThanEqual(b, count))) return false;
    index = uint((b.z * count.y + b.y) * count.x + b.x);
    origin = ivec3(b.x * 4, b.y * 4, b.z);
    return true;
}

vec4 block_compress_texel(ivec3 origin, uint i) {
    return texelFetch(source, origin + ivec3(int(i % 4u), int(i / 4u), 0), 0);
}
