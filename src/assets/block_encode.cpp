// Floating-point traps are never enabled in Brume; telling GCC so lets it vectorise the
// encoders' per-texel loops (their clamps and float-to-int conversions), with results
// unchanged (no reassociation: the same arithmetic as the GPU's). No multiply-add fusion
// either, even where the target has FMA: the searches must round as the GPU encoders
// (BC_PRECISE) and the decoders do.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("no-trapping-math", "fp-contract=off")
#endif

#include "assets/block_encode.h"

#include <array>
#include <cstring>

#include "shared/block_compression.h"

namespace brume::bc {

namespace {

// The optimal (q0, q1) per channel for a constant block, for every 8-bit value, searched
// once against the decoder's rounding (shd::bc1_single_channel; the GPU runs the same search).
struct SingleColourTables {
    std::array<glm::uvec2, 256> five{}, six{};
    SingleColourTables() {
        for (std::uint32_t v = 0; v < 256; ++v) {
            five[v] = shd::bc1_single_channel(v, 5);
            six[v] = shd::bc1_single_channel(v, 6);
        }
    }
};

const SingleColourTables& single_colour_tables() {
    static const SingleColourTables tables;
    return tables;
}

Block8 block8_of(glm::uvec2 w) {
    Block8 b;
    std::memcpy(b.data(), &w.x, 4);
    std::memcpy(b.data() + 4, &w.y, 4);
    return b;
}

glm::uvec2 bc1_words(const std::uint8_t rgba[64]) {
    float r[16], g[16], b[16];
    bool constant = true;
    for (int i = 0; i < 16; ++i) {
        r[i] = float(rgba[4 * i]);
        g[i] = float(rgba[4 * i + 1]);
        b[i] = float(rgba[4 * i + 2]);
        constant = constant && r[i] == r[0] && g[i] == g[0] && b[i] == b[0];
    }
    glm::uvec3 q0(0), q1(0);
    if (constant) {
        const auto& t = single_colour_tables();
        q0 = glm::uvec3(t.five[rgba[0]].x, t.six[rgba[1]].x, t.five[rgba[2]].x);
        q1 = glm::uvec3(t.five[rgba[0]].y, t.six[rgba[1]].y, t.five[rgba[2]].y);
    }
    return shd::bc1_encode_block(r, g, b, q0, q1, constant);
}

glm::uvec2 bc4_words(const float texels[16], Effort effort) {
    float v[16];
    for (int i = 0; i < 16; ++i) v[i] = shd::bc_unit(texels[i]) * 255.0f;
    return effort == Effort::fast ? shd::bc4_encode_block_fast(v) : shd::bc4_encode_block(v);
}

}  // namespace

Block8 encode_bc1(const std::uint8_t rgba[64]) {
    return block8_of(bc1_words(rgba));
}

Block16 encode_bc3(const std::uint8_t rgba[64]) {
    float alpha[16];  // 8-bit units, exact (the GPU encoder reads the same integers)
    for (int i = 0; i < 16; ++i) alpha[i] = float(rgba[4 * i + 3]);
    const Block8 a = block8_of(shd::bc4_encode_block(alpha)), c = block8_of(bc1_words(rgba));
    Block16 b;
    std::memcpy(b.data(), a.data(), 8);
    std::memcpy(b.data() + 8, c.data(), 8);
    return b;
}

Block8 encode_bc4(const float texels[16], Effort effort) {
    return block8_of(bc4_words(texels, effort));
}

Block16 encode_bc5(const float red[16], const float green[16], Effort effort) {
    const Block8 r = encode_bc4(red, effort), g = encode_bc4(green, effort);
    Block16 b;
    std::memcpy(b.data(), r.data(), 8);
    std::memcpy(b.data() + 8, g.data(), 8);
    return b;
}

Block8 encode_bc1_scalar(const float texels[16], ScalarBound bound) {
    float t[16];
    for (int i = 0; i < 16; ++i) t[i] = shd::bc_unit(texels[i]);
    return block8_of(shd::bc1_scalar_encode_block(t, bound == ScalarBound::at_most));
}

}  // namespace brume::bc
