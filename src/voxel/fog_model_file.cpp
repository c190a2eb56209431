#include "voxel/fog_model_file.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "brume/error.h"

namespace brume::voxel {

namespace {

// ---- Little-endian fields ---------------------------------------------------------------

void put_u32(std::uint8_t* p, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) p[i] = std::uint8_t(v >> (8 * i));
}
void put_u64(std::uint8_t* p, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) p[i] = std::uint8_t(v >> (8 * i));
}
void put_f32(std::uint8_t* p, float v) {
    put_u32(p, std::bit_cast<std::uint32_t>(v));
}
void put_f64(std::uint8_t* p, double v) {
    put_u64(p, std::bit_cast<std::uint64_t>(v));
}
void put_dvec3(std::uint8_t* p, glm::dvec3 v) {
    for (int i = 0; i < 3; ++i) put_f64(p + 8 * i, v[i]);
}

std::uint32_t get_u32(const std::uint8_t* p) {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= std::uint32_t(p[i]) << (8 * i);
    return v;
}
std::uint64_t get_u64(const std::uint8_t* p) {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= std::uint64_t(p[i]) << (8 * i);
    return v;
}
float get_f32(const std::uint8_t* p) {
    return std::bit_cast<float>(get_u32(p));
}
double get_f64(const std::uint8_t* p) {
    return std::bit_cast<double>(get_u64(p));
}
glm::dvec3 get_dvec3(const std::uint8_t* p) {
    return glm::dvec3(get_f64(p), get_f64(p + 8), get_f64(p + 16));
}

// Header field offsets (docs/fog_model_format.md).
enum HeaderOffset : std::size_t {
    h_magic = 0,
    h_version = 8,
    h_header_bytes = 12,
    h_voxel_size = 16,
    h_origin = 24,
    h_bounds_min = 48,
    h_bounds_max = 72,
    h_tiles = 96,
    h_tile_count = 108,
    h_payload_count = 112,
    h_payload_bytes = 116,
    h_distance_range = 120,
    h_density_scale = 128,
    h_table_offset = 136,
    h_payload_offset = 144,
    h_file_size = 152,
    h_kind_counts = 160,
    h_entry_bytes = 172,
    h_source_mass = 176,
    h_lattice_mass = 184,
    h_baked_mass = 192,
    h_errors = 200,  // six f32: density max, rms; distance max, rms, overshoot, bound
    h_reserved = 224,
    h_crc = 252,
};

}  // namespace

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc) {
    static const auto table = [] {
        std::array<std::uint32_t, 256> t{};
        for (std::uint32_t i = 0; i < 256; ++i) {
            std::uint32_t c = i;
            for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            t[i] = c;
        }
        return t;
    }();
    const auto* p = static_cast<const std::uint8_t*>(data);
    crc = ~crc;
    for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ p[i]) & 0xFFu] ^ (crc >> 8);
    return ~crc;
}

void place_sections(FogModelHeader& h) {
    h.tile_count = std::uint32_t(h.grid.count());
    h.table_offset = FOG_MODEL_HEADER_BYTES;
    h.payload_offset = h.table_offset + std::uint64_t(h.tile_count) * FOG_MODEL_ENTRY_BYTES + 4u;
    h.file_size = h.payload_offset + std::uint64_t(h.payload_count) * FOG_TILE_PAYLOAD_BYTES;
}

