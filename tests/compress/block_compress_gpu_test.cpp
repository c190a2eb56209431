// The runtime block compression pass (src/voxel/block_compress_pass.h) against its CPU twin,
// the bake's encoders (src/assets/block_encode.h): the same volumes through both.
#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "assets/block_encode.h"
#include "brume/error.h"
#include "compress/bc_corpus.h"
#include "gpu/recorder.h"
#include "support/gpu_fixture.h"
#include "voxel/block_compress_pass.h"
#include "voxel/block_decode.h"

namespace brume {
namespace {

constexpr std::uint32_t size_xy = 32, depth = 1;  // 64 blocks per format
constexpr std::uint32_t block_count = (size_xy / 4) * (size_xy / 4) * depth;

class BlockCompressGpu : public test::GpuTest {
protected:
    bool exact_device() { return ctx().info().name.find("llvmpipe") != std::string::npos; }
    // Uploads `texels` to a 3D image, runs the pass and reads the blocks back.
    std::vector<std::uint8_t> gpu_blocks(VkFormat format, std::span<const std::byte> texels,
                                         voxel::BlockFormat block_format,
                                         bool conservative = false) {
        gpu::ImageDesc d;
        d.name = "compress source";
        d.format = format;
        d.kind = gpu::ImageKind::image3d;
        d.width = d.height = size_xy;
        d.depth = depth;
        d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
        gpu::Image source = gpu::Image::create(ctx(), d);
        gpu::upload_image(ctx(), source, texels);
        const std::uint64_t bytes =
            voxel::block_buffer_bytes(block_format, {size_xy, size_xy, depth});
        gpu::Buffer blocks = gpu::Buffer::create(ctx(), "compressed blocks", bytes,
                                                 VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
        test::submit_and_wait([&](VkCommandBuffer cmd) {
            gpu::Recorder rec(ctx(), cmd);
            voxel::record_block_compress_pass(rec, source, blocks, block_format, conservative);
        });
        const auto out = gpu::readback_buffer(ctx(), blocks);
        std::vector<std::uint8_t> result(out.size());
        std::memcpy(result.data(), out.data(), out.size());
        return result;
    }
};

// Texel i of block k of a size_xy^2 x depth volume with `channels` floats per texel.
template <class T>
T texel(const std::vector<T>& v, std::uint32_t k, int i, int channels, int c) {
    const std::uint32_t bx = k % (size_xy / 4), by = (k / (size_xy / 4)) % (size_xy / 4),
                        z = k / ((size_xy / 4) * (size_xy / 4));
    const std::size_t x = bx * 4 + std::uint32_t(i % 4), y = by * 4 + std::uint32_t(i / 4);
    return v[((std::size_t(z) * size_xy + y) * size_xy + x) * std::size_t(channels) +
             std::size_t(c)];
}

// A size_xy^2 x depth crop of a corpus volume.
std::vector<float> crop(test::CorpusVolume kind) {
    const int n = 32;
    const auto vol = test::corpus_volume(kind, n);
    std::vector<float> out(std::size_t(size_xy) * size_xy * depth);
    for (std::uint32_t z = 0; z < depth; ++z)
        for (std::uint32_t y = 0; y < size_xy; ++y)
            for (std::uint32_t x = 0; x < size_xy; ++x)
                out[(std::size_t(z) * size_xy + y) * size_xy + x] =
                    vol[((std::size_t(z) + 12) * n + y) * n + x];
    return out;
}

// The GPU and the CPU run the same code (shared/block_compression.h) on the same float
// inputs with IEEE add, multiply, divide and conversions, the scalar search's multiply-adds
// kept unfused (BC_PRECISE): on lavapipe the encodings are bit-identical (threshold: every
// block). A GPU may divide less exactly (GLSL allows 2.5 ulp) or fuse elsewhere, which can
// flip a tie between two candidates of near-equal cost; there a differing block must decode
// with a squared error within 1% (+1e-9) of the CPU block's: the same search, a different
// branch at a tie, not a different quality.
template <class Decode>
void expect_same_encoding(bool exact, const std::vector<std::uint8_t>& gpu,
                          const std::vector<std::uint8_t>& cpu, std::uint32_t block_size,
                          const Decode& sse_of, const char* what) {
    std::uint32_t identical = 0;
    for (std::uint32_t k = 0; k < block_count; ++k) {
        const std::uint8_t* g = gpu.data() + std::size_t(k) * block_size;
        const std::uint8_t* c = cpu.data() + std::size_t(k) * block_size;
        if (std::memcmp(g, c, block_size) == 0) {
            ++identical;
            continue;
        }
        const double eg = sse_of(k, g), ec = sse_of(k, c);
        if (exact)
            ADD_FAILURE() << what << " block " << k << " differs: squared error GPU " << eg
                          << ", CPU " << ec;
        else
            EXPECT_LE(std::abs(eg - ec), 0.01 * ec + 1e-9) << what << " block " << k;
    }
    std::printf("%s: %u of %u blocks bit-identical GPU / CPU\n", what, identical, block_count);
}

TEST_F(BlockCompressGpu, Bc4AndBc1ScalarMatchTheCpuEncoders) {
    for (auto kind : {test::CorpusVolume::sphere_sdf, test::CorpusVolume::noisy_density}) {
        const auto v = crop(kind);
        // BC4
        auto gpu = gpu_blocks(VK_FORMAT_R32_SFLOAT, gpu::as_bytes_of(v), voxel::BlockFormat::bc4);
        std::vector<std::uint8_t> cpu(std::size_t(block_count) * 8);
        std::vector<std::array<float, 16>> src(block_count);
        for (std::uint32_t k = 0; k < block_count; ++k) {
            for (int i = 0; i < 16; ++i) src[k][std::size_t(i)] = texel(v, k, i, 1, 0);
            const bc::Block8 b = bc::encode_bc4(src[k].data());
            std::memcpy(cpu.data() + std::size_t(k) * 8, b.data(), 8);
        }
        auto sse = [&](std::uint32_t k, const std::uint8_t* p) {
            bc::Block8 b;
            std::memcpy(b.data(), p, 8);
            float d[16];
            bc::decode_bc4(b, d);
            double s = 0.0;
            for (int i = 0; i < 16; ++i)
                s += double(d[i] - src[k][std::size_t(i)]) * (d[i] - src[k][std::size_t(i)]);
            return s;
        };
        expect_same_encoding(exact_device(), gpu, cpu, 8, sse, "BC4");
        // BC1 scalar, both bounds
        for (bool conservative : {false, true}) {
            gpu = gpu_blocks(VK_FORMAT_R32_SFLOAT, gpu::as_bytes_of(v),
                             voxel::BlockFormat::bc1_scalar, conservative);
            for (std::uint32_t k = 0; k < block_count; ++k) {
                const bc::Block8 b =
                    bc::encode_bc1_scalar(src[k].data(), conservative ? bc::ScalarBound::at_most
                                                                      : bc::ScalarBound::nearest);
                std::memcpy(cpu.data() + std::size_t(k) * 8, b.data(), 8);
            }
            auto sse_scalar = [&](std::uint32_t k, const std::uint8_t* p) {
                bc::Block8 b;
                std::memcpy(b.data(), p, 8);
                float d[16];
                bc::decode_bc1_scalar(b, d);
                double s = 0.0;
                for (int i = 0; i < 16; ++i) {
                    s += double(d[i] - src[k][std::size_t(i)]) * (d[i] - src[k][std::size_t(i)]);
                    // the GPU's conservative encoding holds the bound itself, exactly
                    if (conservative) {
                        EXPECT_LE(d[i], src[k][std::size_t(i)]) << "block " << k << " texel " << i;
                    }
                }
                return s;
            };
            expect_same_encoding(exact_device(), gpu, cpu, 8, sse_scalar,
                                 conservative ? "BC1 scalar at_most" : "BC1 scalar nearest");
            for (std::uint32_t k = 0; k < block_count && conservative; ++k)
                sse_scalar(k, gpu.data() + std::size_t(k) * 8);
        }
    }
}

TEST_F(BlockCompressGpu, Bc5MatchesTheCpuEncoder) {
    const auto r = crop(test::CorpusVolume::noisy_density), g = crop(test::CorpusVolume::torus_sdf);
    std::vector<float> rg(r.size() * 2);
    for (std::size_t i = 0; i < r.size(); ++i) {
        rg[2 * i] = r[i];
        rg[2 * i + 1] = g[i];
    }
    const auto gpu =
        gpu_blocks(VK_FORMAT_R32G32_SFLOAT, gpu::as_bytes_of(rg), voxel::BlockFormat::bc5);
    std::vector<std::uint8_t> cpu(std::size_t(block_count) * 16);
    std::vector<std::array<float, 32>> src(block_count);
    for (std::uint32_t k = 0; k < block_count; ++k) {
        for (int i = 0; i < 16; ++i) {
            src[k][std::size_t(i)] = texel(rg, k, i, 2, 0);
            src[k][std::size_t(16 + i)] = texel(rg, k, i, 2, 1);
        }
        const bc::Block16 b = bc::encode_bc5(src[k].data(), src[k].data() + 16);
        std::memcpy(cpu.data() + std::size_t(k) * 16, b.data(), 16);
    }
    expect_same_encoding(
        exact_device(), gpu, cpu, 16,
        [&](std::uint32_t k, const std::uint8_t* p) {
            bc::Block16 b;
            std::memcpy(b.data(), p, 16);
            float red[16], green[16];
            bc::decode_bc5(b, red, green);
            double s = 0.0;
            for (int i = 0; i < 16; ++i)
                s += double(red[i] - src[k][std::size_t(i)]) * (red[i] - src[k][std::size_t(i)]) +
                     double(green[i] - src[k][std::size_t(16 + i)]) *
                         (green[i] - src[k][std::size_t(16 + i)]);
            return s;
        },
        "BC5");
}

TEST_F(BlockCompressGpu, Bc3MatchesTheCpuEncoder) {
    // an RGBA8 volume: two photo-like slices, alpha a gradient with a constant region
    std::vector<std::uint8_t> rgba;
    for (std::uint32_t z = 0; z < depth; ++z) {
        auto slice = test::photo_like_image(int(z) + 1, int(size_xy), int(size_xy));
        for (std::size_t i = 0; i < slice.size() / 4; ++i) {
            slice[4 * i + 3] = std::uint8_t(i % size_xy < 8 ? 200 : (i * 7) % 256);
            if (i / size_xy < 4 && i % size_xy < 4)
                std::memset(&slice[4 * i], 90, 3);  // a constant block
        }
        rgba.insert(rgba.end(), slice.begin(), slice.end());
    }
    const auto gpu =
        gpu_blocks(VK_FORMAT_R8G8B8A8_UNORM, gpu::as_bytes_of(rgba), voxel::BlockFormat::bc3);
    std::vector<std::uint8_t> cpu(std::size_t(block_count) * 16);
    std::vector<std::array<std::uint8_t, 64>> src(block_count);
    for (std::uint32_t k = 0; k < block_count; ++k) {
        for (int i = 0; i < 16; ++i)
            for (int c = 0; c < 4; ++c) src[k][std::size_t(4 * i + c)] = texel(rgba, k, i, 4, c);
        const bc::Block16 b = bc::encode_bc3(src[k].data());
        std::memcpy(cpu.data() + std::size_t(k) * 16, b.data(), 16);
    }
    expect_same_encoding(
        exact_device(), gpu, cpu, 16,
        [&](std::uint32_t k, const std::uint8_t* p) {
            bc::Block16 b;
            std::memcpy(b.data(), p, 16);
            std::uint8_t d[64];
            bc::decode_bc3(b, d);
            double s = 0.0;
            for (int i = 0; i < 64; ++i)
                s += (double(d[i]) - src[k][std::size_t(i)]) *
                     (double(d[i]) - src[k][std::size_t(i)]);
            return s;
        },
        "BC3");
}

TEST_F(BlockCompressGpu, BadInputIsRefusedByName) {
    gpu::ImageDesc d;
    d.name = "odd volume";
    d.format = VK_FORMAT_R32_SFLOAT;
    d.kind = gpu::ImageKind::image3d;
    d.width = 6;
    d.height = 8;
    d.depth = 1;
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    gpu::Image odd = gpu::Image::create(ctx(), d);
    d.name = "flat";
    d.kind = gpu::ImageKind::image2d;
    d.width = 8;
    gpu::Image flat = gpu::Image::create(ctx(), d);
    d.name = "volume";
    d.kind = gpu::ImageKind::image3d;
    gpu::Image volume = gpu::Image::create(ctx(), d);
    d.name = "integers";
    d.format = VK_FORMAT_R32_UINT;
    gpu::Image integers = gpu::Image::create(ctx(), d);
    gpu::Buffer small = gpu::Buffer::create(ctx(), "small", 8, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    gpu::Buffer enough =
        gpu::Buffer::create(ctx(), "enough", 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    auto message = [&](auto&& record) -> std::string {
        try {
            test::submit_and_wait([&](VkCommandBuffer cmd) {
                gpu::Recorder rec(ctx(), cmd);
                record(rec);
            });
        } catch (const Error& e) {
            return e.what();
        }
        return "";
    };
    using voxel::BlockFormat;
    EXPECT_NE(message([&](gpu::Recorder& rec) {
                  voxel::record_block_compress_pass(rec, odd, enough, BlockFormat::bc4);
              }).find("'odd volume': 6x8 is not a multiple"),
              std::string::npos);
    EXPECT_NE(message([&](gpu::Recorder& rec) {
                  voxel::record_block_compress_pass(rec, flat, enough, BlockFormat::bc4);
              }).find("'flat': the source must be a 3D image"),
              std::string::npos);
    EXPECT_NE(message([&](gpu::Recorder& rec) {
                  voxel::record_block_compress_pass(rec, volume, small, BlockFormat::bc5);
              }).find("buffer 'small' holds 8 bytes, 64 needed"),
              std::string::npos);
    EXPECT_NE(message([&](gpu::Recorder& rec) {
                  voxel::record_block_compress_pass(rec, volume, enough, BlockFormat::bc4, true);
              }).find("conservative applies to bc1_scalar only"),
              std::string::npos);
    EXPECT_NE(message([&](gpu::Recorder& rec) {
                  voxel::record_block_compress_pass(rec, integers, enough, BlockFormat::bc4);
              }).find("'integers': format 98 is an integer format"),
              std::string::npos);
    EXPECT_THROW(voxel::block_buffer_bytes(BlockFormat::bc4, {5, 4, 1}), Error);
}

}  // namespace
}  // namespace brume
