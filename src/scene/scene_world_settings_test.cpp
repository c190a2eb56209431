// media.world and media.barrier: the world volume's grid and budgets (WorldVolumeSettings) and
// the barrier field's settings (BarrierDesc) read from a scene file, defaulted to the talk's
// when absent, written back by write_scene_json; every bad value refused naming the key and the
// reason, by the file (its JSON pointer), by brume::validate (the field) and by the checks the
// volumetrics context runs (world::check_world_settings, world::check_barrier_settings), so
// that what a file accepts the world accepts.
#include <cstdint>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "brume/error.h"
#include "brume/scene_validate.h"
#include "scene/scene_file.h"
#include "support/test_files.h"
#include "world/barrier_field.h"
#include "world/world_settings.h"

namespace brume::scene {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "no error";
}

Scene parse_media(const std::string& media) {
    return parse_scene(R"({"brume_scene": 1, "media": )" + media + "}", "scene.json", "");
}

TEST(SceneWorldSettings, AbsentKeysAreTheTalksDefaults) {
    const Scene s = parse_media("{}");
    const WorldVolumeSettings w{};
    EXPECT_EQ(s.media.world.cells, w.cells);
    EXPECT_EQ(s.media.world.cell_size_m, 240.0f);
    EXPECT_EQ(s.media.world.origin_m, w.origin_m);
    EXPECT_EQ(s.media.world.atlas_tiles, 4096u);
    EXPECT_EQ(s.media.world.model_cache_bytes, 64ull << 20);
    EXPECT_TRUE(s.media.barrier.enabled);
    EXPECT_EQ(s.media.barrier.resolution, 128u);
    EXPECT_EQ(s.media.barrier.voxel_m, 1.0f);
    // An empty object is the defaults too.
    const Scene e = parse_media(R"({"world": {}, "barrier": {}})");
    EXPECT_EQ(e.media.world.cells, w.cells);
    EXPECT_EQ(e.media.barrier.inside_density, 0.5f);
}

constexpr const char* k_every_key = R"({
    "world": {"cells": [8, 4, 8], "cell_size": 120, "origin": [-480, -120, -480.5],
              "atlas_tiles": 512, "tile_updates_per_frame": 8, "max_instances": 16,
              "model_cache_bytes": 6000000000, "model_tile_loads_per_frame": 64},
    "barrier": {"enabled": false, "resolution": 64, "voxel_size": 0.25, "inside_density": 0.3,
                "solid_occupancy": 0.75}})";

TEST(SceneWorldSettings, EveryKeyIsRead) {
    const Scene s = parse_media(k_every_key);
    const WorldVolumeSettings& w = s.media.world;
    EXPECT_EQ(w.cells, glm::uvec3(8, 4, 8));
    EXPECT_EQ(w.cell_size_m, 120.0f);
    EXPECT_EQ(w.origin_m, glm::vec3(-480.0f, -120.0f, -480.5f));
    EXPECT_EQ(w.atlas_tiles, 512u);
    EXPECT_EQ(w.tile_updates_per_frame, 8u);
    EXPECT_EQ(w.max_instances, 16u);
    EXPECT_EQ(w.model_cache_bytes, 6000000000ull) << "a byte budget past 32 bits";
    EXPECT_EQ(w.model_tile_loads_per_frame, 64u);
    const BarrierDesc& b = s.media.barrier;
    EXPECT_FALSE(b.enabled);
    EXPECT_EQ(b.resolution, 64u);
    EXPECT_EQ(b.voxel_m, 0.25f);
    EXPECT_EQ(b.inside_density, 0.3f);
    EXPECT_EQ(b.solid_occupancy, 0.75f);
    // What the file accepts, the world and the barrier field accept.
    EXPECT_NO_THROW(world::check_world_settings(w, "world"));
    EXPECT_NO_THROW(world::check_barrier_settings(
        {b.resolution, b.voxel_m, b.inside_density, b.solid_occupancy}, "barrier"));
}

