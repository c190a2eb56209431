// A model baked by the asset pipeline (a recipe's sphere at the world's 16 m voxels), placed
// by a scene file's media.fog_instances and spawned into a FogWorld: the scene's path resolves
// to the file the world opens, and the grid is the rebuild's with real tile kinds.
#include <cstdio>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "assets/bake_fixtures.h"
#include "brume/fog_world.h"
#include "scene/scene_file.h"
#include "support/test_files.h"
#include "world/world_state.h"

namespace brume::world {
namespace {

using ::testing::HasSubstr;

TEST(BakedWorld, ASceneOfBakedModelsFillsTheGrid) {
    test::TempDir dir;
    // A 600 m sphere of density 1: at 16 m voxels, uniform tiles inside, compressed ones on
    // its surface and empty ones at the corners of its tile grid.
    const assets::BakedModel baked =
        test::bake_recipe_text(test::sphere_recipe(300.0, 1.0, 8.0), 16.0).model;
    ASSERT_GT(baked.header.stats.uniform_tiles, 0u);
    ASSERT_GT(baked.header.stats.compressed_tiles, 0u);
    std::filesystem::create_directories(dir.path() / "fog");
    assets::write_fog_model(dir.file("fog/sphere.brumefog"), baked);
    const Scene s = scene::parse_scene(R"({"brume_scene": 1, "media": {"fog_instances": [
        {"model": "fog/sphere.brumefog", "position": [0, 400, 0]},
        {"model": "fog/sphere.brumefog", "position": [1500, 300, -900], "rotation": [0, 30, 0],
         "scale": 1.5, "material": {"danger": "deadly", "extinction": 0.02}},
        {"model": "fog/sphere.brumefog", "position": [-2000, 200, 1200], "scale": 0.5}]}})",
                                       "world.json", dir.str());
    FogWorld world(WorldVolumeSettings{});  // the talk's grid
    const std::vector<FogInstanceId> ids = world.spawn_all(s.media.fog_instances);
    ASSERT_EQ(ids.size(), 3u);
    EXPECT_EQ(world.stats().models, 1u) << "three instances, one file open";
    for (int f = 0; f < 200 && world.state().grid.dirty_cells() > 0; ++f) {
        world.update(glm::vec3(0.0f, 100.0f, 0.0f));
        world.state().cache.wait_idle();
    }
    ASSERT_EQ(world.state().grid.dirty_cells(), 0u);
    EXPECT_TRUE(world.state().grid.check_invariants().empty());
    const auto problems =
        world.state().grid.compare_with_rebuild(world.state().instances, world.state().cache);
    EXPECT_TRUE(problems.empty()) << (problems.empty() ? "" : problems[0]);
    const FogWorldStats st = world.stats();
    std::printf(
        "baked sphere: %u tiles (%u empty, %u uniform, %u compressed); world: %u own "
        "tiles, %u uniform cells in %u shared, %llu model tiles loaded\n",
        baked.header.tile_count, baked.header.stats.empty_tiles, baked.header.stats.uniform_tiles,
        baked.header.stats.compressed_tiles, st.own_tiles, st.uniform_cells, st.uniform_tiles,
        static_cast<unsigned long long>(st.cache_loads));
    EXPECT_GT(st.own_tiles, 0u);
    // The loads are the compressed tiles the cells read, at most all of them.
    EXPECT_GT(st.cache_loads, 0u);
    EXPECT_LE(st.cache_loads, baked.header.stats.compressed_tiles);
    EXPECT_EQ(st.cache_load_failures, 0u);
}

TEST(BakedWorld, AModelMissingFromTheSceneIsReportedAtLoad) {
    test::TempDir dir;
    EXPECT_THAT(test::error_message_of([&] {
                    scene::parse_scene(R"({"brume_scene": 1, "media": {"fog_instances": [
                        {"model": "fog/gone.brumefog", "position": [0, 0, 0]}]}})",
                                       "world.json", dir.str());
                }),
                HasSubstr("world.json: /media/fog_instances/0/model: fog model "
                          "\"fog/gone.brumefog\" not found"));
}

}  // namespace
}  // namespace brume::world
