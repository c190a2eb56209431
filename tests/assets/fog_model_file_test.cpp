// The .brumefog format: round trip, and every truncation, bit flip and inflated count of a
// valid file refused with an error naming the file and the offset (never a crash, a hang or
// a huge allocation).
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "bake_fixtures.h"
#include "brume/error.h"
#include "support/test_files.h"
#include "voxel/fog_model_file.h"

namespace brume {
namespace {

// A small valid model: a sphere of 7.5 m at 1 m voxels, 2 x 2 x 2 tiles (33 KB).
const assets::BakedModel& small_model() {
    static const assets::BakedModel m =
        test::bake_recipe_text(test::sphere_recipe(7.5, 1.0, 0.5), 1.0).model;
    return m;
}

// Opens the bytes and reads every compressed tile; throws what the reader throws.
void read_all(const std::string& bytes) {
    voxel::FogModelFile f = voxel::FogModelFile::from_bytes("m.brumefog", bytes);
    for (std::size_t i = 0; i < f.tiles().size(); ++i)
        if (f.tiles()[i].kind == voxel::TileKind::compressed) (void)f.read_payload(i);
}

void put_u32(std::string& b, std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b[at + i] = char(v >> (8 * i));
}
// Re-seals the header's CRC after an edit, so the edit itself is what the reader meets.
void reseal(std::string& b) {
    put_u32(b, 252, voxel::crc32(b.data(), 252));
}

class FogModelFileTest : public test::TempDirTest {};

TEST_F(FogModelFileTest, RoundTripsThroughAFile) {
    const assets::BakedModel& m = small_model();
    const std::string path = this->path("m.brumefog");
    assets::write_fog_model(path, m);
    // Written under a temporary name and renamed: nothing else is left in the folder.
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir_), {}), 1);
    voxel::FogModelFile f = voxel::FogModelFile::open(path);
    const auto& h = f.header();
    EXPECT_EQ(h.version, voxel::FOG_MODEL_VERSION);
    EXPECT_EQ(h.voxel_size, m.header.voxel_size);
    EXPECT_EQ(h.origin, m.header.origin);
    EXPECT_EQ(h.bounds_min, m.header.bounds_min);
    EXPECT_EQ(h.bounds_max, m.header.bounds_max);
    EXPECT_EQ(h.grid.tiles, m.header.grid.tiles);
    EXPECT_EQ(h.payload_count, m.payloads.size());
    EXPECT_EQ(h.distance_range, m.header.distance_range);
    EXPECT_EQ(h.density_scale, m.header.density_scale);
    EXPECT_EQ(h.stats.baked_mass, m.header.stats.baked_mass);
    EXPECT_EQ(h.stats.distance_max_error, m.header.stats.distance_max_error);
    EXPECT_EQ(h.file_size, std::filesystem::file_size(path));
    ASSERT_EQ(f.tiles().size(), m.entries.size());
    for (std::size_t i = 0; i < m.entries.size(); ++i) {
        const auto& a = f.tiles()[i];
        const auto& b = m.entries[i];
        EXPECT_EQ(a.kind, b.kind);
        EXPECT_EQ(a.density, b.density);
        EXPECT_EQ(a.distance, b.distance);
        EXPECT_EQ(a.offset, b.offset);
        if (a.kind != voxel::TileKind::compressed) continue;
        const voxel::TilePayload p = f.read_payload(i);
        const std::size_t k = (a.offset - h.payload_offset) / voxel::FOG_TILE_PAYLOAD_BYTES;
        EXPECT_EQ(p.distance, m.payloads[k].distance);
        EXPECT_EQ(p.density, m.payloads[k].density);
    }
}

// Every length short of the whole file: the header's size or the recorded file size says
// what is missing, naming the offset.
TEST(FogModelFormat, EveryTruncationIsRefused) {
    const std::string bytes = assets::fog_model_bytes(small_model());
    for (std::size_t n = 0; n < bytes.size(); ++n)
        EXPECT_THROW(read_all(bytes.substr(0, n)), Error) << "length " << n;
    EXPECT_EQ(test::error_message_of([&] { read_all(bytes.substr(0, 100)); }),
              "m.brumefog: offset 100: truncated: the header needs 256 bytes, the file has 100");
    EXPECT_EQ(test::error_message_of([&] { read_all(bytes.substr(0, 1000)); }),
              fmt::format("m.brumefog: offset 1000: the file has 1000 bytes where the header says "
                          "{} (truncated)",
                          bytes.size()));
    EXPECT_NO_THROW(read_all(bytes));
}

// CRC-32 detects every single-bit error, so every bit flip of the header, the table and (every
// 7th bit of) the payloads is refused: by a checksum, or by a field check before it.
TEST(FogModelFormat, EveryBitFlipIsRefused) {
    const std::string bytes = assets::fog_model_bytes(small_model());
    const std::size_t table_end = 256 + small_model().entries.size() * 24 + 4;
    std::size_t flips = 0;
    for (std::size_t bit = 0; bit < bytes.size() * 8; bit += bit < table_end * 8 ? 1 : 7) {
        std::string b = bytes;
        b[bit / 8] = char(b[bit / 8] ^ (1 << (bit % 8)));
        EXPECT_THROW(read_all(b), Error) << "bit " << bit;
        ++flips;
    }
    EXPECT_GE(flips, 5000u);
}