TEST(SceneWorldSettings, WrittenAndReadBack) {
    const Scene a = parse_media(k_every_key);
    const std::string text = write_scene_json(a);
    EXPECT_THAT(text, HasSubstr("\"model_cache_bytes\": 6000000000"));
    EXPECT_THAT(text, HasSubstr("\"cells\": [8, 4, 8]"));
    const Scene b = parse_scene(text, "written.json", "");
    EXPECT_EQ(a.media.world.cells, b.media.world.cells);
    EXPECT_EQ(a.media.world.cell_size_m, b.media.world.cell_size_m);
    EXPECT_EQ(a.media.world.origin_m, b.media.world.origin_m);
    EXPECT_EQ(a.media.world.atlas_tiles, b.media.world.atlas_tiles);
    EXPECT_EQ(a.media.world.tile_updates_per_frame, b.media.world.tile_updates_per_frame);
    EXPECT_EQ(a.media.world.max_instances, b.media.world.max_instances);
    EXPECT_EQ(a.media.world.model_cache_bytes, b.media.world.model_cache_bytes);
    EXPECT_EQ(a.media.world.model_tile_loads_per_frame, b.media.world.model_tile_loads_per_frame);
    EXPECT_EQ(a.media.barrier.enabled, b.media.barrier.enabled);
    EXPECT_EQ(a.media.barrier.resolution, b.media.barrier.resolution);
    EXPECT_EQ(a.media.barrier.voxel_m, b.media.barrier.voxel_m);
    EXPECT_EQ(a.media.barrier.inside_density, b.media.barrier.inside_density);
    EXPECT_EQ(a.media.barrier.solid_occupancy, b.media.barrier.solid_occupancy);
    EXPECT_EQ(write_scene_json(b), text) << "canonical: writing again changes nothing";
}

// One bad value: the file's media object, what its message says after "scene.json: ", the
// same value through the API, what validate() says, and whether the context's own check
// refuses it (every case: the file must refuse nothing the world accepts, and the reverse).
struct BadSetting {
    const char* name;
    std::string media;
    std::string file_says;
    std::function<void(WorldVolumeSettings&, BarrierDesc&)> api;  // empty: the file's own rule
    std::string api_says;
};

