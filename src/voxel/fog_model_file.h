// The baked fog model file (.brumefog; byte by byte in docs/fog_model_format.md): a header,
// a tile table and the compressed payloads, each section with its CRC-32, little-endian.
// The reader is runtime code: open() reads and checks the header and the table only, and
// read_payload() seeks to one tile's payload, so a cache can stream tiles on demand.
//
// Every count is checked against a limit and against the file's real size before anything
// is allocated, and every failure (truncation, a bad checksum, an inflated count, a newer
// version) throws brume::Error "<file>: offset <n>: <reason>".
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <istream>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "voxel/block_decode.h"
#include "voxel/fog_tile.h"

namespace brume::voxel {

inline constexpr char FOG_MODEL_MAGIC[8] = {'B', 'R', 'U', 'M', 'E', 'F', 'O', 'G'};
inline constexpr std::uint32_t FOG_MODEL_VERSION = 1;
inline constexpr std::uint32_t FOG_MODEL_HEADER_BYTES = 256;
inline constexpr std::uint32_t FOG_MODEL_ENTRY_BYTES = 24;
// One compressed tile: the distance layer (BC1, scalar encoding) then the density (BC4).
inline constexpr std::uint32_t FOG_TILE_LAYER_BYTES = shd::FOG_TILE_BLOCKS * 8u;
inline constexpr std::uint32_t FOG_TILE_PAYLOAD_BYTES = 2u * FOG_TILE_LAYER_BYTES;

// What a reader accepts: a table of at most 2^20 tiles (24 MiB), at most 4096 tiles along
// an axis (61 km at 1 m voxels), and voxel sizes in (0, 1e6] m.
struct FogModelLimits {
    static constexpr std::uint32_t max_tiles = 1u << 20;
    static constexpr std::uint32_t max_tiles_per_axis = 4096;
    static constexpr double max_voxel_size = 1e6;
};

// What the bake measured, kept in the file so `brume inspect` can show it.
struct FogModelStats {
    std::uint32_t empty_tiles = 0, uniform_tiles = 0, compressed_tiles = 0;
    double source_mass = 0.0;   // integral of the source density (density x m^3)
    double lattice_mass = 0.0;  // the down-sampled lattice's, before encoding
    double baked_mass = 0.0;    // the decoded tiles' (each lattice point counted once)
    // Encoding error of the compressed tiles, decoded against the lattice they encode.
    float density_max_error = 0.0f, density_rms_error = 0.0f;
    float distance_max_error = 0.0f, distance_rms_error = 0.0f;  // metres
    // Largest (decoded - lattice) distance: <= 0 when the encoding is conservative.
    float distance_max_overshoot = 0.0f;
    // How far the stored distance may be below the true distance (metres; docs).
    float distance_bound = 0.0f;
};

struct FogModelHeader {
    std::uint32_t version = FOG_MODEL_VERSION;
    double voxel_size = 0.0;                      // metres between lattice points
    glm::dvec3 origin{0.0};                       // model-space position of lattice point 0
    glm::dvec3 bounds_min{0.0}, bounds_max{0.0};  // the source's fog, model space
    TileGrid grid;
    std::uint32_t tile_count = 0;     // grid.count(), stored for the check
    std::uint32_t payload_count = 0;  // distinct compressed tiles
    double distance_range = 0.0;      // metres: distances stored clamped to +-range
    double density_scale = 1.0;       // stored density in [0, 1] times this
    std::uint64_t table_offset = 0, payload_offset = 0, file_size = 0;
    FogModelStats stats;
};

struct TileEntry {
    TileKind kind = TileKind::empty;
    float density = 0.0f;      // empty and uniform tiles: the tile's value
    float distance = 0.0f;     // metres; empty and uniform tiles
    std::uint32_t crc = 0;     // compressed: CRC-32 of the payload
    std::uint64_t offset = 0;  // compressed: byte offset of the payload
};

struct TilePayload {
    std::array<bc::Block8, shd::FOG_TILE_BLOCKS> distance{};  // BC1 scalar encoding
    std::array<bc::Block8, shd::FOG_TILE_BLOCKS> density{};   // BC4
};

// CRC-32 (ISO-HDLC: reflected polynomial 0xEDB88320, initial and final xor 0xFFFFFFFF),
// continued from `crc` (0 to start).
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

// The byte layout, shared by the reader and the writer (src/assets/fog_model_writer.h).
// The header's offsets, size and CRC are filled from the counts.
std::array<std::uint8_t, FOG_MODEL_HEADER_BYTES> encode_header(const FogModelHeader& header);
std::vector<std::uint8_t> encode_table(const std::vector<TileEntry>& entries);
std::array<std::uint8_t, FOG_TILE_PAYLOAD_BYTES> encode_payload(const TilePayload& payload);
// The offsets and size that follow from the counts (table, payloads, file).
void place_sections(FogModelHeader& header);

class FogModelFile {
public:
    // Reads and checks the header and the tile table. `name` names the file in messages.
    static FogModelFile open(const std::string& path);
    static FogModelFile from_bytes(std::string name, std::string bytes);

    const std::string& name() const { return name_; }
    const FogModelHeader& header() const { return header_; }
    const std::vector<TileEntry>& tiles() const { return tiles_; }

    // The compressed payload of tile `index` (which must be a compressed tile), read by
    // seeking and checked against the table's CRC. One reader per thread: the file position
    // is shared.
    TilePayload read_payload(std::uint64_t index);

private:
    FogModelFile(std::string name, std::unique_ptr<std::istream> in, std::uint64_t size);
    void read_sections();

    std::string name_;
    std::unique_ptr<std::istream> in_;
    std::uint64_t size_ = 0;
    FogModelHeader header_;
    std::vector<TileEntry> tiles_;
};

}  // namespace brume::voxel
