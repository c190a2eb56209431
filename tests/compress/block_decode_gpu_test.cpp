// Brume's BC decoders against the GPU's own: blocks uploaded to BC1 / BC3 / BC4 / BC5
// images, read back texel by texel with texelFetch (shaders/tests/bc_decode_probe.comp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "gpu/recorder.h"
#include "support/gpu_fixture.h"
#include "shared/block_compression.h"
#include "voxel/block_decode.h"

namespace brume {
namespace {

constexpr std::uint32_t blocks_x = 16, blocks_y = 16;  // 256 blocks per format
constexpr std::uint32_t width = 4 * blocks_x, height = 4 * blocks_y;

// An 8-bit UNORM channel read as float is exactly k / 255: k is recovered exactly by rounding.
std::uint32_t unorm8(float x) {
    return std::uint32_t(std::lround(x * 255.0f));
}

class BlockDecodeGpu : public test::GpuTest {
protected:
    // The relations below are measured on lavapipe and hold there exactly. Another device
    // rounds the specification's real interpolants its own way: there each texel must be
    // within 3 8-bit steps of Brume's (Brume's 8-bit lerp is within 2.85 steps of the real
    // value by the bound of expect_bc4_relation, 1.6 measured; a GPU that rounds the real
    // value to 8 bits adds at most 0.5, one that keeps it in float nothing).
    bool exact_device() { return ctx().info().name.find("llvmpipe") != std::string::npos; }
    bool channel_matches(float gpu, std::uint32_t cpu) {
        return exact_device() ? unorm8(gpu) == cpu : std::abs(gpu * 255.0f - float(cpu)) <= 3.0f;
    }

    bool format_supported(VkFormat format) {
        if (!ctx().info().bc_compression) return false;
        VkFormatProperties props{};
        vkGetPhysicalDeviceFormatProperties(ctx().physical_device(), format, &props);
        return (props.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT) != 0;
    }