std::array<std::uint8_t, FOG_MODEL_HEADER_BYTES> encode_header(const FogModelHeader& in) {
    FogModelHeader h = in;
    place_sections(h);
    std::array<std::uint8_t, FOG_MODEL_HEADER_BYTES> b{};
    std::memcpy(b.data() + h_magic, FOG_MODEL_MAGIC, 8);
    put_u32(&b[h_version], h.version);
    put_u32(&b[h_header_bytes], FOG_MODEL_HEADER_BYTES);
    put_f64(&b[h_voxel_size], h.voxel_size);
    put_dvec3(&b[h_origin], h.origin);
    put_dvec3(&b[h_bounds_min], h.bounds_min);
    put_dvec3(&b[h_bounds_max], h.bounds_max);
    for (int i = 0; i < 3; ++i) put_u32(&b[h_tiles + 4 * i], h.grid.tiles[i]);
    put_u32(&b[h_tile_count], h.tile_count);
    put_u32(&b[h_payload_count], h.payload_count);
    put_u32(&b[h_payload_bytes], FOG_TILE_PAYLOAD_BYTES);
    put_f64(&b[h_distance_range], h.distance_range);
    put_f64(&b[h_density_scale], h.density_scale);
    put_u64(&b[h_table_offset], h.table_offset);
    put_u64(&b[h_payload_offset], h.payload_offset);
    put_u64(&b[h_file_size], h.file_size);
    put_u32(&b[h_kind_counts], h.stats.empty_tiles);
    put_u32(&b[h_kind_counts + 4], h.stats.uniform_tiles);
    put_u32(&b[h_kind_counts + 8], h.stats.compressed_tiles);
    put_u32(&b[h_entry_bytes], FOG_MODEL_ENTRY_BYTES);
    put_f64(&b[h_source_mass], h.stats.source_mass);
    put_f64(&b[h_lattice_mass], h.stats.lattice_mass);
    put_f64(&b[h_baked_mass], h.stats.baked_mass);
    const float errors[6] = {h.stats.density_max_error,      h.stats.density_rms_error,
                             h.stats.distance_max_error,     h.stats.distance_rms_error,
                             h.stats.distance_max_overshoot, h.stats.distance_bound};
    for (int i = 0; i < 6; ++i) put_f32(&b[h_errors + 4 * i], errors[i]);
    put_u32(&b[h_crc], crc32(b.data(), h_crc));
    return b;
}

std::vector<std::uint8_t> encode_table(const std::vector<TileEntry>& entries) {
    std::vector<std::uint8_t> b(entries.size() * FOG_MODEL_ENTRY_BYTES + 4u, 0);
    for (std::size_t i = 0; i < entries.size(); ++i) {
        std::uint8_t* e = b.data() + i * FOG_MODEL_ENTRY_BYTES;
        e[0] = std::uint8_t(entries[i].kind);
        put_f32(e + 4, entries[i].density);
        put_f32(e + 8, entries[i].distance);
        put_u32(e + 12, entries[i].crc);
        put_u64(e + 16, entries[i].offset);
    }
    const std::size_t n = entries.size() * FOG_MODEL_ENTRY_BYTES;
    put_u32(b.data() + n, crc32(b.data(), n));
    return b;
}

std::array<std::uint8_t, FOG_TILE_PAYLOAD_BYTES> encode_payload(const TilePayload& p) {
    std::array<std::uint8_t, FOG_TILE_PAYLOAD_BYTES> b{};
    for (std::size_t i = 0; i < shd::FOG_TILE_BLOCKS; ++i) {
        std::memcpy(b.data() + 8 * i, p.distance[i].data(), 8);
        std::memcpy(b.data() + FOG_TILE_LAYER_BYTES + 8 * i, p.density[i].data(), 8);
    }
    return b;
}

// ---- Reading ------------------------------------------------------------------------------

FogModelFile::FogModelFile(std::string name, std::unique_ptr<std::istream> in, std::uint64_t size)
    : name_(std::move(name)), in_(std::move(in)), size_(size) {}

FogModelFile FogModelFile::open(const std::string& path) {
    auto in = std::make_unique<std::ifstream>(path, std::ios::binary);
    if (!*in) throw Error(fmt::format("{}: cannot open the fog model", path));
    in->seekg(0, std::ios::end);
    const std::streamoff end = in->tellg();
    if (end < 0) throw Error(fmt::format("{}: cannot read the fog model's size", path));
    in->seekg(0);
    FogModelFile f(path, std::move(in), std::uint64_t(end));
    f.read_sections();
    return f;
}

FogModelFile FogModelFile::from_bytes(std::string name, std::string bytes) {
    const std::uint64_t size = bytes.size();
    FogModelFile f(std::move(name), std::make_unique<std::istringstream>(std::move(bytes)), size);
    f.read_sections();
    return f;
}

