#include "voxel/block_compress_pass.h"

#include <fmt/format.h>

#include "brume/error.h"

namespace brume::voxel {

const char* block_format_name(BlockFormat format) {
    switch (format) {
        case BlockFormat::bc1_scalar:
            return "bc1_scalar";
        case BlockFormat::bc3:
            return "bc3";
        case BlockFormat::bc4:
            return "bc4";
        case BlockFormat::bc5:
            return "bc5";
    }
    throw Error(fmt::format("block format {}: not a format", static_cast<int>(format)));
}

std::uint32_t block_bytes(BlockFormat format) {
    switch (format) {
        case BlockFormat::bc1_scalar:
        case BlockFormat::bc4:
            return 8;
        case BlockFormat::bc3:
        case BlockFormat::bc5:
            return 16;
    }
    throw Error(fmt::format("block format {}: not a format", static_cast<int>(format)));
}

std::uint64_t block_buffer_bytes(BlockFormat format, glm::uvec3 extent) {
    if (extent.x % 4 != 0 || extent.y % 4 != 0 || extent.x == 0 || extent.y == 0 || extent.z == 0)
        throw Error(
            fmt::format("block compression: extent {}x{}x{} is not a whole number of 4x4 blocks",
                        extent.x, extent.y, extent.z));
    return std::uint64_t(extent.x / 4) * (extent.y / 4) * extent.z * block_bytes(format);
}

void record_block_compress_pass(gpu::Recorder& rec, gpu::Image& source, gpu::Buffer& blocks,
                                BlockFormat format, bool conservative) {
    const gpu::ImageDesc& d = source.desc();
    if (d.kind != gpu::ImageKind::image3d)
        throw Error(
            fmt::format("block compression of '{}': the source must be a 3D image", d.name));
    switch (d.format) {  // the shaders read floats: an integer image cannot be sampled so
        case VK_FORMAT_R8_UINT:
        case VK_FORMAT_R16_UINT:
        case VK_FORMAT_R32_UINT:
        case VK_FORMAT_R8G8B8A8_UINT:
        case VK_FORMAT_R32G32_UINT:
        case VK_FORMAT_R32G32B32A32_UINT:
            throw Error(
                fmt::format("block compression of '{}': format {} is an integer format, "
                            "the source must be float or UNORM",
                            d.name, static_cast<int>(d.format)));
        default:
            break;
    }
    if (d.width % 4 != 0 || d.height % 4 != 0)
        throw Error(
            fmt::format("block compression of '{}': {}x{} is not a multiple of the 4x4 block",
                        d.name, d.width, d.height));
    const glm::uvec3 extent(d.width, d.height, d.depth);
    const std::uint64_t bytes = block_buffer_bytes(format, extent);
    if (blocks.size() < bytes)
        throw Error(
            fmt::format("block compression of '{}' to {}: buffer '{}' holds {} bytes, {} needed",
                        d.name, block_format_name(format), blocks.name(), blocks.size(), bytes));
    if (conservative && format != BlockFormat::bc1_scalar)
        throw Error(fmt::format(
            "block compression of '{}': conservative applies to bc1_scalar only, not {}", d.name,
            block_format_name(format)));
    gpu::ScopedPass pass(rec, "block compress");
    auto& p = rec.context().pipeline(std::string("voxel/compress_") + block_format_name(format));
    const glm::uvec3 groups = p.groups_for({extent.x / 4, extent.y / 4, extent.z});
    if (format == BlockFormat::bc1_scalar) {
        const std::uint32_t push = conservative ? 1u : 0u;
        rec.dispatch(
            p, {{"source", &source, rec.context().nearest_clamp_sampler()}, {"blocks", &blocks}},
            &push, sizeof(push), groups);
    } else {
        rec.dispatch(
            p, {{"source", &source, rec.context().nearest_clamp_sampler()}, {"blocks", &blocks}},
            nullptr, 0, groups);
    }
}

}  // namespace brume::voxel
