#include "voxel/ktx2.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string_view>

#include <fmt/format.h>
#include <unistd.h>

#include "brume/error.h"
#include "brume/version.h"

namespace brume::voxel {
namespace {

constexpr std::array<std::uint8_t, 12> k_identifier = {0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32,
                                                       0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A};
constexpr std::uint32_t k_vk_format_r8g8b8a8_unorm = 37;  // VkFormat VK_FORMAT_R8G8B8A8_UNORM
constexpr std::uint64_t k_level_index_offset = 80;        // after the header and the index
constexpr std::uint32_t k_dfd_offset = 104;               // after one level's 24-byte entry
// The Data Format Descriptor: dfdTotalSize, then one basic block of 24 bytes + 4 samples.
constexpr std::uint32_t k_dfd_block_bytes = 24 + 4 * 16;
constexpr std::uint32_t k_dfd_bytes = 4 + k_dfd_block_bytes;
// Khronos Data Format Specification 1.3: version 2, RGBSDA model, BT.709 primaries, linear
// transfer (UNORM, not sRGB), straight alpha; channel ids R 0, G 1, B 2, A 15.
constexpr std::uint32_t k_dfd_version = 2;
constexpr std::uint8_t k_model_rgbsda = 1;
constexpr std::uint8_t k_primaries_bt709 = 1;
constexpr std::uint8_t k_transfer_linear = 1;
constexpr std::array<std::uint32_t, 4> k_channel_ids = {0, 1, 2, 15};
constexpr std::string_view k_writer_key = "KTXwriter";

std::uint64_t align4(std::uint64_t x) {
    return (x + 3) & ~std::uint64_t{3};
}

void put32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put64(std::vector<std::uint8_t>& out, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

// The one sample word 0 of channel `c`: bitOffset 8c, bitLength 8 (stored as 7), the id.
std::uint32_t sample_word0(std::uint32_t c) {
    return (8 * c) | (7u << 16) | (k_channel_ids[c] << 24);
}

std::vector<std::uint8_t> key_value_data() {
    const std::string value = std::string("Brume ") + BRUME_VERSION_STRING;
    const std::string entry = std::string(k_writer_key) + '\0' + value + '\0';
    std::vector<std::uint8_t> kvd;
    put32(kvd, static_cast<std::uint32_t>(entry.size()));
    for (char c : entry) kvd.push_back(static_cast<std::uint8_t>(c));
    while (kvd.size() % 4 != 0) kvd.push_back(0);
    return kvd;
}

// Bounds-checked little-endian reads that name the offset and field of whatever is wrong.
class Reader {
public:
    Reader(std::span<const std::uint8_t> bytes, const std::string& source)
        : b_(bytes), source_(source) {}

    [[noreturn]] void fail(std::uint64_t offset, std::string_view field,
                           const std::string& reason) const {
        throw Error(fmt::format("{}: offset {} ({}): {}", source_, offset, field, reason));
    }
    std::uint64_t size() const { return b_.size(); }
    void need(std::uint64_t offset, std::uint64_t bytes, std::string_view field) const {
        if (offset > b_.size() || bytes > b_.size() - offset)
            fail(offset, field,
                 fmt::format("the file ends at byte {}, inside this field (truncated)", b_.size()));
    }
    std::uint8_t u8(std::uint64_t offset, std::string_view field) const {
        need(offset, 1, field);
        return b_[offset];
    }
    std::uint32_t u32(std::uint64_t offset, std::string_view field) const {
        need(offset, 4, field);
        std::uint32_t v = 0;
        for (int i = 3; i >= 0; --i) v = (v << 8) | b_[offset + i];
        return v;
    }
    std::uint64_t u64(std::uint64_t offset, std::string_view field) const {
        need(offset, 8, field);
        std::uint64_t v = 0;
        for (int i = 7; i >= 0; --i) v = (v << 8) | b_[offset + i];
        return v;
    }
    // A uint32 field that must hold exactly `expected`.
    void expect32(std::uint64_t offset, std::string_view field, std::uint32_t expected,
                  std::string_view why) const {
        const std::uint32_t v = u32(offset, field);
        if (v != expected)
            fail(offset, field, fmt::format("is {}; must be {} ({})", v, expected, why));
    }
    void expect64(std::uint64_t offset, std::string_view field, std::uint64_t expected,
                  std::string_view why) const {
        const std::uint64_t v = u64(offset, field);
        if (v != expected)
            fail(offset, field, fmt::format("is {}; must be {} ({})", v, expected, why));
    }
    std::span<const std::uint8_t> bytes() const { return b_; }

private:
    std::span<const std::uint8_t> b_;
    const std::string& source_;
};

std::uint32_t read_side(const Reader& r, std::uint64_t offset, std::string_view field) {
    const std::uint32_t v = r.u32(offset, field);
    if (v < 1 || v > Ktx2Limits::max_side)
        r.fail(offset, field,
               fmt::format("is {}; must be in [1, {}] (a 3D texture within the reader's limit)", v,
                           Ktx2Limits::max_side));
    return v;
}

void check_dfd(const Reader& r) {
    const std::uint64_t o = k_dfd_offset;
    r.expect32(o, "dfdTotalSize", k_dfd_bytes, "one basic descriptor block of 4 samples");
    const std::uint32_t kind = r.u32(o + 4, "DFD vendorId / descriptorType");
    if (kind != 0)
        r.fail(o + 4, "DFD vendorId / descriptorType",
               fmt::format("is {:#x}; must be 0 (Khronos, basic descriptor block)", kind));
    const std::uint32_t version = r.u32(o + 8, "DFD versionNumber / descriptorBlockSize");
    if ((version & 0xFFFFu) != k_dfd_version || (version >> 16) != k_dfd_block_bytes)
        r.fail(o + 8, "DFD versionNumber / descriptorBlockSize",
               fmt::format("version {} block size {}; must be version {} (KDF 1.3) of {} bytes "
                           "(4 samples)",
                           version & 0xFFFFu, version >> 16, k_dfd_version, k_dfd_block_bytes));
    const std::uint8_t model = r.u8(o + 12, "DFD colorModel");
    if (model != k_model_rgbsda)
        r.fail(o + 12, "DFD colorModel",
               fmt::format("is {}; must be {} (KHR_DF_MODEL_RGBSDA)", model, k_model_rgbsda));
    const std::uint8_t primaries = r.u8(o + 13, "DFD colorPrimaries");
    if (primaries != k_primaries_bt709)
        r.fail(o + 13, "DFD colorPrimaries",
               fmt::format("is {}; must be {} (KHR_DF_PRIMARIES_BT709)", primaries,
                           k_primaries_bt709));
    const std::uint8_t transfer = r.u8(o + 14, "DFD transferFunction");
    if (transfer != k_transfer_linear)
        r.fail(o + 14, "DFD transferFunction",
               fmt::format("is {}; must be {} (linear: the format is UNORM, not sRGB)", transfer,
                           k_transfer_linear));
    const std::uint8_t flags = r.u8(o + 15, "DFD flags");
    if (flags != 0)
        r.fail(o + 15, "DFD flags", fmt::format("is {}; must be 0 (straight alpha)", flags));
    r.expect32(o + 16, "DFD texelBlockDimension", 0, "1x1x1x1 texel blocks, stored minus one");
    r.expect32(o + 20, "DFD bytesPlane0..3", 4, "one plane of 4 bytes per texel");
    r.expect32(o + 24, "DFD bytesPlane4..7", 0, "one plane");
    for (std::uint32_t c = 0; c < 4; ++c) {
        const std::uint64_t s = o + 28 + 16 * c;
        const std::string which = fmt::format("DFD sample {}", c);
        r.expect32(s, which + " bitOffset / bitLength / channelType", sample_word0(c),
                   fmt::format("8 bits at bit {} of channel {}, unsigned normalised", 8 * c,
                               k_channel_ids[c]));
        r.expect32(s + 4, which + " samplePosition", 0, "sampled at the texel's origin");
        r.expect32(s + 8, which + " sampleLower", 0, "UNORM: 0 is 0.0");
        r.expect32(s + 12, which + " sampleUpper", 255, "UNORM: 255 is 1.0");
    }
}

// Key/value entries: a uint32 length, a NUL-terminated key and its value, padded to 4 bytes
// with zeros; keys sorted and unique (KTX 2.0, section 3.11).
void check_kvd(const Reader& r, std::uint64_t offset, std::uint64_t length) {
    const std::uint64_t end = offset + length;
    std::string previous;
    std::uint64_t p = offset;
    while (p < end) {
        if (end - p < 4) r.fail(p, "keyAndValueByteLength", "the key/value data ends inside it");
        const std::uint32_t n = r.u32(p, "keyAndValueByteLength");
        if (n < 2 || n > end - p - 4)
            r.fail(
                p, "keyAndValueByteLength",
                fmt::format("is {}; must be in [2, {}] (the key/value data left)", n, end - p - 4));
        const auto first = r.bytes().begin() + static_cast<std::ptrdiff_t>(p + 4);
        const auto nul = std::find(first, first + n, std::uint8_t{0});
        if (nul == first || nul == first + n)
            r.fail(p + 4, "key", "must be a non-empty NUL-terminated string inside its entry");
        const std::string key(first, nul);
        if (!previous.empty() && !(previous < key))
            r.fail(
                p + 4, "key",
                fmt::format("\"{}\" after \"{}\": keys must be sorted and unique", key, previous));
        previous = key;
        // KTXwriter's value is a NUL-terminated UTF-8 string (KTX 2.0, section 3.11.5).
        const auto value_end = first + n;
        if (key == k_writer_key &&
            (nul + 1 == value_end || *(value_end - 1) != 0 ||
             std::find(nul + 1, value_end - 1, std::uint8_t{0}) != value_end - 1))
            r.fail(p + 4 + (nul + 1 - first), "KTXwriter value",
                   "must be one NUL-terminated string");
        const std::uint64_t padded = align4(std::uint64_t{n});
        if (padded > end - p - 4)
            r.fail(p, "keyAndValueByteLength", "its padding runs past the key/value data");
        for (std::uint64_t i = p + 4 + n; i < p + 4 + padded; ++i)
            if (r.u8(i, "valuePadding") != 0) r.fail(i, "valuePadding", "must be 0");
        p += 4 + padded;
    }
}

}  // namespace

std::vector<std::uint8_t> encode_ktx2(const Rgba8Volume& v) {
    for (std::uint32_t side : {v.width, v.height, v.depth})
        if (side < 1 || side > Ktx2Limits::max_side)
            throw Error(fmt::format("KTX2: a side of {} texels is outside [1, {}]", side,
                                    Ktx2Limits::max_side));
    const std::uint64_t texel_bytes = std::uint64_t{v.width} * v.height * v.depth * 4;
    if (texel_bytes > Ktx2Limits::max_texel_bytes)
        throw Error(fmt::format("KTX2: {} bytes of texels exceed the limit of {}", texel_bytes,
                                Ktx2Limits::max_texel_bytes));
    if (v.texels.size() != texel_bytes)
        throw Error(fmt::format("KTX2: {} bytes of texels given for {}x{}x{} RGBA8 ({} expected)",
                                v.texels.size(), v.width, v.height, v.depth, texel_bytes));
    const std::vector<std::uint8_t> kvd = key_value_data();
    const std::uint64_t kvd_offset = k_dfd_offset + k_dfd_bytes;
    const std::uint64_t level_offset = align4(kvd_offset + kvd.size());

    std::vector<std::uint8_t> out;
    out.reserve(level_offset + texel_bytes);
    for (std::uint8_t b : k_identifier) out.push_back(b);
    for (std::uint32_t field :
         {k_vk_format_r8g8b8a8_unorm, 1u, v.width, v.height, v.depth, 0u /* layerCount */,
          1u /* faceCount */, 1u /* levelCount */, 0u /* supercompressionScheme */})
        put32(out, field);
    put32(out, k_dfd_offset);
    put32(out, k_dfd_bytes);
    put32(out, static_cast<std::uint32_t>(kvd_offset));
    put32(out, static_cast<std::uint32_t>(kvd.size()));
    put64(out, 0);  // sgdByteOffset: no supercompression global data
    put64(out, 0);
    put64(out, level_offset);
    put64(out, texel_bytes);
    put64(out, texel_bytes);  // uncompressedByteLength
    put32(out, k_dfd_bytes);
    put32(out, 0);  // vendorId 0 (Khronos), descriptorType 0 (basic)
    put32(out, k_dfd_version | (k_dfd_block_bytes << 16));
    put32(out, k_model_rgbsda | (k_primaries_bt709 << 8) | (k_transfer_linear << 16));
    put32(out, 0);  // texelBlockDimension 0..3: 1x1x1x1
    put32(out, 4);  // bytesPlane0 = 4
    put32(out, 0);
    for (std::uint32_t c = 0; c < 4; ++c) {
        put32(out, sample_word0(c));
        put32(out, 0);
        put32(out, 0);
        put32(out, 255);
    }
    for (std::uint8_t b : kvd) out.push_back(b);
    while (out.size() < level_offset) out.push_back(0);
    out.insert(out.end(), v.texels.begin(), v.texels.end());
    return out;
}

void write_ktx2(const std::string& path, const Rgba8Volume& volume) {
    const std::vector<std::uint8_t> bytes = encode_ktx2(volume);
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path target(path);
    if (target.has_parent_path()) {
        fs::create_directories(target.parent_path(), ec);
        if (ec) throw Error(path + ": cannot create its folder: " + ec.message());
    }
    // ".<name>.tmp.<pid>.<n>" beside the file, the name every Brume writer's temporaries have.
    static std::atomic<unsigned> counter{0};
    const fs::path temp_name = fmt::format(".{}.tmp.{}.{}", target.filename().string(),
                                           static_cast<long>(::getpid()), counter++);
    const std::string temp = (target.parent_path() / temp_name).string();
    {
        std::ofstream out(temp, std::ios::binary | std::ios::trunc);
        if (!out) throw Error(fmt::format("{}: cannot be written: {}", temp, std::strerror(errno)));
        out.write(reinterpret_cast<const char*>(bytes.data()),
                  static_cast<std::streamsize>(bytes.size()));
        out.close();
        if (!out) {
            fs::remove(temp, ec);
            throw Error(path + ": writing failed (disk full?)");
        }
    }
    fs::rename(temp, target, ec);
    if (ec) {
        std::error_code ignored;
        fs::remove(temp, ignored);
        throw Error(path + ": cannot be written: " + ec.message());
    }
}

Rgba8Volume decode_ktx2(std::span<const std::uint8_t> bytes, const std::string& source) {
    const Reader r(bytes, source);
    for (std::size_t i = 0; i < k_identifier.size(); ++i) {
        if (r.u8(i, "identifier") != k_identifier[i])
            r.fail(i, "identifier", "not a KTX 2.0 file (the 12-byte identifier differs)");
    }
    const std::uint32_t format = r.u32(12, "vkFormat");
    if (format != k_vk_format_r8g8b8a8_unorm)
        r.fail(12, "vkFormat",
               fmt::format("is {}; only {} (VK_FORMAT_R8G8B8A8_UNORM) is read here", format,
                           k_vk_format_r8g8b8a8_unorm));
    r.expect32(16, "typeSize", 1, "bytes per component of R8G8B8A8");
    Rgba8Volume v;
    v.width = read_side(r, 20, "pixelWidth");
    v.height = read_side(r, 24, "pixelHeight");
    v.depth = read_side(r, 28, "pixelDepth");
    r.expect32(32, "layerCount", 0, "not an array texture");
    r.expect32(36, "faceCount", 1, "not a cube map");
    r.expect32(40, "levelCount", 1, "one mip level");
    r.expect32(44, "supercompressionScheme", 0, "no supercompression");
    r.expect32(48, "dfdByteOffset", k_dfd_offset, "the DFD follows the level index of 1 level");
    r.expect32(52, "dfdByteLength", k_dfd_bytes, "one basic descriptor block of 4 samples");
    const std::uint64_t kvd_offset = r.u32(56, "kvdByteOffset");
    const std::uint64_t kvd_length = r.u32(60, "kvdByteLength");
    const std::uint64_t dfd_end = k_dfd_offset + k_dfd_bytes;
    if (kvd_length == 0 && kvd_offset != 0)
        r.fail(56, "kvdByteOffset",
               fmt::format("is {}; must be 0 with no key/value data", kvd_offset));
    if (kvd_length != 0 && kvd_offset != dfd_end)
        r.fail(56, "kvdByteOffset",
               fmt::format("is {}; must be {} (the key/value data follows the DFD)", kvd_offset,
                           dfd_end));
    if (kvd_length % 4 != 0)
        r.fail(60, "kvdByteLength", fmt::format("is {}; must be a multiple of 4", kvd_length));
    if (kvd_length > r.size() - std::min(r.size(), dfd_end))
        r.fail(60, "kvdByteLength",
               fmt::format("is {}; only {} bytes follow the DFD in a file of {}", kvd_length,
                           r.size() - std::min(r.size(), dfd_end), r.size()));
    r.expect64(64, "sgdByteOffset", 0, "no supercompression global data");
    r.expect64(72, "sgdByteLength", 0, "no supercompression global data");

    const std::uint64_t texel_bytes = std::uint64_t{v.width} * v.height * v.depth * 4;
    if (texel_bytes > Ktx2Limits::max_texel_bytes)
        r.fail(20, "pixelWidth",
               fmt::format("{}x{}x{} RGBA8 is {} bytes, over the reader's limit of {}", v.width,
                           v.height, v.depth, texel_bytes, Ktx2Limits::max_texel_bytes));
    const std::uint64_t level_offset = align4((kvd_length ? kvd_offset + kvd_length : dfd_end));
    r.expect64(k_level_index_offset, "level 0 byteOffset", level_offset,
               "the texels follow the metadata, 4-byte aligned");
    r.expect64(k_level_index_offset + 8, "level 0 byteLength", texel_bytes,
               fmt::format("{}x{}x{} texels of 4 bytes", v.width, v.height, v.depth));
    r.expect64(k_level_index_offset + 16, "level 0 uncompressedByteLength", texel_bytes,
               "no supercompression: equal to byteLength");
    if (r.size() < level_offset + texel_bytes)
        r.fail(level_offset, "level 0 texels",
               fmt::format("the file has {} bytes; the level ends at byte {} (truncated)", r.size(),
                           level_offset + texel_bytes));
    if (r.size() > level_offset + texel_bytes)
        r.fail(
            level_offset + texel_bytes, "end of file",
            fmt::format("{} bytes follow the last level", r.size() - level_offset - texel_bytes));

    check_dfd(r);
    if (kvd_length) check_kvd(r, kvd_offset, kvd_length);
    for (std::uint64_t i = kvd_length ? kvd_offset + kvd_length : dfd_end; i < level_offset; ++i)
        if (r.u8(i, "mipPadding") != 0) r.fail(i, "mipPadding", "must be 0");

    // Every size is now checked against the bytes present: this allocation is the file's.
    const auto first = bytes.begin() + static_cast<std::ptrdiff_t>(level_offset);
    v.texels.assign(first, first + static_cast<std::ptrdiff_t>(texel_bytes));
    return v;
}

Rgba8Volume read_ktx2(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw Error(path + ": no such file (a KTX2 texture)");
    const std::uint64_t size = fs::file_size(path, ec);
    if (ec) throw Error(path + ": cannot read its size: " + ec.message());
    if (size > Ktx2Limits::max_file_bytes)
        throw Error(fmt::format("{}: {} bytes, over the reader's limit of {}", path, size,
                                Ktx2Limits::max_file_bytes));
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
    std::ifstream in(path, std::ios::binary);
    if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size)))
        throw Error(path + ": cannot be read");
    return decode_ktx2(bytes, path);
}

}  // namespace brume::voxel