// Random multi-byte mutations (seeded, so the same every run): each is refused, the chance of
// a CRC-32 collision (2^-32 each) being negligible over 3000.
TEST(FogModelFormat, RandomMutationsAreRefused) {
    const std::string bytes = assets::fog_model_bytes(small_model());
    std::mt19937 rng(2024);
    for (int i = 0; i < 3000; ++i) {
        std::string b = bytes;
        const int edits = 1 + int(rng() % 8);
        for (int e = 0; e < edits; ++e) b[rng() % b.size()] = char(rng());
        if (b == bytes) continue;
        EXPECT_THROW(read_all(b), Error) << "mutation " << i;
    }
}

// Inflated counts, with the header's CRC re-sealed so the count check itself must refuse
// them, before anything of that size is allocated.
TEST(FogModelFormat, InflatedCountsAreRefused) {
    const std::string bytes = assets::fog_model_bytes(small_model());
    const auto& h = small_model().header;
    {
        std::string b = bytes;
        put_u32(b, 108, 0xFFFFFFFFu);  // tile count
        reseal(b);
        EXPECT_EQ(test::error_message_of([&] { read_all(b); }),
                  fmt::format("m.brumefog: offset 108: tile count 4294967295 is not the grid's {} "
                              "x {} x {}",
                              h.grid.tiles.x, h.grid.tiles.y, h.grid.tiles.z));
    }
    {
        std::string b = bytes;
        put_u32(b, 96, 4096);  // tiles along x: 4096 x 4096 x 4096 is over the limit
        put_u32(b, 100, 4096);
        put_u32(b, 104, 4096);
        put_u32(b, 108, 0);
        reseal(b);
        EXPECT_EQ(test::error_message_of([&] { read_all(b); }),
                  "m.brumefog: offset 108: tile count 0 is not the grid's 4096 x 4096 x 4096");
    }
    {
        std::string b = bytes;
        put_u32(b, 96, 4097);
        reseal(b);
        EXPECT_EQ(test::error_message_of([&] { read_all(b); }),
                  "m.brumefog: offset 96: 4097 tiles along an axis is outside [1, 4096]");
    }
    {
        std::string b = bytes;
        put_u32(b, 96, 1024);  // a consistent grid of 2^20 tiles: the file is far too short
        put_u32(b, 100, 1024);
        put_u32(b, 104, 1);
        put_u32(b, 108, 1u << 20);
        reseal(b);
        const std::string e = test::error_message_of([&] { read_all(b); });
        EXPECT_NE(e.find("m.brumefog: offset 144: payload offset"), std::string::npos) << e;
    }
    {
        std::string b = bytes;
        put_u32(b, 112, 0x7FFFFFFFu);  // payload count
        reseal(b);
        EXPECT_EQ(test::error_message_of([&] { read_all(b); }),
                  fmt::format("m.brumefog: offset 112: 2147483647 payloads is more than the {} "
                              "tiles",
                              h.tile_count));
    }
    {
        std::string b = bytes;
        put_u32(b, 152, 0xFFFFFFFFu);  // file size, low half
        reseal(b);
        const std::string e = test::error_message_of([&] { read_all(b); });
        EXPECT_NE(e.find("m.brumefog: offset 152: file size"), std::string::npos) << e;
    }
}

TEST(FogModelFormat, NewerVersionAndBadChecksumsAreNamed) {
    const std::string bytes = assets::fog_model_bytes(small_model());
    {
        std::string b = bytes;
        put_u32(b, 8, 2);
        EXPECT_EQ(test::error_message_of([&] { read_all(b); }),
                  "m.brumefog: offset 8: format version 2 is newer than this build reads (1)");
    }
    {
        std::string b = bytes;
        b[20] = char(b[20] ^ 0x10);  // inside the voxel size
        const std::string e = test::error_message_of([&] { read_all(b); });
        EXPECT_NE(e.find("m.brumefog: offset 252: header checksum mismatch"), std::string::npos)
            << e;
    }
    {
        std::string b = bytes;
        b[260] = char(b[260] ^ 1);  // the first table entry
        const std::string e = test::error_message_of([&] { read_all(b); });
        EXPECT_NE(e.find(fmt::format("m.brumefog: offset {}: tile table checksum mismatch",
                                     256 + small_model().entries.size() * 24)),
                  std::string::npos)
            << e;
    }
    {
        std::string b = bytes;
        b[b.size() - 1] = char(b[b.size() - 1] ^ 1);  // the last payload
        const std::string e = test::error_message_of([&] { read_all(b); });
        EXPECT_NE(e.find("payload checksum mismatch"), std::string::npos) << e;
        EXPECT_EQ(e.rfind("m.brumefog: offset ", 0), 0u) << e;
    }
    {
        std::string b = bytes;
        std::memcpy(b.data(), "BRUMEFOX", 8);
        EXPECT_EQ(test::error_message_of([&] { read_all(b); }),
                  "m.brumefog: offset 0: not a Brume fog model (the magic is not \"BRUMEFOG\")");
    }
}

// A model that cannot be written (its folder is a file) is refused, and nothing is left.
TEST_F(FogModelFileTest, UnwritableTargetIsRefused) {
    const std::string blocker = this->path("blocker");
    std::ofstream(blocker) << "a file, not a folder";
    const std::string path = blocker + "/m.brumefog";
    EXPECT_EQ(test::error_message_of([&] {
                  assets::write_fog_model(path, small_model());
              }).rfind(path + ": cannot write the fog model", 0),
              0u);
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir_), {}), 1);
}

TEST_F(FogModelFileTest, MissingFileIsNamed) {
    const std::string path = this->path("none.brumefog");
    EXPECT_EQ(test::error_message_of([&] { voxel::FogModelFile::open(path); }),
              path + ": cannot open the fog model");
}

}  // namespace
}  // namespace brume
