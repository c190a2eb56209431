// Block decoding of the BCn formats the fog model tiles and the world volume's layers use
// (formats and precision: docs/block_compression.md). A block is 4x4 texels in row-major
// order, x fastest; the palettes are shaders/shared/block_compression.h, shared with the
// GPU encoders. These decoders are the CPU side of every block the GPU samples: they follow
// the Vulkan specification ("Block-Compressed Image Formats") and are tested against
// lavapipe's sampler.
#pragma once

#include <array>
#include <cstdint>

namespace brume::bc {

using Block8 = std::array<std::uint8_t, 8>;
using Block16 = std::array<std::uint8_t, 16>;

// BC1 as the Vulkan specification decodes it, both modes: c0 > c1 (as 16-bit values) gives
// four colours (c0, c1, and the interpolants at 1/3 and 2/3), otherwise three (c0, c1, the
// midpoint) and index 3 is transparent black (VK_FORMAT_BC1_RGBA_UNORM_BLOCK semantics:
// rgba 0, 0, 0, 0). The specification leaves the 8-bit rounding of the interpolants to the
// implementation; this is lavapipe's, bit-exact (shaders/shared/block_compression.h:
// ((256 - w) e0 + w e1) >> 8 with w = floor(255 k / n), midpoint (e0 + e1 + 1) >> 1), within
// 2.85 8-bit steps of the real value (1.6 measured). Writes 16 texels x RGBA8.
void decode_bc1(const Block8& b, std::uint8_t rgba_out[64]);

// BC3: a BC1 colour block (always the four-colour palette, whatever the endpoint order)
// after a BC4-style alpha block, its interpolants rounded to 8 bits as above. Writes 16
// texels x RGBA8.
void decode_bc3(const Block16& b, std::uint8_t rgba_out[64]);

// BC4 UNORM as the Vulkan/DirectX specification decodes it: r0 > r1 gives six interpolants
// ((7 - k) r0 + k r1) / 7, otherwise four ((5 - k) r0 + k r1) / 5 plus 0 and 1; values are
// computed in float from the 8-bit endpoints and divided by 255 with no rounding to 8 bits
// (the exact specification value; lavapipe returns shd::bc4_palette_u8 / 255, up to 1.6
// 8-bit steps away: docs/block_compression.md).
void decode_bc4(const Block8& b, float out[16]);

// BC5 UNORM: two BC4 blocks, red then green.
void decode_bc5(const Block16& b, float red_out[16], float green_out[16]);

// The BC1 scalar encoding (Malan, "BCn compression tricks"): a texel of a four- or
// three-colour BC1 block decodes as dot(rgb_unorm, BC1_SCALAR_WEIGHTS) with the weights
// (0.96414679, 0.03518212, 0.00067109) of shaders/shared/block_compression.h, rgb_unorm the
// decoded colour in [0,1]. Index 3 of a three-colour block decodes as 0.
void decode_bc1_scalar(const Block8& b, float out[16]);

}  // namespace brume::bc
