#include "app/world_job.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "brume/error.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "scene/camera_path.h"
#include "scene/scene_file.h"
#include "shared/barrier.h"
#include "shared/fog_tile.h"
#include "world/barrier_cpu.h"
#include "world/barrier_field.h"
#include "world/barrier_world.h"

namespace brume {

using reference::WorldCellState;

namespace {

// The layers' bytes per voxel (talk: BC1 distance 0.5, BC5 density and extinction 1, BC3
// albedo and noise type 1).
constexpr double layer_bytes_per_texel = 2.5;
// The extinction slices' log scale: from a thousandth of the thinnest fog a model of density
// 1 gives (WORLD_K_MIN) to the densest the layers hold.
constexpr double k_log_lo = shd::WORLD_K_MIN * 1e-3;
constexpr double k_log_hi = double(shd::WORLD_DENSITY_MAX) * shd::WORLD_K_MAX;

int rank(WorldCellState s) {
    switch (s) {
        case WorldCellState::own:
            return 3;
        case WorldCellState::shared:
            return 2;
        case WorldCellState::dropped:
            return 1;
        default:
            return 0;
    }
}

void put(io::ImageRGBA8& img, std::uint32_t x, std::uint32_t y, float r, float g, float b) {
    std::uint8_t* p = img.at(x, y);
    p[0] = std::uint8_t(std::lround(std::clamp(r, 0.0f, 1.0f) * 255.0f));
    p[1] = std::uint8_t(std::lround(std::clamp(g, 0.0f, 1.0f) * 255.0f));
    p[2] = std::uint8_t(std::lround(std::clamp(b, 0.0f, 1.0f) * 255.0f));
    p[3] = 255;
}

void put_rgb(io::ImageRGBA8& img, std::uint32_t x, std::uint32_t y, const std::uint8_t* rgb) {
    std::uint8_t* p = img.at(x, y);
    std::copy_n(rgb, 3, p);
    p[3] = 255;
}

// Diverging: inside (t < 0) red, outside blue, white at the interface; t in [-1, 1].
void put_signed(io::ImageRGBA8& img, std::uint32_t x, std::uint32_t y, float t) {
    t = std::clamp(t, -1.0f, 1.0f);
    if (t < 0.0f)
        put(img, x, y, 1.0f, 1.0f + t, 1.0f + t);
    else
        put(img, x, y, 1.0f - t, 1.0f - t, 1.0f);
}

// The five views of the decoded layers over one plane: `at(i, j)` the world position of
// pixel (i, j), one pixel a voxel.
struct SliceImages {
    io::ImageRGBA8 density, extinction, distance, albedo, danger;
};

template <typename At>
SliceImages slice(const world::WorldVolumeField& field, glm::uvec2 size, At at) {
    SliceImages s;
    s.density = io::ImageRGBA8::make(size.x, size.y, {0, 0, 0, 255});
    s.distance = s.albedo = s.danger = s.density;
    io::ImageR32F log_extinction = io::ImageR32F::make(size.x, size.y);
    const float range = field.constants().encoding.x;  // the distance layer's +-range
    for (std::uint32_t j = 0; j < size.y; ++j)
        for (std::uint32_t i = 0; i < size.x; ++i) {
            const shd::WorldFogSample f = field.sample(at(i, j));
            const float d = io::srgb_oetf(f.density / shd::WORLD_DENSITY_MAX);
            put(s.density, i, j, d, d, d);
            log_extinction.pixels[std::size_t(j) * size.x + i] =
                f.extinction > 0.0f ? float(std::clamp(std::log(f.extinction / k_log_lo) /
                                                           std::log(k_log_hi / k_log_lo),
                                                       0.0, 1.0))
                                    : 0.0f;
            // Diverging: inside the fog (negative) red, outside blue, white at the interface.
            put_signed(s.distance, i, j, f.distance / range);
            if (f.density > 0.0f) {
                put(s.albedo, i, j, io::srgb_oetf(f.albedo.x), io::srgb_oetf(f.albedo.y),
                    io::srgb_oetf(f.albedo.z));
                // The class the barrier's classification reads (the material id's high part).
                put_rgb(s.danger, i, j,
                        world_danger_colours[1 + std::min(f.danger, shd::WORLD_DANGER_DEADLY)]);
            }
        }
    s.extinction = io::heatmap(log_extinction, 1.0f);
    return s;
}

// The barrier field around the camera from the built world, as the GPU builds it: the classify
// pass's twin over the world's field (the same sampling function; the GPU stores the densities
// as half floats, which moves a voxel across inside_density only within a half's rounding of
// it), the seed's, the transform's (reduce, propagate, jump flood), then the SNORM16 values the
// field stores, in metres.
struct BarrierDump {
    world::BarrierBox box;
    std::vector<std::uint8_t> classes;  // shd::BARRIER_* bits, x fastest, then y, then z
    std::vector<glm::vec2> distance_m;  // (dangerous, deadly), negative inside
};

BarrierDump build_barrier(const reference::VoxelFogWorld& world, const BarrierDesc& desc,
                          glm::vec3 camera, const std::string& where,
                          const std::function<void(const std::string&)>& stage) {
    world::BarrierSettings settings;
    settings.resolution = desc.resolution;
    settings.voxel_m = desc.voxel_m;
    settings.inside_density = desc.inside_density;
    settings.solid_occupancy = desc.solid_occupancy;
    world::check_barrier_settings(settings, where.c_str());
    BarrierDump b;
    b.box = world::barrier_box_around(settings, camera, where.c_str());
    const std::uint32_t n = b.box.resolution;
    const glm::ivec3 extent{int(n)};
    stage(fmt::format("barrier: classifying {}^3 voxels of {} m around the camera", n,
                      b.box.voxel_m));
    const std::vector<glm::vec2> classification = world::barrier_classify_cpu(
        world::barrier_classify_params(world.constants, b.box.origin_voxel, n, b.box.voxel_m),
        *world.field);
    // The classification is the box itself, one texel per voxel, as the world source's; the
    // scene has no geometry voxelised for it (no occupancy).
    b.classes =
        world::barrier_seed_cpu(world::barrier_seed_params_for(settings, b.box, b.box.min_m(),
                                                               b.box.voxel_m, extent, nullptr),
                                {extent, classification}, {glm::ivec3(1), {}});
    stage("barrier: distance transform (hierarchical, then one jump-flood pass)");
    const std::vector<glm::vec2> voxels =
        world::barrier_transform_cpu(b.classes, n, b.box.origin_voxel);
    const float scale = b.box.voxel_m / b.box.range_m;
    const auto stored = [&](float v) {
        const float u = float(world::barrier_snorm16(v, scale)) / shd::BARRIER_SNORM_STEPS;
        return std::max(u, -1.0f) * b.box.range_m;
    };
    b.distance_m.resize(voxels.size());
    for (std::size_t i = 0; i < voxels.size(); ++i)
        b.distance_m[i] = glm::vec2(stored(voxels[i].x), stored(voxels[i].y));
    return b;
}

// A slice of the barrier through the camera's voxel (N / 2): `voxel(i, j)` the index of pixel
// (i, j)'s voxel. The two distances on the diverging map over +-range, the interface's inside
// voxels marked, and the classes.
template <class Voxel>
void write_barrier_slice(
    const BarrierDump& b, const std::string& name, Voxel voxel,
    const std::function<void(const std::string&, const io::ImageRGBA8&)>& write) {
    const std::uint32_t n = b.box.resolution;
    io::ImageRGBA8 dangerous = io::ImageRGBA8::make(n, n, {0, 0, 0, 255});
    io::ImageRGBA8 deadly = dangerous, classes = dangerous;
    for (int c = 0; c < 2; ++c) {
        io::ImageRGBA8& img = c == 0 ? dangerous : deadly;
        const auto d = [&](std::uint32_t i, std::uint32_t j) {
            return b.distance_m[voxel(i, j)][c];
        };
        for (std::uint32_t j = 0; j < n; ++j)
            for (std::uint32_t i = 0; i < n; ++i) {
                const float here = d(i, j);
                put_signed(img, i, j, here / b.box.range_m);
                const bool edge =
                    here < 0.0f &&
                    ((i > 0 && d(i - 1, j) >= 0.0f) || (i + 1 < n && d(i + 1, j) >= 0.0f) ||
                     (j > 0 && d(i, j - 1) >= 0.0f) || (j + 1 < n && d(i, j + 1) >= 0.0f));
                if (edge) put_rgb(img, i, j, barrier_interface_colour);
            }
    }
    for (std::uint32_t j = 0; j < n; ++j)
        for (std::uint32_t i = 0; i < n; ++i) {
            const std::uint8_t cls = b.classes[voxel(i, j)];
            const int k = (cls & shd::BARRIER_GEOMETRY)    ? 3
                          : (cls & shd::BARRIER_DEADLY)    ? 2
                          : (cls & shd::BARRIER_DANGEROUS) ? 1
                                                           : 0;
            put_rgb(classes, i, j, barrier_class_colours[k]);
        }
    write(name + "_dangerous.png", dangerous);
    write(name + "_deadly.png", deadly);
    write(name + "_classes.png", classes);
}

}  // namespace

std::uint32_t world_map_scale(glm::uvec3 cells) {
    return std::max(1u, 512u / std::max(cells.x, cells.z));
}

WorldCellState world_column_state(const reference::VoxelFogWorld& world, std::uint32_t x,
                                  std::uint32_t z) {
    const glm::uvec3 c = world.settings.cells;
    WorldCellState best = WorldCellState::empty;
    for (std::uint32_t y = 0; y < c.y; ++y) {
        const WorldCellState s = world.cells[(std::size_t(z) * c.y + y) * c.x + x];
        if (rank(s) > rank(best)) best = s;
    }
    return best;
}

WorldDumpReport run_world_dump(const WorldDumpOptions& options,
                               const std::function<void(std::uint32_t, std::uint32_t)>& progress) {
    const Scene scene = scene::load_scene_file(options.scene);
    if (scene.media.fog_instances.empty())
        throw Error(fmt::format("{}: media.fog_instances: none: the scene has no world volume",
                                scene.source));
    io::prepare_output_dir(options.out_dir, "--dump");
    const auto stage = [&](const std::string& what) {
        if (options.stage) options.stage(what);
    };
    // The camera of the first frame: a path's first pose.
    const glm::vec3 camera = scene::camera_pose_at(scene.camera, 0.0).position;
    reference::VoxelFogBuildOptions build;
    build.camera = camera;
    build.progress = progress;
    const reference::VoxelFogWorld world =
        reference::build_voxel_fog_world(scene, scene.media.world, build);
    const WorldVolumeSettings& s = world.settings;

    WorldDumpReport report;
    namespace fs = std::filesystem;
    const fs::path dir(options.out_dir);
    const std::function<void(const std::string&, const io::ImageRGBA8&)> write =
        [&](const std::string& name, const io::ImageRGBA8& img) {
            const std::string path = (dir / name).string();
            io::write_png(path, img);
            report.files.push_back(path);
        };

    // The top-down map: x to the right, z down, each column its most allocated cell.
    const std::uint32_t mag = world_map_scale(s.cells);
    io::ImageRGBA8 map = io::ImageRGBA8::make(s.cells.x * mag, s.cells.z * mag, {0, 0, 0, 255});
    std::uint32_t by_state[4] = {0, 0, 0, 0};
    for (const WorldCellState c : world.cells) ++by_state[int(c)];
    for (std::uint32_t y = 0; y < map.height; ++y)
        for (std::uint32_t x = 0; x < map.width; ++x) {
            const std::uint8_t* rgb =
                world_map_colours[int(world_column_state(world, x / mag, y / mag))];
            std::uint8_t* p = map.at(x, y);
            std::copy_n(rgb, 3, p);
            p[3] = 255;
        }
    write("cells_map.png", map);

    // The slices: horizontal through the lowest, middle and highest cell layers that hold
    // fog, and one vertical (x, y); one pixel a voxel.
    glm::uvec3 lo(~0u), hi(0u);
    for (std::uint32_t i = 0; i < world.cells.size(); ++i) {
        if (world.cells[i] == WorldCellState::empty) continue;
        const glm::uvec3 c(i % s.cells.x, (i / s.cells.x) % s.cells.y, i / (s.cells.x * s.cells.y));
        lo = glm::min(lo, c);
        hi = glm::max(hi, c);
    }
    if (lo.x > hi.x) lo = hi = s.cells / 2u;  // no fog: the middle of the grid
    const float voxel = s.cell_size_m / float(shd::FOG_TILE_SPAN);
    const glm::uvec3 voxels = s.cells * shd::FOG_TILE_SPAN;
    std::vector<std::uint32_t> layers{lo.y, (lo.y + hi.y) / 2, hi.y};
    layers.erase(std::unique(layers.begin(), layers.end()), layers.end());
    auto write_slice = [&](const std::string& name, const SliceImages& img) {
        write(name + "_density.png", img.density);
        write(name + "_extinction.png", img.extinction);
        write(name + "_distance.png", img.distance);
        write(name + "_albedo.png", img.albedo);
        write(name + "_danger.png", img.danger);
    };
    stage("writing the world's slices");
    for (const std::uint32_t layer : layers) {
        const float y = s.origin_m.y + (float(layer) + 0.5f) * s.cell_size_m;
        write_slice(
            fmt::format("slice_y{:.0f}m", y),
            slice(*world.field, {voxels.x, voxels.z}, [&](std::uint32_t i, std::uint32_t j) {
                return glm::vec3(s.origin_m.x + (float(i) + 0.5f) * voxel, y,
                                 s.origin_m.z + (float(j) + 0.5f) * voxel);
            }));
    }
    // Through the centres of the z layer of cells holding the most fog cells (a cell face
    // would read every empty cell's distance as 0).
    std::vector<std::uint32_t> per_z(s.cells.z, 0u);
    for (std::uint32_t i = 0; i < world.cells.size(); ++i)
        per_z[i / (s.cells.x * s.cells.y)] += world.cells[i] != WorldCellState::empty;
    const auto busiest =
        std::uint32_t(std::max_element(per_z.begin(), per_z.end()) - per_z.begin());
    const float z = s.origin_m.z + (float(busiest) + 0.5f) * s.cell_size_m;
    write_slice(fmt::format("slice_z{:.0f}m", z),
                slice(*world.field, {voxels.x, voxels.y}, [&](std::uint32_t i, std::uint32_t j) {
                    // Image rows from the top of the grid down.
                    return glm::vec3(s.origin_m.x + (float(i) + 0.5f) * voxel,
                                     s.origin_m.y + (float(voxels.y - j) - 0.5f) * voxel, z);
                }));

    // The barrier around the camera, from the world just built, with the scene's settings.
    const BarrierDesc& barrier = scene.media.barrier;
    nlohmann::ordered_json jb = {{"enabled", barrier.enabled}};
    std::string barrier_summary = "barrier: disabled (media.barrier.enabled)\n";
    if (barrier.enabled) {
        const BarrierDump b =
            build_barrier(world, barrier, camera, scene.source + ": media.barrier", stage);
        const std::uint32_t n = b.box.resolution;
        const std::uint32_t h = n / 2;  // the camera's voxel
        const auto index = [n](std::uint32_t vx, std::uint32_t vy, std::uint32_t vz) {
            return (std::size_t(vz) * n + vy) * n + vx;
        };
        stage("barrier: writing its slices");
        const float y_m = (float(b.box.origin_voxel.y) + float(h) + 0.5f) * b.box.voxel_m;
        const float z_m = (float(b.box.origin_voxel.z) + float(h) + 0.5f) * b.box.voxel_m;
        // Horizontal: x to the right, z down, as the world's horizontal slices.
        write_barrier_slice(
            b, fmt::format("barrier_y{:.1f}m", y_m),
            [&](std::uint32_t i, std::uint32_t j) { return index(i, h, j); }, write);
        // Vertical: x to the right, y up.
        write_barrier_slice(
            b, fmt::format("barrier_z{:.1f}m", z_m),
            [&](std::uint32_t i, std::uint32_t j) { return index(i, n - 1 - j, h); }, write);
        std::uint64_t outside = 0, dangerous = 0, deadly = 0, geometry = 0;
        glm::vec2 least(b.box.range_m);
        for (std::size_t i = 0; i < b.classes.size(); ++i) {
            const std::uint8_t c = b.classes[i];
            outside += (c & (shd::BARRIER_DANGEROUS | shd::BARRIER_DEADLY)) == 0;
            dangerous += (c & shd::BARRIER_DANGEROUS) != 0;
            deadly += (c & shd::BARRIER_DEADLY) != 0;
            geometry += (c & shd::BARRIER_GEOMETRY) != 0;
            least = glm::min(least, b.distance_m[i]);
        }
        const glm::vec3 box_lo = b.box.min_m(), box_hi = b.box.max_m();
        jb["resolution"] = n;
        jb["voxel_m"] = b.box.voxel_m;
        jb["range_m"] = b.box.range_m;
        jb["inside_density"] = barrier.inside_density;
        jb["camera_m"] = {camera.x, camera.y, camera.z};
        jb["box_min_m"] = {box_lo.x, box_lo.y, box_lo.z};
        jb["box_max_m"] = {box_hi.x, box_hi.y, box_hi.z};
        // Deadly voxels are dangerous too (shared/barrier.h): "dangerous" counts both.
        jb["voxels"] = {{"total", b.classes.size()},
                        {"outside", outside},
                        {"dangerous", dangerous},
                        {"deadly", deadly},
                        {"geometry", geometry}};
        jb["min_distance_m"] = {{"dangerous", least.x}, {"deadly", least.y}};
        barrier_summary = fmt::format(
            "barrier: {}^3 voxels of {} m from ({:.1f}, {:.1f}, {:.1f}) to ({:.1f}, {:.1f}, "
            "{:.1f}) m: {} dangerous ({} of them deadly), {} outside; least distance "
            "{:.2f} m dangerous, {:.2f} m deadly\n",
            n, b.box.voxel_m, box_lo.x, box_lo.y, box_lo.z, box_hi.x, box_hi.y, box_hi.z, dangerous,
            deadly, outside, least.x, least.y);
    }

    const FogWorldStats& st = world.stats;
    const std::uint64_t layer_bytes = std::uint64_t(
        double(s.atlas_tiles) * std::pow(double(shd::FOG_TILE_TEXELS), 3) * layer_bytes_per_texel);
    nlohmann::ordered_json j;
    j["scene"] = scene.source;
    j["grid"] = {{"cells", {s.cells.x, s.cells.y, s.cells.z}},
                 {"cell_size_m", s.cell_size_m},
                 {"origin_m", {s.origin_m.x, s.origin_m.y, s.origin_m.z}},
                 {"voxel_size_m", voxel}};
    j["instances"] = st.instances;
    j["models"] = st.models;
    j["cells"] = {{"total", world.cells.size()},
                  {"own", by_state[int(WorldCellState::own)]},
                  {"shared", by_state[int(WorldCellState::shared)]},
                  {"empty", by_state[int(WorldCellState::empty)]},
                  {"dropped", by_state[int(WorldCellState::dropped)]}};
    j["tiles"] = {{"atlas_slots", s.atlas_tiles},
                  {"allocated", st.allocated_tiles},
                  {"own", st.own_tiles},
                  {"uniform_shared", st.uniform_tiles},
                  {"uniform_cells", st.uniform_cells},
                  {"uniform_reuse", st.uniform_reuse}};
    j["memory"] = {{"layers_bytes", layer_bytes},
                   {"layers_bytes_per_voxel", layer_bytes_per_texel},
                   {"indirection_bytes", st.indirection_bytes},
                   {"cpu_bytes", st.cpu_bytes}};
    j["model_cache"] = {{"hits", st.cache_hits},
                        {"misses", st.cache_misses},
                        {"loads", st.cache_loads},
                        {"evictions", st.cache_evictions},
                        {"load_failures", st.cache_load_failures},
                        {"resident_tiles", st.cache_resident_tiles},
                        {"resident_bytes", st.cache_resident_bytes}};
    j["build"] = {{"frames", world.frames}, {"tile_writes", world.tile_writes}};
    j["barrier"] = jb;
    j["warnings"] = world.warnings;
    const std::string summary_path = (dir / "summary.json").string();
    io::write_text_file(summary_path, j.dump(2) + "\n");
    report.files.push_back(summary_path);

    report.summary = fmt::format(
        "world volume: {} x {} x {} cells of {} m ({} instances of {} models)\n"
        "cells: {} own tile, {} shared uniform, {} empty, {} dropped (atlas full)\n"
        "tiles: {} of {} slots ({} own, {} shared uniform read by {} cells: {} reused)\n"
        "memory: layers {:.1f} MiB ({} B/voxel), indirection {} B, CPU {:.1f} KiB\n"
        "model cache: {} hits, {} misses, {} loads, {} evictions, {} failures\n"
        "built in {} frame updates, {} tiles written\n",
        s.cells.x, s.cells.y, s.cells.z, s.cell_size_m, st.instances, st.models,
        by_state[int(WorldCellState::own)], by_state[int(WorldCellState::shared)],
        by_state[int(WorldCellState::empty)], by_state[int(WorldCellState::dropped)],
        st.allocated_tiles, s.atlas_tiles, st.own_tiles, st.uniform_tiles, st.uniform_cells,
        st.uniform_reuse, double(layer_bytes) / (1 << 20), layer_bytes_per_texel,
        st.indirection_bytes, double(st.cpu_bytes) / 1024.0, st.cache_hits, st.cache_misses,
        st.cache_loads, st.cache_evictions, st.cache_load_failures, world.frames,
        world.tile_writes);
    report.summary += barrier_summary;
    for (const std::string& w : world.warnings) report.summary += "warning: " + w + "\n";
    return report;
}

}  // namespace brume