void FogModelFile::read_sections() {
    auto fail = [&](std::uint64_t offset, const std::string& reason) -> void {
        throw Error(fmt::format("{}: offset {}: {}", name_, offset, reason));
    };
    auto read_at = [&](std::uint64_t offset, std::uint8_t* out, std::size_t n) {
        in_->clear();
        in_->seekg(std::streamoff(offset));
        in_->read(reinterpret_cast<char*>(out), std::streamsize(n));
        if (!*in_ || std::size_t(in_->gcount()) != n) fail(offset, "read error");
    };

    if (size_ < FOG_MODEL_HEADER_BYTES)
        fail(size_, fmt::format("truncated: the header needs {} bytes, the file has {}",
                                FOG_MODEL_HEADER_BYTES, size_));
    std::array<std::uint8_t, FOG_MODEL_HEADER_BYTES> b{};
    read_at(0, b.data(), b.size());
    if (std::memcmp(b.data(), FOG_MODEL_MAGIC, 8) != 0)
        fail(0, "not a Brume fog model (the magic is not \"BRUMEFOG\")");
    FogModelHeader& h = header_;
    h.version = get_u32(&b[h_version]);
    if (h.version > FOG_MODEL_VERSION)
        fail(h_version, fmt::format("format version {} is newer than this build reads ({})",
                                    h.version, FOG_MODEL_VERSION));
    if (h.version == 0) fail(h_version, "format version 0 does not exist");
    const std::uint32_t stored_crc = get_u32(&b[h_crc]), crc = crc32(b.data(), h_crc);
    if (stored_crc != crc)
        fail(h_crc, fmt::format("header checksum mismatch (stored {:08x}, computed {:08x})",
                                stored_crc, crc));

    // Each field against what the format allows, in file order.
    if (get_u32(&b[h_header_bytes]) != FOG_MODEL_HEADER_BYTES)
        fail(h_header_bytes, fmt::format("header size {} is not {}", get_u32(&b[h_header_bytes]),
                                         FOG_MODEL_HEADER_BYTES));
    h.voxel_size = get_f64(&b[h_voxel_size]);
    if (!(h.voxel_size > 0.0 && h.voxel_size <= FogModelLimits::max_voxel_size))
        fail(h_voxel_size, fmt::format("voxel size {} m is outside (0, {}]", h.voxel_size,
                                       FogModelLimits::max_voxel_size));
    h.origin = get_dvec3(&b[h_origin]);
    h.bounds_min = get_dvec3(&b[h_bounds_min]);
    h.bounds_max = get_dvec3(&b[h_bounds_max]);
    for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(h.origin[i])) fail(h_origin + 8 * i, "the origin is not finite");
        if (!std::isfinite(h.bounds_min[i]) || !std::isfinite(h.bounds_max[i]) ||
            h.bounds_min[i] > h.bounds_max[i])
            fail(h_bounds_min + 8 * i, "the bounds are not finite and ordered");
    }
    std::uint64_t product = 1;
    for (int i = 0; i < 3; ++i) {
        const std::uint32_t n = get_u32(&b[h_tiles + 4 * i]);
        if (n == 0 || n > FogModelLimits::max_tiles_per_axis)
            fail(h_tiles + 4 * i, fmt::format("{} tiles along an axis is outside [1, {}]", n,
                                              FogModelLimits::max_tiles_per_axis));
        h.grid.tiles[i] = n;
        product *= n;
    }
    h.tile_count = get_u32(&b[h_tile_count]);
    if (h.tile_count != product)
        fail(h_tile_count, fmt::format("tile count {} is not the grid's {} x {} x {}", h.tile_count,
                                       h.grid.tiles.x, h.grid.tiles.y, h.grid.tiles.z));
    if (h.tile_count > FogModelLimits::max_tiles)
        fail(h_tile_count, fmt::format("{} tiles is above the limit of {}", h.tile_count,
                                       FogModelLimits::max_tiles));
    h.payload_count = get_u32(&b[h_payload_count]);
    if (h.payload_count > h.tile_count)
        fail(h_payload_count,
             fmt::format("{} payloads is more than the {} tiles", h.payload_count, h.tile_count));
    if (get_u32(&b[h_payload_bytes]) != FOG_TILE_PAYLOAD_BYTES)
        fail(h_payload_bytes, fmt::format("payload size {} is not {}", get_u32(&b[h_payload_bytes]),
                                          FOG_TILE_PAYLOAD_BYTES));
    h.distance_range = get_f64(&b[h_distance_range]);
    if (!(h.distance_range > 0.0 && std::isfinite(h.distance_range)))
        fail(h_distance_range, fmt::format("distance range {} is not positive", h.distance_range));
    h.density_scale = get_f64(&b[h_density_scale]);
    if (!(h.density_scale > 0.0 && std::isfinite(h.density_scale)))
        fail(h_density_scale, fmt::format("density scale {} is not positive", h.density_scale));
    FogModelHeader placed = h;
    place_sections(placed);
    h.table_offset = get_u64(&b[h_table_offset]);
    h.payload_offset = get_u64(&b[h_payload_offset]);
    h.file_size = get_u64(&b[h_file_size]);
    if (h.table_offset != placed.table_offset)
        fail(h_table_offset,
             fmt::format("table offset {} is not {}", h.table_offset, placed.table_offset));
    if (h.payload_offset != placed.payload_offset)
        fail(h_payload_offset, fmt::format("payload offset {} is not {} (after {} table entries)",
                                           h.payload_offset, placed.payload_offset, h.tile_count));
    if (h.file_size != placed.file_size)
        fail(h_file_size, fmt::format("file size {} is not {} (for {} payloads)", h.file_size,
                                      placed.file_size, h.payload_count));
    if (size_ != h.file_size)
        fail(std::min(size_, h.file_size),
             fmt::format("the file has {} bytes where the header says {}{}", size_, h.file_size,
                         size_ < h.file_size ? " (truncated)" : " (trailing bytes)"));
    h.stats.empty_tiles = get_u32(&b[h_kind_counts]);
    h.stats.uniform_tiles = get_u32(&b[h_kind_counts + 4]);
    h.stats.compressed_tiles = get_u32(&b[h_kind_counts + 8]);
    if (std::uint64_t(h.stats.empty_tiles) + h.stats.uniform_tiles + h.stats.compressed_tiles !=
        h.tile_count)
        fail(h_kind_counts, "the tile counts by kind do not add up to the tile count");
    if (h.payload_count > h.stats.compressed_tiles ||
        (h.stats.compressed_tiles > 0 && h.payload_count == 0))
        fail(h_payload_count, fmt::format("{} payloads for {} compressed tiles", h.payload_count,
                                          h.stats.compressed_tiles));
    if (get_u32(&b[h_entry_bytes]) != FOG_MODEL_ENTRY_BYTES)
        fail(h_entry_bytes, fmt::format("table entry size {} is not {}", get_u32(&b[h_entry_bytes]),
                                        FOG_MODEL_ENTRY_BYTES));
    h.stats.source_mass = get_f64(&b[h_source_mass]);
    h.stats.lattice_mass = get_f64(&b[h_lattice_mass]);
    h.stats.baked_mass = get_f64(&b[h_baked_mass]);
    float* errors[6] = {&h.stats.density_max_error,      &h.stats.density_rms_error,
                        &h.stats.distance_max_error,     &h.stats.distance_rms_error,
                        &h.stats.distance_max_overshoot, &h.stats.distance_bound};
    for (int i = 0; i < 6; ++i) {
        *errors[i] = get_f32(&b[h_errors + 4 * i]);
        if (!std::isfinite(*errors[i])) fail(h_errors + 4 * i, "a bake statistic is not finite");
    }
    for (std::size_t i = h_reserved; i < h_crc; ++i)
        if (b[i] != 0) fail(i, "reserved header bytes are not zero");

    // The table, whose size the checks above bound by the file's own size.
    const std::size_t table_bytes = std::size_t(h.tile_count) * FOG_MODEL_ENTRY_BYTES;
    std::vector<std::uint8_t> t(table_bytes + 4u);
    read_at(h.table_offset, t.data(), t.size());
    const std::uint32_t table_crc = get_u32(t.data() + table_bytes);
    if (table_crc != crc32(t.data(), table_bytes))
        fail(h.table_offset + table_bytes,
             fmt::format("tile table checksum mismatch (stored {:08x}, computed {:08x})", table_crc,
                         crc32(t.data(), table_bytes)));
    tiles_.resize(h.tile_count);
    std::uint32_t counts[3] = {0, 0, 0};
    for (std::size_t i = 0; i < h.tile_count; ++i) {
        const std::uint8_t* e = t.data() + i * FOG_MODEL_ENTRY_BYTES;
        const std::uint64_t at = h.table_offset + i * FOG_MODEL_ENTRY_BYTES;
        if (e[0] > std::uint8_t(TileKind::compressed))
            fail(at, fmt::format("tile {} has kind {}, not 0 (empty), 1 (uniform) or 2 "
                                 "(compressed)",
                                 i, e[0]));
        if (e[1] || e[2] || e[3]) fail(at + 1, fmt::format("tile {}: padding is not zero", i));
        TileEntry& entry = tiles_[i];
        entry.kind = TileKind(e[0]);
        entry.density = get_f32(e + 4);
        entry.distance = get_f32(e + 8);
        entry.crc = get_u32(e + 12);
        entry.offset = get_u64(e + 16);
        ++counts[e[0]];
        if (entry.kind == TileKind::compressed) {
            const std::uint64_t rel = entry.offset - h.payload_offset;
            if (entry.offset < h.payload_offset || rel % FOG_TILE_PAYLOAD_BYTES != 0 ||
                rel / FOG_TILE_PAYLOAD_BYTES >= h.payload_count)
                fail(at + 16, fmt::format("tile {}: payload offset {} is not one of the {} "
                                          "payloads",
                                          i, entry.offset, h.payload_count));
            if (entry.density != 0.0f || entry.distance != 0.0f)
                fail(at + 4, fmt::format("tile {}: a compressed tile holds no values", i));
        } else {
            if (entry.crc != 0 || entry.offset != 0)
                fail(at + 12, fmt::format("tile {}: an {} tile has no payload", i,
                                          tile_kind_name(entry.kind)));
            if (!(entry.density >= 0.0f && entry.density <= h.density_scale))
                fail(at + 4, fmt::format("tile {}: density {} is outside [0, {}]", i, entry.density,
                                         h.density_scale));
            if (!(std::fabs(entry.distance) <= h.distance_range))
                fail(at + 8, fmt::format("tile {}: distance {} is outside +-{}", i, entry.distance,
                                         h.distance_range));
            if (entry.kind == TileKind::empty && entry.density != 0.0f)
                fail(at + 4, fmt::format("tile {}: an empty tile has density 0", i));
        }
    }
    if (counts[0] != h.stats.empty_tiles || counts[1] != h.stats.uniform_tiles ||
        counts[2] != h.stats.compressed_tiles)
        fail(h_kind_counts, fmt::format("the table holds {} empty, {} uniform, {} compressed tiles "
                                        "where the header says {}, {}, {}",
                                        counts[0], counts[1], counts[2], h.stats.empty_tiles,
                                        h.stats.uniform_tiles, h.stats.compressed_tiles));
}

