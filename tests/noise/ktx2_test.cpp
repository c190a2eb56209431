// KTX2 files of the detail noise (src/voxel/ktx2.h): the layout byte by byte, the round trip,
// and the refusal of every truncation, every bit flip of the metadata and inflated counts,
// plus thousands of random mutations that must each be refused or read back consistently.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "brume/error.h"
#include "shared/detail_noise.h"
#include "support/test_files.h"
#include "voxel/ktx2.h"

namespace brume {
namespace {

using test::error_message_of;
using voxel::decode_ktx2;
using voxel::encode_ktx2;
using voxel::Rgba8Volume;

Rgba8Volume test_volume(std::uint32_t w, std::uint32_t h, std::uint32_t d) {
    Rgba8Volume v{w, h, d, {}};
    v.texels.resize(std::size_t{w} * h * d * 4);
    for (std::size_t i = 0; i < v.texels.size(); ++i)
        v.texels[i] = static_cast<std::uint8_t>(i * 37 + i / 7);
    return v;
}

std::uint32_t u32_at(const std::vector<std::uint8_t>& b, std::size_t o) {
    return std::uint32_t(b[o]) | std::uint32_t(b[o + 1]) << 8 | std::uint32_t(b[o + 2]) << 16 |
           std::uint32_t(b[o + 3]) << 24;
}
void put_u32(std::vector<std::uint8_t>& b, std::size_t o, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b[o + i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put_u64(std::vector<std::uint8_t>& b, std::size_t o, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) b[o + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

// Where the metadata ends and the texels begin (the level's byteOffset).
std::size_t level_offset(const std::vector<std::uint8_t>& b) {
    return u32_at(b, 80);
}

TEST(Ktx2, LayoutFollowsTheSpecification) {
    const std::vector<std::uint8_t> b = encode_ktx2(test_volume(4, 3, 2));
    const std::uint8_t id[12] = {0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32,
                                 0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A};
    EXPECT_EQ(std::memcmp(b.data(), id, 12), 0);
    EXPECT_EQ(u32_at(b, 12), 37u);  // VK_FORMAT_R8G8B8A8_UNORM
    EXPECT_EQ(u32_at(b, 16), 1u);   // typeSize
    EXPECT_EQ(u32_at(b, 20), 4u);
    EXPECT_EQ(u32_at(b, 24), 3u);
    EXPECT_EQ(u32_at(b, 28), 2u);
    EXPECT_EQ(u32_at(b, 32), 0u);  // layerCount: not an array
    EXPECT_EQ(u32_at(b, 36), 1u);  // faceCount
    EXPECT_EQ(u32_at(b, 40), 1u);  // levelCount
    EXPECT_EQ(u32_at(b, 44), 0u);  // no supercompression
    EXPECT_EQ(u32_at(b, 48), 104u);
    EXPECT_EQ(u32_at(b, 52), 92u);  // dfdTotalSize + a 24-byte block + 4 samples of 16
    EXPECT_EQ(u32_at(b, 56), 196u);
    EXPECT_EQ(u32_at(b, 104), 92u);
    EXPECT_EQ(u32_at(b, 112), 2u | (88u << 16));             // KDF version 2, block of 88 bytes
    EXPECT_EQ(u32_at(b, 116), 1u | (1u << 8) | (1u << 16));  // RGBSDA, BT.709, linear
    EXPECT_EQ(u32_at(b, 124), 4u);                           // bytesPlane0
    EXPECT_EQ(u32_at(b, 132 + 48), 24u | (7u << 16) | (15u << 24));  // alpha sample
    const std::size_t kvd_length = u32_at(b, 60);
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data()) + 200), "KTXwriter");
    EXPECT_EQ(level_offset(b), (196 + kvd_length + 3) / 4 * 4);
    EXPECT_EQ(b.size(), level_offset(b) + 4 * 3 * 2 * 4);
}

TEST(Ktx2, RoundTripsThroughAFile) {
    test::TempDir dir("ktx2");
    const Rgba8Volume v = test_volume(5, 4, 3);
    const std::string path = dir.file("sub/noise.ktx2");
    voxel::write_ktx2(path, v);
    const Rgba8Volume r = voxel::read_ktx2(path);
    EXPECT_EQ(r.width, 5u);
    EXPECT_EQ(r.height, 4u);
    EXPECT_EQ(r.depth, 3u);
    EXPECT_EQ(r.texels, v.texels);
    // Written under a temporary name and renamed: nothing else is left in the folder.
    std::size_t files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir.path() / "sub")) {
        EXPECT_EQ(e.path().filename(), "noise.ktx2");
        ++files;
    }
    EXPECT_EQ(files, 1u);
}

