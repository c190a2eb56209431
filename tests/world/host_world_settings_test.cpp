// A scene file's media.world and media.barrier reach the volumetrics context the demo host
// makes (VolumetricsDesc::world and ::barrier): the world volume has the scene's grid and
// budgets, the barrier field the scene's box, and a disabled barrier runs no field.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "assets/fog_model_writer.h"
#include "brume/error.h"
#include "brume/host_scene.h"
#include "context/volumetrics_state.h"
#include "demo/host_state.h"
#include "scene/scene_file.h"
#include "world/barrier_field.h"
#include "world/world_gpu_rig.h"

namespace brume {
namespace {

class HostWorldSettings : public test::GpuTest {
protected:
    // A scene of one fog instance with the given media.world and media.barrier objects.
    Scene scene(const std::string& world, const std::string& barrier) {
        const std::filesystem::path folder =
            std::filesystem::temp_directory_path() / "brume-host-world-settings";
        std::filesystem::create_directories(folder);
        assets::write_fog_model((folder / "sphere.brumefog").string(),
                                test::bake_recipe_text(test::soft_sphere_recipe(30.0), 4.0).model);
        return scene::parse_scene(R"({"brume_scene": 1,
            "camera": {"position": [0, 10, 45], "target": [0, 10, 0]}, "quality": "low",
            "media": {"fog_instances": [{"model": "sphere.brumefog", "position": [0, 10, 0]}],
                      "world": )" + world +
                                      R"(, "barrier": )" + barrier + "}}",
                                  "settings.json", folder.string());
    }
};

TEST_F(HostWorldSettings, TheScenesSettingsReachTheContext) {
    const Scene s = scene(R"({"cells": [8, 4, 8], "cell_size": 120, "origin": [-480, -120, -480],
                              "atlas_tiles": 64, "tile_updates_per_frame": 4})",
                          R"({"resolution": 32, "voxel_size": 2, "inside_density": 0.25})");
    HostScene host(ctx(), s, 16, 16);
    VolumetricsContext& vc = *host.state().volumetrics;
    ASSERT_TRUE(vc.has_fog_world());
    const WorldVolumeSettings& w = vc.fog_world().settings();
    EXPECT_EQ(w.cells, glm::uvec3(8, 4, 8));
    EXPECT_EQ(w.cell_size_m, 120.0f);
    EXPECT_EQ(w.origin_m, glm::vec3(-480.0f, -120.0f, -480.0f));
    EXPECT_EQ(w.atlas_tiles, 64u);
    EXPECT_EQ(w.tile_updates_per_frame, 4u);
    ASSERT_NE(vc.state().barrier, nullptr);
    const world::BarrierSettings& b = vc.state().barrier->settings();
    EXPECT_EQ(b.resolution, 32u);
    EXPECT_EQ(b.voxel_m, 2.0f);
    EXPECT_EQ(b.inside_density, 0.25f);
}

TEST_F(HostWorldSettings, ADisabledBarrierRunsNoField) {
    const Scene s = scene("{}", R"({"enabled": false})");
    HostScene host(ctx(), s, 16, 16);
    VolumetricsContext& vc = *host.state().volumetrics;
    ASSERT_TRUE(vc.has_fog_world());
    EXPECT_EQ(vc.fog_world().settings().cells, glm::uvec3(43, 13, 43)) << "the talk's grid";
    EXPECT_EQ(vc.state().barrier, nullptr);
    const glm::vec3 point(0.0f);
    EXPECT_THROW(vc.request_barrier_distances({&point, 1}), Error);
}

}  // namespace
}  // namespace brume
