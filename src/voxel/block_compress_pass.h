// The world volume's runtime block compression (talk: "World Volume": "compute shader with
// runtime block compression"): a volume written on the GPU is encoded to BC blocks by
// shaders/voxel/compress_*.comp, the same search as the bake's C++ encoders
// (src/assets/block_encode.h) from shaders/shared/block_compression.h. Blocks are written to
// a buffer in the order a BC 3D image holds them (4x4x1 blocks, x fastest, then y, then z),
// ready for vkCmdCopyBufferToImage into a VK_FORMAT_BC*_BLOCK image.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "gpu/recorder.h"

namespace brume::voxel {

// The layers' formats (talk: BC1 distance with the scalar encoding, BC5 density and
// extinction, BC3 scatter albedo and noise type; BC4 the fog models' density).
enum class BlockFormat : std::uint8_t {
    bc1_scalar,  // red channel in [0,1], decodes as dot(rgb, BC1_SCALAR_WEIGHTS)
    bc3,         // RGBA, 8-bit source
    bc4,         // red channel in [0,1]
    bc5,         // red and green channels in [0,1]
};

const char* block_format_name(BlockFormat format);
std::uint32_t block_bytes(BlockFormat format);  // 8 or 16
// Bytes of the blocks of a volume of `extent` texels (width and height multiples of 4).
std::uint64_t block_buffer_bytes(BlockFormat format, glm::uvec3 extent);

// Records the compression of `source` (a sampled 3D image) into `blocks`. conservative:
// for bc1_scalar only, every decoded texel <= its source (the distance layer, so a march
// never oversteps). Throws brume::Error naming the image when it is not 3D, when it has an
// integer format, when its width or height is not a multiple of 4, when `blocks` is too
// small, or when conservative is asked of another format.
void record_block_compress_pass(gpu::Recorder& rec, gpu::Image& source, gpu::Buffer& blocks,
                                BlockFormat format, bool conservative = false);

}  // namespace brume::voxel
