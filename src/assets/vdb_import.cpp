#include "assets/vdb_import.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>

#include <fmt/format.h>
#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>

#include "brume/error.h"

namespace brume::assets {

namespace {

void init_openvdb() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

std::string class_name(openvdb::GridClass c) {
    switch (c) {
        case openvdb::GRID_LEVEL_SET:
            return "level set";
        case openvdb::GRID_FOG_VOLUME:
            return "fog volume";
        case openvdb::GRID_STAGGERED:
            return "staggered";
        default:
            return "unknown class";
    }
}

// OpenVDB reads a truncated file past its end (and may leak what it had built when that
// throws), so the file's layout is walked first: the header, the file metadata and each
// grid's descriptor, whose end offset must lie inside the file. Files without grid offsets
// (written as streams) or older than format 218 are left to OpenVDB and the stream check.
void check_vdb_complete(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    in.seekg(0, std::ios::end);
    const std::uint64_t size = std::uint64_t(std::max<std::streamoff>(in.tellg(), 0));
    std::uint64_t at = 0;
    auto truncated = [&](const char* what) {
        throw Error(
            fmt::format("{}: not a readable OpenVDB file (truncated: the {} at byte {} "
                        "runs past the end, {} bytes)",
                        path, what, at, size));
    };
    auto read = [&](void* out, std::uint64_t n, const char* what) {
        if (at + n > size) truncated(what);
        in.seekg(std::streamoff(at));
        in.read(static_cast<char*>(out), std::streamsize(n));
        if (!in) truncated(what);
        at += n;
    };
    auto skip = [&](std::uint64_t n, const char* what) {
        if (at + n > size) truncated(what);
        at += n;
    };
    auto skip_string = [&](const char* what) {
        std::uint32_t n = 0;
        read(&n, 4, what);
        skip(n, what);
    };
    std::int64_t magic = 0;
    std::uint32_t version = 0;
    read(&magic, 8, "magic number");
    if (magic != openvdb::OPENVDB_MAGIC) return;  // OpenVDB names it
    read(&version, 4, "format version");
    if (version < openvdb::OPENVDB_FILE_VERSION_BOOST_UUID) return;
    skip(8, "library version");
    char offsets = 0;
    read(&offsets, 1, "header");
    skip(36, "file UUID");
    if (!offsets) return;
    std::uint32_t entries = 0;
    read(&entries, 4, "file metadata");
    for (std::uint32_t i = 0; i < entries; ++i) {
        skip_string("file metadata name");
        skip_string("file metadata type");
        skip_string("file metadata value");
    }
    std::int32_t grids = 0;
    read(&grids, 4, "grid count");
    for (std::int32_t g = 0; g < grids; ++g) {
        skip_string("grid name");
        skip_string("grid type");
        skip_string("grid instance parent");
        std::int64_t pos[3] = {0, 0, 0};  // grid, data block, end
        read(pos, 24, "grid descriptor");
        if (pos[2] < std::int64_t(at) || std::uint64_t(pos[2]) > size) truncated("grid data");
        at = std::uint64_t(pos[2]);
    }
}

// Reads every grid of the file; every OpenVDB failure becomes a brume::Error. OpenVDB reads
// past the end of a truncated file without a word, so the stream's own state is checked.
openvdb::GridPtrVecPtr read_grids(const std::string& path) {
    init_openvdb();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw Error(fmt::format("{}: no such file", path));
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(fmt::format("{}: cannot open the file", path));
    check_vdb_complete(path);
    openvdb::GridPtrVecPtr grids;
    try {
        // A read past the end throws at once, before OpenVDB uses what it did not read (a
        // truncated block's garbage size would otherwise become an allocation).
        in.exceptions(std::ios::failbit | std::ios::badbit);
        openvdb::io::Stream stream(in, false);
        grids = stream.getGrids();
    } catch (const std::ios_base::failure&) {
        throw Error(
            fmt::format("{}: not a readable OpenVDB file (truncated: a read went past "
                        "the end of the file)",
                        path));
    } catch (const std::exception& e) {
        throw Error(fmt::format("{}: not a readable OpenVDB file ({})", path, e.what()));
    }
    if (in.fail() || !grids)
        throw Error(
            fmt::format("{}: not a readable OpenVDB file (truncated: a read went past "
                        "the end of the file)",
                        path));
    return grids;
}

std::vector<VdbGridInfo> grids_of(const openvdb::GridPtrVec& grids) {
    std::vector<VdbGridInfo> out;
    for (const auto& g : grids)
        out.push_back({g->getName(), g->valueType(), class_name(g->getGridClass())});
    return out;
}

std::string list_text(const std::vector<VdbGridInfo>& grids) {
    if (grids.empty()) return "the file has no grids";
    std::string s = "grids there:";
    for (const auto& g : grids)
        s += fmt::format(" '{}' ({}, {})", g.name, g.value_type, g.grid_class);
    return s;
}

}  // namespace

std::vector<VdbGridInfo> list_vdb_grids(const std::string& path) {
    return grids_of(*read_grids(path));
}

FineVolume open_vdb(const std::string& path, const std::string& grid_name) {
    const openvdb::GridPtrVecPtr all = read_grids(path);
    const std::vector<VdbGridInfo> grids = grids_of(*all);
    std::string name = grid_name;
    bool defaulted = false;
    if (name.empty()) {
        for (const auto& g : grids)
            if (g.value_type == "float") {
                name = g.name;
                break;
            }
        if (name.empty())
            throw Error(fmt::format("{}: no float grid to bake ({})", path, list_text(grids)));
        defaulted = true;
    } else {
        bool found = false;
        for (const auto& g : grids) found = found || g.name == name;
        if (!found)
            throw Error(
                fmt::format("{}: --grid: no grid named '{}' ({})", path, name, list_text(grids)));
    }
    const std::string where = fmt::format("{}: grid '{}'", path, name);
    openvdb::GridBase::Ptr base;
    for (const auto& g : *all)
        if (g->getName() == name && !base) base = g;
    openvdb::FloatGrid::Ptr grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
    if (!grid)
        throw Error(
            fmt::format("{}: is a {} grid; a fog model needs a float grid (a density "
                        "fog volume or a level set)",
                        where, base->valueType()));

    // The transform: uniform scale and translation only.
    const openvdb::math::Transform& xf = grid->transform();
    if (!xf.isLinear())
        throw Error(
            fmt::format("{}: its transform is not linear (a frustum); resample it to a "
                        "linear transform first",
                        where));
    const openvdb::Vec3d o = xf.indexToWorld(openvdb::Vec3d(0.0));
    const openvdb::Vec3d ex = xf.indexToWorld(openvdb::Vec3d(1, 0, 0)) - o;
    const openvdb::Vec3d ey = xf.indexToWorld(openvdb::Vec3d(0, 1, 0)) - o;
    const openvdb::Vec3d ez = xf.indexToWorld(openvdb::Vec3d(0, 0, 1)) - o;
    const double dx = ex.length();
    const double tol = 1e-9 * dx;
    if (!(dx > 0.0) || !std::isfinite(dx) || std::fabs(ey.length() - dx) > tol ||
        std::fabs(ez.length() - dx) > tol)
        throw Error(
            fmt::format("{}: its voxel size ({}, {}, {}) is not uniform; resample it to "
                        "cubic voxels first",
                        where, ex.length(), ey.length(), ez.length()));
    if (std::fabs(ex.x() - dx) > tol || std::fabs(ey.y() - dx) > tol ||
        std::fabs(ez.z() - dx) > tol)
        throw Error(
            fmt::format("{}: its transform rotates, mirrors or shears the grid; only a "
                        "uniform scale and a translation are supported",
                        where));

    // Visiting costs a step per voxel of every leaf node: 2^21 leaves, 2^30 voxels, is about
    // a minute.
    constexpr openvdb::Index64 max_leaves = openvdb::Index64(1) << 21;
    if (grid->tree().leafCount() > max_leaves)
        throw Error(fmt::format(
            "{}: {} leaf nodes ({} voxels) is above the limit of {} leaf "
            "nodes",
            where, grid->tree().leafCount(), grid->tree().leafCount() * 512, max_leaves));
    if (grid->activeVoxelCount() == 0)
        throw Error(fmt::format("{}: is empty (no active voxels)", where));
    const bool level_set = grid->getGridClass() == openvdb::GRID_LEVEL_SET;
    const float background = grid->background();
    if (level_set && !(background > 0.0f))
        throw Error(
            fmt::format("{}: a level set's background (its narrow-band half width) must "
                        "be positive, not {}",
                        where, background));
    if (!level_set && background != 0.0f)
        throw Error(
            fmt::format("{}: a fog volume's background must be 0 (density outside the "
                        "active voxels), not {}",
                        where, background));

    const openvdb::CoordBBox active = grid->evalActiveVoxelBoundingBox();
    FineVolume v;
    v.voxel_size = dx;
    const openvdb::Vec3d lo = o + openvdb::Vec3d(active.min().asVec3d() - 0.5) * dx;
    const openvdb::Vec3d hi = o + openvdb::Vec3d(active.max().asVec3d() + 0.5) * dx;
    v.lo = glm::dvec3(lo.x(), lo.y(), lo.z());
    v.hi = glm::dvec3(hi.x(), hi.y(), hi.z());
    v.voxel_count = grid->activeVoxelCount();
    const openvdb::Coord dim = active.dim();
    v.description = fmt::format("{} grid '{}'{} of {} m voxels, {} x {} x {} active",
                                level_set ? "level set" : "fog volume", name,
                                defaulted ? " (the first float grid; --grid picks another)" : "",
                                dx, dim.x(), dim.y(), dim.z());
    v.visit = [grid, level_set, dx, o, active, where](const FineBoxSink& sink) {
        std::vector<FineBox> batch;
        batch.reserve(4096);
        auto flush = [&] {
            if (!batch.empty()) sink(batch.data(), batch.size());
            batch.clear();
        };
        auto emit = [&](openvdb::CoordBBox box, float value) {
            if (!std::isfinite(value))
                throw Error(fmt::format("{}: the value at ({}, {}, {}) is not finite", where,
                                        box.min().x(), box.min().y(), box.min().z()));
            float density = value;
            if (level_set) {
                density = std::clamp(0.5f - value / float(dx), 0.0f, 1.0f);
            } else if (value < 0.0f) {
                throw Error(fmt::format("{}: the density at ({}, {}, {}) is negative ({})", where,
                                        box.min().x(), box.min().y(), box.min().z(), value));
            }
            if (!(density > 0.0f)) return;
            // A level set's interior tiles are clipped to the band it lies in.
            if (level_set) {
                box.intersect(active);
                if (box.empty()) return;
            }
            const openvdb::Vec3d a = o + (box.min().asVec3d() - 0.5) * dx;
            const openvdb::Vec3d b = o + (box.max().asVec3d() + 0.5) * dx;
            batch.push_back(
                {glm::dvec3(a.x(), a.y(), a.z()), glm::dvec3(b.x(), b.y(), b.z()), density});
            if (batch.size() == 4096) flush();
        };
        if (level_set) {
            // Inside lies in inactive voxels and tiles too: every value is visited.
            for (auto it = grid->tree().cbeginValueAll(); it; ++it) {
                openvdb::CoordBBox box;
                it.getBoundingBox(box);
                emit(box, *it);
            }
        } else {
            for (auto it = grid->tree().cbeginValueOn(); it; ++it) {
                openvdb::CoordBBox box;
                it.getBoundingBox(box);
                emit(box, *it);
            }
        }
        flush();
    };
    return v;
}

}  // namespace brume::assets