    // Uploads blocks (row-major over the block grid) to a BC image and fetches every texel.
    std::vector<glm::vec4> gpu_decode(VkFormat format, const std::vector<std::uint8_t>& blocks) {
        gpu::ImageDesc d;
        d.name = "bc blocks";
        d.format = format;
        d.width = width;
        d.height = height;
        d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
        gpu::Image image = gpu::Image::create(ctx(), d);
        gpu::Buffer staging =
            gpu::Buffer::create(ctx(), "bc staging", blocks.size(), 0, gpu::MemoryUse::upload);
        std::memcpy(staging.mapped(), blocks.data(), blocks.size());
        gpu::Buffer texels = gpu::Buffer::create(ctx(), "bc texels", width * height * 16,
                                                 VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
        test::submit_and_wait([&](VkCommandBuffer cmd) {
            gpu::Recorder rec(ctx(), cmd);
            rec.copy_buffer_to_image(staging, image);
            auto& p = ctx().pipeline("tests/bc_decode_probe");
            rec.dispatch(p,
                         {{"blocks", &image, ctx().nearest_clamp_sampler()}, {"texels", &texels}},
                         nullptr, 0, p.groups_for({width, height, 1}));
        });
        const auto bytes = gpu::readback_buffer(ctx(), texels);
        std::vector<glm::vec4> out(width * height);
        std::memcpy(out.data(), bytes.data(), bytes.size());
        return out;
    }
};

// Random blocks, with the cases that switch modes forced into some: equal endpoints, each
// order of the endpoints, extreme endpoints.
template <std::size_t N>
std::vector<std::array<std::uint8_t, N>> test_blocks(std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::vector<std::array<std::uint8_t, N>> blocks(blocks_x * blocks_y);
    for (std::size_t k = 0; k < blocks.size(); ++k) {
        auto& b = blocks[k];
        for (auto& byte : b) byte = std::uint8_t(rng());
        for (std::size_t half = 0; half < N; half += 8) {
            switch (k % 8) {
                case 0:
                    b[half + 1] = b[half];
                    break;  // BC4 r0 == r1
                case 1:     // BC1 c0 == c1
                    b[half + 2] = b[half];
                    b[half + 3] = b[half + 1];
                    break;
                case 2:
                    b[half] = 0;
                    break;
                case 3:
                    b[half + 1] = 255;
                    break;
                default:
                    break;
            }
        }
    }
    return blocks;
}

template <std::size_t N>
std::vector<std::uint8_t> flatten(const std::vector<std::array<std::uint8_t, N>>& blocks) {
    std::vector<std::uint8_t> bytes;
    for (const auto& b : blocks) bytes.insert(bytes.end(), b.begin(), b.end());
    return bytes;
}

// The GPU's texel (bx, by, i) of a fetched image.
glm::vec4 fetched(const std::vector<glm::vec4>& gpu, std::size_t block, int i) {
    const std::size_t bx = block % blocks_x, by = block / blocks_x;
    return gpu[(by * 4 + std::size_t(i / 4)) * width + bx * 4 + std::size_t(i % 4)];
}

TEST_F(BlockDecodeGpu, Bc1MatchesTheSamplerExactly) {
    // Threshold: exact on lavapipe (both decoders produce 8-bit channels; any difference is a
    // wrong palette); elsewhere 3 steps (channel_matches).
    for (VkFormat format : {VK_FORMAT_BC1_RGB_UNORM_BLOCK, VK_FORMAT_BC1_RGBA_UNORM_BLOCK}) {
        if (!format_supported(format)) GTEST_SKIP() << "device has no BC1 sampling";
        const auto blocks = test_blocks<8>(11);
        const auto gpu = gpu_decode(format, flatten(blocks));
        std::size_t mismatches = 0;
        for (std::size_t k = 0; k < blocks.size(); ++k) {
            std::uint8_t cpu[64];
            bc::decode_bc1(blocks[k], cpu);
            for (int i = 0; i < 16; ++i) {
                const glm::vec4 g = fetched(gpu, k, i);
                // BC1 RGB reads index 3 of the three-colour mode as opaque black
                const std::uint32_t alpha =
                    format == VK_FORMAT_BC1_RGB_UNORM_BLOCK ? 255u : cpu[4 * i + 3];
                const bool same = channel_matches(g.r, cpu[4 * i]) &&
                                  channel_matches(g.g, cpu[4 * i + 1]) &&
                                  channel_matches(g.b, cpu[4 * i + 2]) && unorm8(g.a) == alpha;
                if (!same && mismatches++ < 5)
                    ADD_FAILURE() << "format " << int(format) << " block " << k << " texel " << i
                                  << ": gpu " << unorm8(g.r) << "," << unorm8(g.g) << ","
                                  << unorm8(g.b) << "," << unorm8(g.a) << " cpu " << int(cpu[4 * i])
                                  << "," << int(cpu[4 * i + 1]) << "," << int(cpu[4 * i + 2]) << ","
                                  << alpha;
            }
        }
        EXPECT_EQ(mismatches, 0u);
    }
}

TEST_F(BlockDecodeGpu, Bc3MatchesTheSamplerExactly) {
    // Threshold: exact on lavapipe (8-bit colour and alpha); elsewhere 3 steps.
    if (!format_supported(VK_FORMAT_BC3_UNORM_BLOCK)) GTEST_SKIP() << "device has no BC3 sampling";
    const auto blocks = test_blocks<16>(12);
    const auto gpu = gpu_decode(VK_FORMAT_BC3_UNORM_BLOCK, flatten(blocks));
    std::size_t mismatches = 0;
    for (std::size_t k = 0; k < blocks.size(); ++k) {
        std::uint8_t cpu[64];
        bc::decode_bc3(blocks[k], cpu);
        for (int i = 0; i < 16; ++i) {
            const glm::vec4 g = fetched(gpu, k, i);
            const bool same =
                channel_matches(g.r, cpu[4 * i]) && channel_matches(g.g, cpu[4 * i + 1]) &&
                channel_matches(g.b, cpu[4 * i + 2]) && channel_matches(g.a, cpu[4 * i + 3]);
            if (!same && mismatches++ < 5)
                ADD_FAILURE() << "block " << k << " texel " << i << ": gpu " << unorm8(g.r) << ","
                              << unorm8(g.g) << "," << unorm8(g.b) << "," << unorm8(g.a) << " cpu "
                              << int(cpu[4 * i]) << "," << int(cpu[4 * i + 1]) << ","
                              << int(cpu[4 * i + 2]) << "," << int(cpu[4 * i + 3])
                              << " alpha endpoints " << int(blocks[k][0]) << " "
                              << int(blocks[k][1]);
        }
    }
    EXPECT_EQ(mismatches, 0u);
}

// BC4 / BC5: the specification defines the value as a real number (Brume's decode_bc4); the
// GPU may return it at its own precision. Measured on lavapipe: the GPU returns exactly
// shd::bc4_palette_u8 / 255 (the 8-bit lerp ((256 - w) r0 + w r1) >> 8, w = floor(255 k / n)).
// Checked exactly, and the distance between the two is bounded by the lerp's rounding: the
// weight w / 256 falls short of k / n by at most (k / n + 1) / 256 <= 2 / 256, times
// |r1 - r0| <= 255, plus the floor: < 3 steps (2.85; measured 1.6).
void expect_bc4_relation(bool exact, const std::array<std::uint8_t, 8>& b, const float cpu[16],
                         const std::vector<glm::vec4>& gpu, std::size_t k, int channel,
                         std::size_t& mismatches, float& worst) {
    std::uint64_t bits = 0;
    for (int j = 0; j < 6; ++j) bits |= std::uint64_t(b[2 + std::size_t(j)]) << (8 * j);
    for (int i = 0; i < 16; ++i) {
        const float g = fetched(gpu, k, i)[channel];
        const std::uint32_t expected =
            shd::bc4_palette_u8(b[0], b[1], std::uint32_t(bits >> (3 * i)) & 7u);
        worst = std::max(worst, std::abs(cpu[i] - g) * 255.0f);
        const bool ok = exact ? unorm8(g) == expected : std::abs(g - cpu[i]) * 255.0f < 2.85f;
        if (!ok && mismatches++ < 5)
            ADD_FAILURE() << "block " << k << " texel " << i << " channel " << channel << ": gpu "
                          << g * 255.0f << " expected " << expected << " (specification "
                          << cpu[i] * 255.0f << ")";
    }
}

TEST_F(BlockDecodeGpu, Bc4IsTheSpecificationValueAt8BitPrecision) {
    if (!format_supported(VK_FORMAT_BC4_UNORM_BLOCK)) GTEST_SKIP() << "device has no BC4 sampling";
    const auto blocks = test_blocks<8>(13);
    const auto gpu = gpu_decode(VK_FORMAT_BC4_UNORM_BLOCK, flatten(blocks));
    std::size_t mismatches = 0;
    float worst = 0.0f;
    for (std::size_t k = 0; k < blocks.size(); ++k) {
        float cpu[16];
        bc::decode_bc4(blocks[k], cpu);
        expect_bc4_relation(exact_device(), blocks[k], cpu, gpu, k, 0, mismatches, worst);
    }
    EXPECT_EQ(mismatches, 0u);
    EXPECT_LT(worst, 2.85f);
    std::printf("BC4: GPU within %.3f 8-bit steps of the specification's value\n", worst);
}

TEST_F(BlockDecodeGpu, Bc5IsTheSpecificationValueAt8BitPrecision) {
    if (!format_supported(VK_FORMAT_BC5_UNORM_BLOCK)) GTEST_SKIP() << "device has no BC5 sampling";
    const auto blocks = test_blocks<16>(14);
    const auto gpu = gpu_decode(VK_FORMAT_BC5_UNORM_BLOCK, flatten(blocks));
    std::size_t mismatches = 0;
    float worst = 0.0f;
    for (std::size_t k = 0; k < blocks.size(); ++k) {
        float red[16], green[16];
        bc::decode_bc5(blocks[k], red, green);
        std::array<std::uint8_t, 8> r, g;
        std::copy(blocks[k].begin(), blocks[k].begin() + 8, r.begin());
        std::copy(blocks[k].begin() + 8, blocks[k].end(), g.begin());
        expect_bc4_relation(exact_device(), r, red, gpu, k, 0, mismatches, worst);
        expect_bc4_relation(exact_device(), g, green, gpu, k, 1, mismatches, worst);
    }
    EXPECT_EQ(mismatches, 0u);
    EXPECT_LT(worst, 2.85f);
}

}  // namespace
}  // namespace brume