std::vector<BadSetting> bad_settings() {
    using W = WorldVolumeSettings;
    using B = BarrierDesc;
    return {
        {"CellsZero", R"({"world": {"cells": [0, 13, 43]}})",
         "/media/world/cells/0: must be a finite number >= 1 (got 0)",
         [](W& w, B&) { w.cells.x = 0; }, "desc.world.cells[0]: 0 is outside [1, 1024]"},
        {"CellsPastTheAxisLimit", R"({"world": {"cells": [43, 1025, 43]}})",
         "/media/world/cells/1: must be a finite number <= 1024 (got 1025)",
         [](W& w, B&) { w.cells.y = 1025; }, "desc.world.cells[1]: 1025 is outside [1, 1024]"},
        {"CellsNotWhole",
         R"({"world": {"cells": [43, 13.5, 43]}})",
         "/media/world/cells/1: must be a whole number of cells, written as an integer (got "
         "13.5)",
         {},
         ""},
        {"TooManyCells", R"({"world": {"cells": [1024, 1024, 8]}})",
         "/media/world/cells: 1024 x 1024 x 8 = 8388608 cells; at most 4194304",
         [](W& w, B&) {
             w.cells = {1024, 1024, 8};
         },
         "desc.world.cells: 1024 x 1024 x 8 = 8388608 cells; at most 4194304"},
        {"CellSizeZero", R"({"world": {"cell_size": 0}})",
         "/media/world/cell_size: must be a finite number > 0 (got 0)",
         [](W& w, B&) { w.cell_size_m = 0.0f; }, "desc.world.cell_size: 0 is outside (0, 1000000]"},
        {"CellSizeNotFinite", "", "", [](W& w, B&) { w.cell_size_m = INFINITY; },
         "desc.world.cell_size: not finite"},
        // The file's coordinate limit (SceneLimits::max_coordinate_m), stricter than the world's
        // (finite): no instance of the file can lie beyond it either.
        {"OriginFar",
         R"({"world": {"origin": [0, -2e6, 0]}})",
         "/media/world/origin/1: must be a finite number >= -1000000 (got -2000000.0)",
         {},
         ""},
        {"OriginNotFinite", "", "", [](W& w, B&) { w.origin_m.z = NAN; },
         "desc.world.origin: not finite"},
        {"AtlasZero", R"({"world": {"atlas_tiles": 0}})",
         "/media/world/atlas_tiles: must be an integer >= 1 (got 0)",
         [](W& w, B&) { w.atlas_tiles = 0; }, "desc.world.atlas_tiles: 0 is outside [1, 32767]"},
        {"AtlasPastFifteenBits", R"({"world": {"atlas_tiles": 32768}})",
         "/media/world/atlas_tiles: must be an integer <= 32767 (got 32768)",
         [](W& w, B&) { w.atlas_tiles = 32768; },
         "desc.world.atlas_tiles: 32768 is outside [1, 32767]"},
        {"NoTileUpdates", R"({"world": {"tile_updates_per_frame": 0}})",
         "/media/world/tile_updates_per_frame: must be an integer >= 1 (got 0)",
         [](W& w, B&) { w.tile_updates_per_frame = 0; },
         "desc.world.tile_updates_per_frame: 0 is outside [1, 4294967295]"},
        {"NoInstances", R"({"world": {"max_instances": 0}})",
         "/media/world/max_instances: must be an integer >= 1 (got 0)",
         [](W& w, B&) { w.max_instances = 0; },
         "desc.world.max_instances: 0 is outside [1, 4294967295]"},
        {"NoModelTileLoads", R"({"world": {"model_tile_loads_per_frame": 0}})",
         "/media/world/model_tile_loads_per_frame: must be an integer >= 1 (got 0)",
         [](W& w, B&) { w.model_tile_loads_per_frame = 0; },
         "desc.world.model_tile_loads_per_frame: 0 is outside [1, 4294967295]"},
        {"CacheSmallerThanTwoFramesOfLoads", R"({"world": {"model_cache_bytes": 2093056}})",
         "/media/world/model_cache_bytes: the model cache (model_cache_bytes = 2093056) must hold "
         "two frames of model_tile_loads_per_frame = 256 tiles of 4096 bytes: at least 2097152",
         [](W& w, B&) { w.model_cache_bytes = 2093056; },
         "desc.world.model_cache_bytes: the model cache (model_cache_bytes = 2093056)"},
        {"LoadsPastTheDefaultCache", R"({"world": {"model_tile_loads_per_frame": 8193}})",
         "/media/world/model_tile_loads_per_frame: the model cache (model_cache_bytes = 67108864) "
         "must hold two frames",
         [](W& w, B&) { w.model_tile_loads_per_frame = 8193; },
         "desc.world.model_cache_bytes: the model cache"},
        {"CacheBytesNotInteger",
         R"({"world": {"model_cache_bytes": 1.5e7}})",
         "/media/world/model_cache_bytes: must be an integer (got 15000000.0)",
         {},
         ""},
        {"WorldMisspelt",
         R"({"world": {"atlas_tile": 8}})",
         "/media/world/atlas_tile: unknown key \"atlas_tile\" (did you mean \"atlas_tiles\"?)",
         {},
         ""},
        {"WorldNotObject", R"({"world": 43})", "/media/world: must be an object", {}, ""},
        {"BarrierNotPowerOfTwo", R"({"barrier": {"resolution": 96}})",
         "/media/barrier/resolution: 96 is not a power of two", [](W&, B& b) { b.resolution = 96; },
         "desc.barrier.resolution: 96 is not a power of two"},
        {"BarrierTooSmall", R"({"barrier": {"resolution": 8}})",
         "/media/barrier/resolution: must be an integer >= 16 (got 8)",
         [](W&, B& b) { b.resolution = 8; }, "desc.barrier.resolution: 8 is outside [16, 256]"},
        {"BarrierTooLarge", R"({"barrier": {"resolution": 512}})",
         "/media/barrier/resolution: must be an integer <= 256 (got 512)",
         [](W&, B& b) { b.resolution = 512; }, "desc.barrier.resolution: 512 is outside [16, 256]"},
        {"BarrierVoxelZero", R"({"barrier": {"voxel_size": 0}})",
         "/media/barrier/voxel_size: must be a finite number > 0 (got 0)",
         [](W&, B& b) { b.voxel_m = 0.0f; }, "desc.barrier.voxel_size: 0 is outside (0, 1000000]"},
        {"BarrierVoxelNaN", "", "", [](W&, B& b) { b.voxel_m = NAN; },
         "desc.barrier.voxel_size: not finite"},
        {"InsideDensityZero", R"({"barrier": {"inside_density": 0}})",
         "/media/barrier/inside_density: must be a finite number > 0 (got 0)",
         [](W&, B& b) { b.inside_density = 0.0f; },
         "desc.barrier.inside_density: 0 is outside (0, inf]"},
        {"InsideDensityNotFinite", "", "", [](W&, B& b) { b.inside_density = INFINITY; },
         "desc.barrier.inside_density: not finite"},
        {"SolidOccupancyAboveOne", R"({"barrier": {"solid_occupancy": 1.5}})",
         "/media/barrier/solid_occupancy: must be a finite number <= 1 (got 1.5)",
         [](W&, B& b) { b.solid_occupancy = 1.5f; },
         "desc.barrier.solid_occupancy: 1.5 is outside (0, 1]"},
        {"SolidOccupancyZero", R"({"barrier": {"solid_occupancy": 0}})",
         "/media/barrier/solid_occupancy: must be a finite number > 0 (got 0)",
         [](W&, B& b) { b.solid_occupancy = 0.0f; },
         "desc.barrier.solid_occupancy: 0 is outside (0, 1]"},
        {"EnabledNotBoolean",
         R"({"barrier": {"enabled": "yes"}})",
         "/media/barrier/enabled: must be true or false",
         {},
         ""},
        {"BarrierMisspelt",
         R"({"barrier": {"resolutoin": 64}})",
         "/media/barrier/resolutoin: unknown key \"resolutoin\" (did you mean \"resolution\"?)",
         {},
         ""},
    };
}

