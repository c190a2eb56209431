// Brume's block encoders for the bake (formats, quality and precision:
// docs/block_compression.md). A block is 4x4 texels in row-major order, x fastest. The
// endpoint quantisation, palettes and index selection are shaders/shared/block_compression.h,
// the same maths the GPU encoders of the world volume run. Caller-allocated inputs, no
// allocation, no state: safe to call from any number of threads.
#pragma once

#include <cstdint>

#include "voxel/block_decode.h"

namespace brume::bc {

// How the scalar encoding may round a texel.
//   nearest: least error.
//   at_most: every decoded texel <= its source, so a signed distance never grows and a
//            sphere-traced march never oversteps the surface.
enum class ScalarBound { nearest, at_most };

// How hard the BC4 / BC5 encoders look for endpoints.
//   best: the search below (near the exhaustive optimum; ~2-4 us a block).
//   fast: the block's extremes and the nearest interpolant per texel, at stb_dxt's speed
//         and at least its quality (docs/block_compression.md has both measured).
enum class Effort { best, fast };

// BC1, opaque RGB (always the four-colour mode): PCA endpoints refined by least squares
// against the decoder's own rounding. Reads 16 texels x RGBA8 (alpha ignored).
Block8 encode_bc1(const std::uint8_t rgba[64]);

// BC3: BC4-style alpha (encode_bc4's search on alpha / 255) and a four-colour BC1 colour
// block. Reads 16 texels x RGBA8.
Block16 encode_bc3(const std::uint8_t rgba[64]);

// BC4 UNORM: endpoint search over both the eight- and the six-value palettes (Effort::best),
// or the extremes only (Effort::fast). Values in [0,1]; NaN or values outside are clamped to
// [0,1] (NaN reads as 0).
Block8 encode_bc4(const float texels[16], Effort effort = Effort::best);

// BC5 UNORM: two independent BC4 blocks, red then green. Values in [0,1] as encode_bc4.
Block16 encode_bc5(const float red[16], const float green[16], Effort effort = Effort::best);

// The BC1 scalar encoding (decode_bc1_scalar): endpoints searched against the decoder's
// real 5:6:5 expansion and palette rounding. Values in [0,1] (clamped as encode_bc4). With
// at_most every decoded texel is <= its (clamped) source, for decode_bc1_scalar (lavapipe's
// 8-bit palette) and for a decoder that keeps the specification's real interpolants alike.
Block8 encode_bc1_scalar(const float texels[16], ScalarBound bound);

}  // namespace brume::bc
