// KTX 2.0 (Khronos) files of uncompressed 3D RGBA8 textures, the format the GPU loads the
// detail noise from: VK_FORMAT_R8G8B8A8_UNORM, one mip level, no array layers, one face, no
// supercompression, a basic Data Format Descriptor (KHR_DF_MODEL_RGBSDA, linear transfer) and
// a KTXwriter key. The layout (offsets in bytes, little-endian):
//   0   identifier  AB 4B 54 58 20 32 30 BB 0D 0A 1A 0A ("«KTX 20»\r\n\x1A\n")
//   12  vkFormat, typeSize, pixelWidth, pixelHeight, pixelDepth, layerCount, faceCount,
//       levelCount, supercompressionScheme (uint32 each)
//   48  dfdByteOffset, dfdByteLength, kvdByteOffset, kvdByteLength (uint32),
//       sgdByteOffset, sgdByteLength (uint64)
//   80  level index: byteOffset, byteLength, uncompressedByteLength (uint64)
//   104 the Data Format Descriptor, then the key/value data, then the texels (4-aligned).
//
// The reader checks every field against that layout and refuses anything else with
// "<file>: offset N (<field>): <reason>"; it allocates only after the sizes are checked
// against the bytes actually present, so an inflated count can never ask for memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace brume::voxel {

struct Ktx2Limits {
    static constexpr std::uint32_t max_side = 1024;               // texels per edge
    static constexpr std::uint64_t max_texel_bytes = 1ull << 30;  // 1 GiB of texels
    static constexpr std::uint64_t max_file_bytes = (1ull << 30) + 4096;
};

// An uncompressed RGBA8 3D texture: texel (x, y, z) at 4 * ((z * height + y) * width + x).
struct Rgba8Volume {
    std::uint32_t width = 0, height = 0, depth = 0;
    std::vector<std::uint8_t> texels;
};

// The file's bytes. Throws brume::Error when the volume is empty, over the limits or its
// texels disagree with its size.
std::vector<std::uint8_t> encode_ktx2(const Rgba8Volume& volume);

// Writes the file to a temporary name beside `path` and renames it into place, so that a
// failed write never leaves a half-written file under `path`. Creates missing folders.
void write_ktx2(const std::string& path, const Rgba8Volume& volume);

// Parses a file's bytes; `source` names it in errors.
Rgba8Volume decode_ktx2(std::span<const std::uint8_t> bytes, const std::string& source);

// Reads and parses a file (refused by name when missing, unreadable or over the limits).
Rgba8Volume read_ktx2(const std::string& path);

}  // namespace brume::voxel
