// `brume world SCENE --dump DIR` end to end: a scene of baked fog models (three spheres and a
// box of 1400 m, taller than the grid, whose inside is uniform) built and dumped; the map's colours
// against the allocator's cell states, the slices' sizes, the summary's counts; the barrier
// around the camera of a scene inside dangerous fog; bad arguments refused with exit 1 and
// nothing written.
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app/world_job.h"
#include "assets/bake_fixtures.h"
#include "cli/cli_run.h"
#include "io/image_io.h"
#include "scene/scene_file.h"

namespace brume {
namespace {

namespace fs = std::filesystem;
using reference::WorldCellState;
using ::testing::HasSubstr;

// The baked models and a scene placing them, in `dir`.
std::string write_world_scene(const fs::path& dir) {
    fs::create_directories(dir / "fog");
    assets::write_fog_model(
        (dir / "fog/sphere.brumefog").string(),
        test::bake_recipe_text(test::sphere_recipe(300.0, 1.0, 8.0), 16.0).model);
    // A box of 1400 m taller than the grid: uniform model tiles inside, whole columns of cells
    // of them (clipped to the grid, with a warning).
    assets::write_fog_model(
        (dir / "fog/box.brumefog").string(),
        test::bake_recipe_text("{\"version\": 1, \"sample_spacing\": 16, \"density\": 0.5, "
                               "\"shapes\": [{\"type\": \"box\", \"center\": [0, 0, 0], "
                               "\"half_size\": [700, 2400, 700]}]}",
                               16.0)
            .model);
    const std::string scene = (dir / "world.json").string();
    std::ofstream(scene) << R"({"brume_scene": 1,
        "camera": {"position": [0, 300, 900], "target": [0, 300, 0]},
        "media": {"fog_instances": [
            {"model": "fog/sphere.brumefog", "position": [0, 400, 0]},
            {"model": "fog/sphere.brumefog", "position": [1500, 300, -900], "scale": 0.5,
             "material": {"extinction": 0.02, "albedo": [0.3, 0.5, 0.9]}},
            {"model": "fog/sphere.brumefog", "position": [-2000, 200, 1200], "scale": 0.5},
            {"model": "fog/box.brumefog", "position": [-2400, 1300, -2400]}]}})";
    return scene;
}