TEST(Ktx2, AFailedWriteLeavesNoFile) {
    test::TempDir dir("ktx2");
    Rgba8Volume bad = test_volume(2, 2, 2);
    bad.texels.pop_back();
    EXPECT_EQ(error_message_of([&] { voxel::write_ktx2(dir.file("x.ktx2"), bad); }),
              "KTX2: 31 bytes of texels given for 2x2x2 RGBA8 (32 expected)");
    EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
    // A folder where the file should be: refused by name, no temporary left behind.
    std::filesystem::create_directories(dir.path() / "taken.ktx2");
    const std::string message =
        error_message_of([&] { voxel::write_ktx2(dir.file("taken.ktx2"), test_volume(2, 2, 2)); });
    EXPECT_EQ(message.rfind(dir.file("taken.ktx2") + ": cannot be written", 0), 0u) << message;
    std::size_t entries = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
        (void)e;
        ++entries;
    }
    EXPECT_EQ(entries, 1u);
}

TEST(Ktx2, RefusesWithFileOffsetAndReason) {
    const std::vector<std::uint8_t> good = encode_ktx2(test_volume(4, 4, 4));
    auto refused = [](std::vector<std::uint8_t> b) {
        return error_message_of([&] { decode_ktx2(b, "n.ktx2"); });
    };
    std::vector<std::uint8_t> b = good;
    b[5] ^= 1;
    EXPECT_EQ(refused(b),
              "n.ktx2: offset 5 (identifier): not a KTX 2.0 file (the 12-byte "
              "identifier differs)");
    b = good;
    put_u32(b, 12, 43);  // VK_FORMAT_R8G8B8A8_SRGB
    EXPECT_EQ(refused(b),
              "n.ktx2: offset 12 (vkFormat): is 43; only 37 "
              "(VK_FORMAT_R8G8B8A8_UNORM) is read here");
    b = good;
    put_u32(b, 28, 0);
    EXPECT_EQ(refused(b),
              "n.ktx2: offset 28 (pixelDepth): is 0; must be in [1, 1024] (a 3D "
              "texture within the reader's limit)");
    b = good;
    put_u32(b, 40, 0);
    EXPECT_EQ(refused(b), "n.ktx2: offset 40 (levelCount): is 0; must be 1 (one mip level)");
    b = good;
    b[118] = 2;  // sRGB transfer
    EXPECT_EQ(refused(b),
              "n.ktx2: offset 118 (DFD transferFunction): is 2; must be 1 (linear: "
              "the format is UNORM, not sRGB)");
    const std::string texels = std::to_string(level_offset(good));
    const std::string size = std::to_string(good.size());
    b = good;
    b.resize(b.size() - 1);
    EXPECT_EQ(refused(b), "n.ktx2: offset " + texels + " (level 0 texels): the file has " +
                              std::to_string(good.size() - 1) + " bytes; the level ends at byte " +
                              size + " (truncated)");
    b = good;
    b.push_back(0);
    EXPECT_EQ(refused(b),
              "n.ktx2: offset " + size + " (end of file): 1 bytes follow the last level");
    b.assign(good.begin(), good.begin() + 30);
    EXPECT_EQ(refused(b),
              "n.ktx2: offset 28 (pixelDepth): the file ends at byte 30, inside "
              "this field (truncated)");
    EXPECT_EQ(error_message_of([] { voxel::read_ktx2("/nonexistent/n.ktx2"); }),
              "/nonexistent/n.ktx2: no such file (a KTX2 texture)");
}