class BadWorldSetting : public ::testing::TestWithParam<BadSetting> {};

TEST_P(BadWorldSetting, RefusedByTheFileTheApiAndTheWorld) {
    const BadSetting& c = GetParam();
    if (!c.media.empty()) {
        EXPECT_THAT(error_of([&] { parse_media(c.media); }),
                    HasSubstr("scene.json: " + c.file_says));
    }
    if (!c.api) return;
    WorldVolumeSettings w;
    BarrierDesc b;
    c.api(w, b);
    EXPECT_THAT(error_of([&] {
                    validate(w, "desc.world");
                    validate(b, "desc.barrier");
                }),
                HasSubstr(c.api_says));
    // The context's own checks refuse the same value (their messages are theirs).
    const auto context_checks = [&] {
        world::check_world_settings(w, "VolumetricsDesc.world");
        world::check_barrier_settings(
            {b.resolution, b.voxel_m, b.inside_density, b.solid_occupancy},
            "VolumetricsDesc.barrier");
    };
    EXPECT_THROW(context_checks(), Error);
}

INSTANTIATE_TEST_SUITE_P(SceneWorldSettings, BadWorldSetting, ::testing::ValuesIn(bad_settings()),
                         [](const ::testing::TestParamInfo<BadSetting>& param_info) {
                             return std::string(param_info.param.name);
                         });

TEST(SceneWorldSettings, MoreInstancesThanTheWorldHoldsAreRefused) {
    test::TempDir dir;
    // The model must exist when the scene is read; its content is the world's to check.
    std::ofstream(dir.file("fog.brumefog")) << "a model";
    const std::string instance = R"({"model": "fog.brumefog", "position": [0, 0, 0]})";
    const std::string text = R"({"brume_scene": 1, "media": {"fog_instances": [)" + instance +
                             ", " + instance + ", " + instance +
                             R"(], "world": {"max_instances": 2}}})";
    EXPECT_THAT(error_of([&] { parse_scene(text, "scene.json", dir.str()); }),
                HasSubstr("scene.json: /media/fog_instances: holds 3 fog instances, more than "
                          "world.max_instances = 2"));
    // At the limit it is read.
    const std::string two = R"({"brume_scene": 1, "media": {"fog_instances": [)" + instance + ", " +
                            instance + R"(], "world": {"max_instances": 2}}})";
    EXPECT_EQ(parse_scene(two, "scene.json", dir.str()).media.fog_instances.size(), 2u);
}

}  // namespace
}  // namespace brume::scene
