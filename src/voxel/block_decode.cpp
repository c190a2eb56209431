// No multiply-add fusion, even where the target has FMA: the scalar decode must round as
// the encoders' searches do (src/assets/block_encode.cpp), or a conservative block could
// decode an ulp above its source.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("fp-contract=off")
#endif

#include "voxel/block_decode.h"

#include "shared/block_compression.h"

namespace brume::bc {

namespace {

std::uint32_t le16(const std::uint8_t* p) {
    return std::uint32_t(p[0]) | (std::uint32_t(p[1]) << 8);
}
std::uint32_t le32(const std::uint8_t* p) {
    return le16(p) | (le16(p + 2) << 16);
}

// The colour half of BC1 and BC3; four: BC3's colour block, always four colours.
void decode_colour(const std::uint8_t* b, bool bc3, std::uint8_t rgba_out[64]) {
    const std::uint32_t c0 = le16(b), c1 = le16(b + 2), indices = le32(b + 4);
    const bool four = bc3 || c0 > c1;
    const glm::uvec3 e0 = shd::bc1_endpoint_rgb8(c0), e1 = shd::bc1_endpoint_rgb8(c1);
    glm::uvec3 palette[4];
    for (std::uint32_t k = 0; k < 4; ++k) palette[k] = shd::bc1_palette_rgb8(e0, e1, k, four);
    for (int i = 0; i < 16; ++i) {
        const std::uint32_t k = (indices >> (2 * i)) & 3u;
        rgba_out[4 * i + 0] = std::uint8_t(palette[k].x);
        rgba_out[4 * i + 1] = std::uint8_t(palette[k].y);
        rgba_out[4 * i + 2] = std::uint8_t(palette[k].z);
        rgba_out[4 * i + 3] = (!four && k == 3) ? 0 : 255;  // BC1 RGBA: index 3 is transparent
    }
}

// The 48 index bits of a BC4-style block (3 per texel, texel 0 lowest).
std::uint64_t bc4_index_bits(const std::uint8_t* b) {
    std::uint64_t bits = 0;
    for (int i = 0; i < 6; ++i) bits |= std::uint64_t(b[2 + i]) << (8 * i);
    return bits;
}

// A BC4 block's texels in 8-bit units, at the specification's real values.
void decode_bc4_units(const std::uint8_t* b, float out[16]) {
    const std::uint32_t r0 = b[0], r1 = b[1];
    const std::uint64_t bits = bc4_index_bits(b);
    for (int i = 0; i < 16; ++i)
        out[i] = shd::bc4_palette(r0, r1, std::uint32_t(bits >> (3 * i)) & 7u);
}

}  // namespace

void decode_bc1(const Block8& b, std::uint8_t rgba_out[64]) {
    decode_colour(b.data(), false, rgba_out);
}

void decode_bc3(const Block16& b, std::uint8_t rgba_out[64]) {
    decode_colour(b.data() + 8, true, rgba_out);
    // BC3's alpha is 8-bit: the interpolants as the 8-bit decoder rounds them
    const std::uint64_t bits = bc4_index_bits(b.data());
    for (int i = 0; i < 16; ++i)
        rgba_out[4 * i + 3] =
            std::uint8_t(shd::bc4_palette_u8(b[0], b[1], std::uint32_t(bits >> (3 * i)) & 7u));
}

void decode_bc4(const Block8& b, float out[16]) {
    decode_bc4_units(b.data(), out);
    for (int i = 0; i < 16; ++i) out[i] /= 255.0f;
}

void decode_bc5(const Block16& b, float red_out[16], float green_out[16]) {
    decode_bc4_units(b.data(), red_out);
    decode_bc4_units(b.data() + 8, green_out);
    for (int i = 0; i < 16; ++i) {
        red_out[i] /= 255.0f;
        green_out[i] /= 255.0f;
    }
}

void decode_bc1_scalar(const Block8& b, float out[16]) {
    std::uint8_t rgba[64];
    decode_bc1(b, rgba);
    for (int i = 0; i < 16; ++i)
        out[i] = shd::bc1_scalar_of_rgb8(glm::uvec3(rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2]));
}

}  // namespace brume::bc