TilePayload FogModelFile::read_payload(std::uint64_t index) {
    if (index >= tiles_.size())
        throw Error(
            fmt::format("{}: tile {} does not exist ({} tiles)", name_, index, tiles_.size()));
    const TileEntry& e = tiles_[index];
    if (e.kind != TileKind::compressed)
        throw Error(
            fmt::format("{}: tile {} is {}, not compressed", name_, index, tile_kind_name(e.kind)));
    std::array<std::uint8_t, FOG_TILE_PAYLOAD_BYTES> b{};
    in_->clear();
    in_->seekg(std::streamoff(e.offset));
    in_->read(reinterpret_cast<char*>(b.data()), std::streamsize(b.size()));
    if (!*in_ || std::size_t(in_->gcount()) != b.size())
        throw Error(fmt::format("{}: offset {}: tile {}: read error", name_, e.offset, index));
    const std::uint32_t crc = crc32(b.data(), b.size());
    if (crc != e.crc)
        throw Error(
            fmt::format("{}: offset {}: tile {} payload checksum mismatch (stored {:08x}, "
                        "computed {:08x})",
                        name_, e.offset, index, e.crc, crc));
    TilePayload p;
    for (std::size_t i = 0; i < shd::FOG_TILE_BLOCKS; ++i) {
        std::memcpy(p.distance[i].data(), b.data() + 8 * i, 8);
        std::memcpy(p.density[i].data(), b.data() + FOG_TILE_LAYER_BYTES + 8 * i, 8);
    }
    return p;
}

}  // namespace brume::voxel