TEST(Ktx2, RefusesInflatedCountsWithoutAllocating) {
    // Every size field set to huge values: each is refused by its check against the layout or
    // the bytes present, before any allocation (the reader allocates only the texels, after).
    const std::vector<std::uint8_t> good = encode_ktx2(test_volume(4, 4, 4));
    struct Field {
        std::size_t offset;
        int bytes;
    };
    const Field fields[] = {{20, 4}, {24, 4}, {28, 4}, {32, 4}, {36, 4}, {40, 4},  {52, 4},
                            {60, 4}, {72, 8}, {80, 8}, {88, 8}, {96, 8}, {104, 4}, {196, 4}};
    int refused = 0, mutated = 0;
    for (const Field& f : fields) {
        for (std::uint64_t value :
             {std::uint64_t{0xFFFFFFFF}, std::uint64_t{0x7FFFFFFF}, std::uint64_t{1} << 20,
              std::uint64_t{0xFFFFFFFFFFFFFFFF}, std::uint64_t{1} << 40}) {
            std::vector<std::uint8_t> b = good;
            if (f.bytes == 4) {
                put_u32(b, f.offset, static_cast<std::uint32_t>(value));
            } else {
                put_u64(b, f.offset, value);
            }
            if (b == good) continue;  // 2^40 in a 4-byte field is 0, which some fields hold
            ++mutated;
            const std::string m = error_message_of([&] { decode_ktx2(b, "n.ktx2"); });
            EXPECT_EQ(m.rfind("n.ktx2: offset ", 0), 0u) << m;
            ++refused;
        }
    }
    EXPECT_EQ(refused, mutated);
    EXPECT_GE(mutated, 60);
    // Dimensions within the per-side limit whose product exceeds the texel limit.
    std::vector<std::uint8_t> b = good;
    put_u32(b, 20, 1024);
    put_u32(b, 24, 1024);
    put_u32(b, 28, 1024);
    EXPECT_EQ(error_message_of([&] { decode_ktx2(b, "n.ktx2"); }),
              "n.ktx2: offset 20 (pixelWidth): 1024x1024x1024 RGBA8 is 4294967296 bytes, over "
              "the reader's limit of 1073741824");
}

TEST(Ktx2, RefusesEveryTruncation) {
    // Every prefix of a valid 4^3 file (~480 bytes) is refused, each naming an offset.
    const std::vector<std::uint8_t> good = encode_ktx2(test_volume(4, 4, 4));
    ASSERT_EQ(good.size(), level_offset(good) + 256);
    for (std::size_t n = 0; n < good.size(); ++n) {
        const std::vector<std::uint8_t> b(good.begin(), good.begin() + n);
        const std::string m = error_message_of([&] { decode_ktx2(b, "n.ktx2"); });
        ASSERT_EQ(m.rfind("n.ktx2: offset ", 0), 0u) << "prefix " << n << ": " << m;
    }
}