TEST(CliWorld, DumpsTheMapSlicesAndSummary) {
    const fs::path dir = test::cli_temp_dir("world");
    const std::string scene = write_world_scene(dir);
    const fs::path out = dir / "dump";
    const auto run = test::run_cli("world " + scene + " --dump " + out.string());
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_THAT(run.output, HasSubstr("tiles written"));  // the progress, on stderr
    EXPECT_THAT(run.output, HasSubstr("cells: "));

    // The allocator's states of the same build (deterministic: the same instances, camera and
    // settings give the same cells whatever order the model tiles load in).
    reference::VoxelFogBuildOptions build;
    const Scene s = scene::load_scene_file(scene);
    build.camera = s.camera.position;
    const reference::VoxelFogWorld world =
        reference::build_voxel_fog_world(s, WorldVolumeSettings{}, build);
    const glm::uvec3 cells = world.settings.cells;
    const std::uint32_t mag = world_map_scale(cells);
    const io::ImageRGBA8 map = io::read_png((out / "cells_map.png").string());
    ASSERT_EQ(map.width, cells.x * mag);
    ASSERT_EQ(map.height, cells.z * mag);
    std::size_t seen[4] = {0, 0, 0, 0}, wrong = 0;
    for (std::uint32_t z = 0; z < cells.z; ++z)
        for (std::uint32_t x = 0; x < cells.x; ++x) {
            const WorldCellState state = world_column_state(world, x, z);
            ++seen[int(state)];
            const std::uint8_t* p = map.at(x * mag + mag / 2, z * mag + mag / 2);
            const std::uint8_t* c = world_map_colours[int(state)];
            wrong += p[0] != c[0] || p[1] != c[1] || p[2] != c[2];
        }
    EXPECT_EQ(wrong, 0u) << "map pixels whose colour is not their column's state";
    EXPECT_GT(seen[int(WorldCellState::own)], 0u);
    EXPECT_GT(seen[int(WorldCellState::shared)], 0u) << "the box's uniform inside, seen from above";
    EXPECT_GT(seen[int(WorldCellState::empty)], 0u);

    // Slices one pixel a voxel: three heights of (x, z) and one (x, y) plane, five views each
    // (the three instances' cells span three layers of 240 m).
    const glm::uvec3 voxels = cells * 15u;
    std::size_t horizontal = 0, vertical = 0;
    for (const auto& e : fs::directory_iterator(out)) {
        const std::string name = e.path().filename().string();
        if (name.rfind("slice_", 0) != 0) continue;
        const io::ImageRGBA8 img = io::read_png(e.path().string());
        if (name.rfind("slice_y", 0) == 0) {
            ++horizontal;
            EXPECT_EQ(img.width, voxels.x) << name;
            EXPECT_EQ(img.height, voxels.z) << name;
        } else {
            ++vertical;
            EXPECT_EQ(img.width, voxels.x) << name;
            EXPECT_EQ(img.height, voxels.y) << name;
        }
    }
    EXPECT_EQ(horizontal, 3u * 5u);
    EXPECT_EQ(vertical, 5u);

    std::ifstream in(out / "summary.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["instances"], 4);
    EXPECT_EQ(j["models"], 2);
    EXPECT_EQ(j["cells"]["total"], cells.x * cells.y * cells.z);
    EXPECT_EQ(j["tiles"]["own"], world.stats.own_tiles);
    EXPECT_EQ(j["tiles"]["uniform_cells"], world.stats.uniform_cells);
    EXPECT_EQ(j["memory"]["indirection_bytes"], cells.x * cells.y * cells.z * 2);
    EXPECT_EQ(j["memory"]["layers_bytes"], 4096ull * 4096ull * 5ull / 2ull);  // 2.5 B a texel
    EXPECT_GT(j["model_cache"]["loads"], 0);
    if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

// The barrier around a camera 20 m inside the surface of a dangerous sphere of 300 m, with the
// scene's barrier settings (32^3 voxels of 4 m: +-64 m) and world grid; a deadly sphere 1.7 km
// away, beyond the box.
TEST(CliWorld, DumpsTheBarrierAroundTheCamera) {
    const fs::path dir = test::cli_temp_dir("world-barrier");
    fs::create_directories(dir / "fog");
    assets::write_fog_model(
        (dir / "fog/sphere.brumefog").string(),
        test::bake_recipe_text(test::sphere_recipe(300.0, 1.0, 8.0), 16.0).model);
    const std::string scene = (dir / "barrier.json").string();
    std::ofstream(scene) << R"({"brume_scene": 1,
        "camera": {"position": [0, 400, 280], "target": [0, 400, 0]},
        "media": {
          "fog_instances": [
            {"model": "fog/sphere.brumefog", "position": [0, 400, 0],
             "material": {"danger": "dangerous"}},
            {"model": "fog/sphere.brumefog", "position": [1500, 300, -900], "scale": 0.5,
             "material": {"danger": "deadly"}}],
          "world": {"cells": [20, 8, 20], "origin": [-2400, -240, -2400]},
          "barrier": {"resolution": 32, "voxel_size": 4}}})";
    const fs::path out = dir / "dump";
    const auto run = test::run_cli("world " + scene + " --dump " + out.string());
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_THAT(run.output, HasSubstr("barrier: distance transform"));  // the progress
    EXPECT_THAT(run.output, HasSubstr("barrier: 32^3 voxels of 4 m"));  // the summary

    // Two slices through the camera's voxel, three images each, one pixel a voxel; the
    // world's slices have their danger-class view beside the others.
    std::size_t barrier_images = 0, danger_images = 0;
    for (const auto& e : fs::directory_iterator(out)) {
        const std::string name = e.path().filename().string();
        if (name.ends_with("_danger.png")) ++danger_images;
        if (name.rfind("barrier_", 0) != 0) continue;
        ++barrier_images;
        const io::ImageRGBA8 img = io::read_png(e.path().string());
        EXPECT_EQ(img.width, 32u) << name;
        EXPECT_EQ(img.height, 32u) << name;
    }
    EXPECT_EQ(barrier_images, 6u);
    EXPECT_GE(danger_images, 2u) << "one a slice, at least one horizontal and the vertical";
    std::string horizontal;
    for (const auto& e : fs::directory_iterator(out)) {
        const std::string name = e.path().filename().string();
        if (name.rfind("barrier_y", 0) == 0 && name.ends_with("_classes.png")) horizontal = name;
    }
    ASSERT_FALSE(horizontal.empty());
    // The camera's voxel (16, 16) is in the fog; the box's far +z edge (342 m from the centre,
    // 42 m outside the surface, beyond the 16 m world voxels' blur) is not.
    const io::ImageRGBA8 classes = io::read_png((out / horizontal).string());
    const std::uint8_t* in = classes.at(16, 16);
    const std::uint8_t* far = classes.at(16, 31);
    EXPECT_EQ(std::vector<int>(in, in + 3),
              std::vector<int>(barrier_class_colours[1], barrier_class_colours[1] + 3));
    EXPECT_EQ(std::vector<int>(far, far + 3),
              std::vector<int>(barrier_class_colours[0], barrier_class_colours[0] + 3));

    std::ifstream in_summary(out / "summary.json");
    const nlohmann::json j = nlohmann::json::parse(in_summary);
    const nlohmann::json& b = j["barrier"];
    ASSERT_TRUE(b["enabled"].get<bool>());
    EXPECT_EQ(j["grid"]["cells"], nlohmann::json::array({20, 8, 20})) << "the scene's grid";
    EXPECT_EQ(b["resolution"], 32);
    const float range = b["range_m"].get<float>();
    EXPECT_EQ(range, 64.0f);
    EXPECT_EQ(b["box_min_m"], nlohmann::json::array({-64.0, 336.0, 216.0}));
    EXPECT_EQ(b["voxels"]["total"], 32 * 32 * 32);
    EXPECT_GT(b["voxels"]["dangerous"], 0) << "the camera's side of the interface";
    EXPECT_GT(b["voxels"]["outside"], 0) << "the far side";
    EXPECT_EQ(b["voxels"]["deadly"], 0) << "the deadly sphere lies 1.7 km away";
    EXPECT_EQ(b["voxels"]["geometry"], 0) << "the scene has no geometry voxelised";
    // Inside dangerous fog: negative, at least a voxel (the inside voxels next to the interface
    // are half a voxel from it; the camera is 20 m deep), never beyond the SNORM range.
    const float dangerous = b["min_distance_m"]["dangerous"].get<float>();
    EXPECT_LT(dangerous, -4.0f);
    EXPECT_GE(dangerous, -range);
    // No deadly voxel in the box: the field knows nothing beyond it and saturates at +range.
    EXPECT_EQ(b["min_distance_m"]["deadly"].get<float>(), range);
    if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

TEST(CliWorld, AFullAtlasDropsTheFarthestCells) {
    // The map's fourth state: an atlas of 4 slots for cells that need dozens; the ones left
    // are the farthest from the camera, read as empty.
    const fs::path dir = test::cli_temp_dir("world-full");
    const Scene s = scene::load_scene_file(write_world_scene(dir));
    WorldVolumeSettings small;
    small.atlas_tiles = 4;
    const reference::VoxelFogWorld world = reference::build_voxel_fog_world(s, small);
    std::size_t dropped = 0;
    for (const WorldCellState c : world.cells) dropped += c == WorldCellState::dropped;
    EXPECT_GT(dropped, 0u);
    EXPECT_LE(world.stats.allocated_tiles, 4u);
    std::size_t full = 0;
    for (const std::string& w : world.warnings) full += w.find("is full") != std::string::npos;
    EXPECT_EQ(full, 1u) << "the full atlas is said, once";
    fs::remove_all(dir);
}

TEST(CliWorld, RefusesBadArguments) {
    const fs::path dir = test::cli_temp_dir("world-bad");
    const std::string scene = write_world_scene(dir);
    const auto no_dump = test::run_cli("world " + scene);
    EXPECT_NE(no_dump.exit_code, 0);
    EXPECT_THAT(no_dump.output, HasSubstr("--dump"));

    const auto missing = test::run_cli("world " + (dir / "nope.json").string() + " --dump " +
                                       (dir / "out1").string());
    EXPECT_EQ(missing.exit_code, 1) << missing.output;
    EXPECT_THAT(missing.output, HasSubstr("nope.json"));
    EXPECT_FALSE(fs::exists(dir / "out1"));

    std::ofstream(dir / "plain.json") << R"({"brume_scene": 1})";
    const auto no_fog = test::run_cli("world " + (dir / "plain.json").string() + " --dump " +
                                      (dir / "out2").string());
    EXPECT_EQ(no_fog.exit_code, 1) << no_fog.output;
    EXPECT_THAT(no_fog.output, HasSubstr("media.fog_instances"));
    EXPECT_FALSE(fs::exists(dir / "out2"));

    std::ofstream(dir / "a_file") << "x";
    const auto not_dir = test::run_cli("world " + scene + " --dump " + (dir / "a_file").string());
    EXPECT_EQ(not_dir.exit_code, 1) << not_dir.output;
    EXPECT_THAT(not_dir.output, HasSubstr("--dump"));
    fs::remove_all(dir);
}

}  // namespace
}  // namespace brume
