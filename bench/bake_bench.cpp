// Fog model bakes (Google Benchmark; reported, never asserted): a 512^3 OpenVDB level-set
// sphere made with OpenVDB, read, down-sampled, tiled, encoded and written, at several model
// voxel sizes; with the model's bytes per voxel, its distance bound and its mass error.
//
// NanoVDB is not in Debian's libopenvdb-dev, so its quantised grids are compared through
// their published figures: bytes per active voxel of the fine grid (Fp8 about 1.19, Fp4
// about 0.69, an 8^3 leaf plus 96 bytes) at a quantisation error of half a step of each
// leaf's range (a level set's band of +-3 voxels: 6 / 255 / 2 = 0.012 voxels at Fp8,
// 6 / 15 / 2 = 0.2 voxels at Fp4). The baked model is at the coarse voxel size instead.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <benchmark/benchmark.h>
#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetSphere.h>

#include "assets/fog_bake.h"
#include "assets/fog_model_writer.h"
#include "assets/vdb_import.h"

namespace {

namespace fs = std::filesystem;

struct SphereFile {
    std::string path;
    std::uint64_t active_voxels = 0;
    ~SphereFile() {
        std::error_code ec;
        fs::remove(path, ec);
    }
};

// A sphere of radius 255 voxels at 1 m: a 512^3 grid, its narrow band 3 voxels each side.
const SphereFile& sphere_file() {
    static SphereFile f;  // removed at exit
    static const bool made = [] {
        openvdb::initialize();
        f.path = (fs::temp_directory_path() / "brume_bake_bench_sphere512.vdb").string();
        auto grid = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(
            255.0f, openvdb::Vec3f(0.0f), 1.0f, 3.0f);
        grid->setName("sphere");
        f.active_voxels = grid->activeVoxelCount();
        openvdb::io::File file(f.path);
        file.write({grid});
        file.close();
        return true;
    }();
    (void)made;
    return f;
}

void BM_BakeLevelSetSphere512(benchmark::State& state) {
    const SphereFile& sphere = sphere_file();
    const double voxel = double(state.range(0));
    const std::string out =
        (fs::temp_directory_path() / "brume_bake_bench_sphere512.brumefog").string();
    brume::assets::BakeResult result;
    for (auto _ : state) {
        const brume::assets::FineVolume v = brume::assets::open_vdb(sphere.path, "");
        result = brume::assets::bake_fog_model(v, voxel, nullptr, sphere.path);
        brume::assets::write_fog_model(out, result.model);
    }
    const auto& h = result.model.header;
    const double span = 15.0;
    const double grid_voxels = double(h.tile_count) * span * span * span;
    const double filled =
        double(h.stats.uniform_tiles + h.stats.compressed_tiles) * span * span * span;
    state.counters["tiles"] = double(h.tile_count);
    state.counters["compressed"] = double(h.stats.compressed_tiles);
    state.counters["file_bytes"] = double(h.file_size);
    state.counters["B_per_grid_voxel"] = double(h.file_size) / grid_voxels;
    state.counters["B_per_filled_voxel"] = filled > 0.0 ? double(h.file_size) / filled : 0.0;
    state.counters["B_per_fine_active"] = double(h.file_size) / double(sphere.active_voxels);
    state.counters["dist_bound_m"] = h.stats.distance_bound;
    state.counters["dist_bc1_max_m"] = h.stats.distance_max_error;
    state.counters["mass_rel"] = (h.stats.baked_mass - h.stats.source_mass) / h.stats.source_mass;
    state.counters["nanovdb_fp8_bytes"] = 1.19 * double(sphere.active_voxels);
    state.counters["nanovdb_fp4_bytes"] = 0.69 * double(sphere.active_voxels);
    fs::remove(out);
}
BENCHMARK(BM_BakeLevelSetSphere512)
    ->Arg(16)
    ->Arg(8)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