TEST(Ktx2, RefusesEveryBitFlipOfTheMetadata) {
    // The metadata is fully determined by the texture's size, except the text of the
    // KTXwriter entry (a free string by the specification): a flip anywhere else must be
    // refused. A flip in the writer's text (key or value) may be read, with the texels intact;
    // a flip in the texels is read with exactly that bit changed.
    const Rgba8Volume v = test_volume(4, 4, 4);
    const std::vector<std::uint8_t> good = encode_ktx2(v);
    const std::size_t kvd = 196, texels = level_offset(good);
    const std::size_t text_first = kvd + 4;
    const std::size_t text_end = text_first + u32_at(good, kvd);  // key, NUL, value, NUL
    std::size_t refused = 0, read_text = 0;
    for (std::size_t bit = 0; bit < good.size() * 8; ++bit) {
        std::vector<std::uint8_t> b = good;
        const std::size_t byte = bit / 8;
        b[byte] ^= static_cast<std::uint8_t>(1u << (bit % 8));
        if (byte >= texels) {
            const Rgba8Volume r = decode_ktx2(b, "n.ktx2");
            ASSERT_EQ(r.texels[byte - texels], b[byte]);
            continue;
        }
        bool threw = false;
        try {
            const Rgba8Volume r = decode_ktx2(b, "n.ktx2");
            ASSERT_EQ(r.texels, v.texels) << "bit " << bit;
        } catch (const Error& e) {
            threw = true;
            ASSERT_EQ(std::string(e.what()).rfind("n.ktx2: offset ", 0), 0u) << e.what();
        }
        const bool in_text = byte >= text_first && byte < text_end;
        if (!in_text) {
            ASSERT_TRUE(threw) << "a flip of bit " << bit % 8 << " of byte " << byte << " was read";
        }
        refused += threw;
        read_text += !threw;
    }
    // All metadata flips but the text's are refused (the NUL terminators' flips are too).
    EXPECT_GE(refused, (texels - (text_end - text_first)) * 8);
    EXPECT_GT(read_text, 0u);
    EXPECT_GE(good.size() * 8, 3000u);
}

TEST(Ktx2, SurvivesRandomMutations) {
    // 4000 deterministic mutations (1 to 8 random bytes set to random values, sometimes with a
    // truncation or an appended tail): each is refused with a located message or decodes to a
    // volume whose texels are exactly the file's level bytes (the reader's only promise).
    const std::vector<std::uint8_t> good = encode_ktx2(test_volume(4, 4, 4));
    std::uint32_t state = 77;
    auto next = [&state]() {
        return state = shd::detail_noise_hash(glm::uvec4(state, 1u, 2u, 3u)).x;
    };
    std::size_t refused = 0;
    for (int i = 0; i < 4000; ++i) {
        std::vector<std::uint8_t> b = good;
        const std::uint32_t edits = 1 + next() % 8;
        for (std::uint32_t e = 0; e < edits; ++e) {
            // Most edits in the metadata, where the structure is.
            const std::size_t at =
                next() % 4 == 0 ? next() % b.size() : next() % level_offset(good);
            b[at] = static_cast<std::uint8_t>(next());
        }
        if (next() % 8 == 0) b.resize(next() % b.size());
        if (next() % 16 == 0) b.insert(b.end(), next() % 64, 0);
        try {
            const Rgba8Volume r = decode_ktx2(b, "m.ktx2");
            const std::size_t offset = level_offset(b);
            ASSERT_EQ(r.texels.size(), std::size_t{r.width} * r.height * r.depth * 4);
            ASSERT_TRUE(std::equal(r.texels.begin(), r.texels.end(), b.begin() + offset));
        } catch (const Error& e) {
            ASSERT_EQ(std::string(e.what()).rfind("m.ktx2: offset ", 0), 0u) << e.what();
            ++refused;
        }
    }
    EXPECT_GT(refused, 3000u);  // nearly every edit of the metadata breaks it
}

TEST(Ktx2, ReadsTheSeedCorpus) {
    // fuzz/corpus/noise/ holds valid files for the fuzzer to start from.
    const std::string dir = BRUME_SOURCE_DIR "/fuzz/corpus/noise";
    std::size_t read = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        const Rgba8Volume r = voxel::read_ktx2(e.path().string());
        EXPECT_GE(r.width, 1u);
        ++read;
    }
    EXPECT_GE(read, 1u);
}

}  // namespace
}  // namespace brume
