#include "app/bake_job.h"

#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "assets/fog_bake.h"
#include "assets/fog_model_writer.h"
#include "brume/error.h"

namespace brume {

BakeReport run_bake(const BakeOptions& options) {
    if (options.out.empty()) throw Error("--out: the model file to write is required");
    const auto start = std::chrono::steady_clock::now();
    assets::Progress progress(options.progress);
    progress.stage("read", 1);
    const assets::FogSource source =
        assets::open_fog_source(options.input, options.grid, options.voxel_size);
    const assets::BakeResult baked =
        assets::bake_fog_model(source.volume, source.voxel_size, &progress, options.input);
    progress.stage("write", 1);
    assets::write_fog_model(options.out, baked.model);
    progress.finish();
    BakeReport r;
    r.source = source.volume.description;
    r.header = baked.model.header;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
}

std::string format_fog_model_summary(const voxel::FogModelHeader& h) {
    const auto& s = h.stats;
    const glm::uvec3 points = h.grid.lattice_points();
    const double span = double(shd::FOG_TILE_SPAN);
    const double voxels = double(h.tile_count) * span * span * span;
    const double occupied = double(s.uniform_tiles + s.compressed_tiles) * span * span * span;
    auto rel = [&](double m) {
        return s.source_mass > 0.0 ? (m - s.source_mass) / s.source_mass : 0.0;
    };
    std::string out;
    out += fmt::format("model: {} x {} x {} tiles ({} x {} x {} lattice points) of {} m voxels\n",
                       h.grid.tiles.x, h.grid.tiles.y, h.grid.tiles.z, points.x, points.y, points.z,
                       h.voxel_size);
    out += fmt::format(
        "bounds: ({:.6g}, {:.6g}, {:.6g}) .. ({:.6g}, {:.6g}, {:.6g}) m, origin "
        "({:.6g}, {:.6g}, {:.6g})\n",
        h.bounds_min.x, h.bounds_min.y, h.bounds_min.z, h.bounds_max.x, h.bounds_max.y,
        h.bounds_max.z, h.origin.x, h.origin.y, h.origin.z);
    out += fmt::format("tiles: {} empty, {} uniform, {} compressed ({} distinct payloads)\n",
                       s.empty_tiles, s.uniform_tiles, s.compressed_tiles, h.payload_count);
    out += fmt::format(
        "size: {} bytes, {:.4f} B per voxel of the tile grid, {:.4f} B per voxel "
        "of its non-empty tiles\n",
        h.file_size, double(h.file_size) / voxels,
        occupied > 0.0 ? double(h.file_size) / occupied : 0.0);
    out += fmt::format(
        "mass: source {:.6g}, lattice {:.6g} ({:+.2e} relative), baked {:.6g} "
        "({:+.2e} relative)\n",
        s.source_mass, s.lattice_mass, rel(s.lattice_mass), s.baked_mass, rel(s.baked_mass));
    out += fmt::format("density: scale {:.6g}; BC4 error max {:.3g}, rms {:.3g}\n", h.density_scale,
                       s.density_max_error, s.density_rms_error);
    out += fmt::format(
        "distance: stored within +-{:.6g} m; at most {:.4g} m below the true "
        "distance before encoding (never above); BC1 error max {:.3g} m, rms "
        "{:.3g} m, largest overshoot {:.3g} m{}\n",
        h.distance_range, s.distance_bound, s.distance_max_error, s.distance_rms_error,
        s.distance_max_overshoot,
        s.distance_max_overshoot <= 0.0f ? " (conservative)" : " (NOT conservative)");
    return out;
}

}  // namespace brume
