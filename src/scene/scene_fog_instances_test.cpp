// media.fog_instances: the keys read into brume::FogInstanceDesc, the model path resolved
// against the scene's folder and refused at load when missing, every refusal naming the
// file, the instance's JSON pointer and the reason, and the way back through
// write_scene_json.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <glm/gtc/quaternion.hpp>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "brume/error.h"
#include "scene/scene_file.h"
#include "scene/scene_sections.h"
#include "support/test_files.h"

namespace brume::scene {
namespace {

using ::testing::HasSubstr;

class FogInstancesScene : public test::TempDirTest {
protected:
    void SetUp() override {
        TempDirTest::SetUp();
        std::filesystem::create_directories(dir_ / "models");
        // The parser checks that the file is there; what is in it is the world's to check.
        std::ofstream(path("models/bank.brumefog")) << "model";
    }
    Scene parse(const std::string& instances) const {
        return parse_scene(R"({"brume_scene": 1, "media": {"fog_instances": )" + instances + "}}",
                           "scene.json", dir_.string());
    }
    std::string error(const std::string& instances) const {
        return test::error_message_of([&] { parse(instances); });
    }
};

TEST_F(FogInstancesScene, KeysAreRead) {
    const Scene s = parse(R"([
        {"model": "models/bank.brumefog", "position": [10, 20, 30]},
        {"model": "models/bank.brumefog", "position": [-5, 0, 5], "rotation": [0, 90, 0],
         "scale": 2.5, "material": {"albedo": [0.8, 0.7, 0.6], "extinction": 0.2, "noise_type": 3,
         "noise_scale": 48, "noise_strength": 0.25, "danger": "dangerous"}}])");
    ASSERT_EQ(s.media.fog_instances.size(), 2u);
    const FogInstanceDesc& a = s.media.fog_instances[0];
    EXPECT_EQ(a.model, (dir_ / "models/bank.brumefog").lexically_normal().string());
    EXPECT_EQ(a.position, glm::vec3(10, 20, 30));
    EXPECT_EQ(a.rotation, glm::quat(1, 0, 0, 0));
    EXPECT_EQ(a.scale, 1.0f);
    // The defaults are FogMaterial's.
    EXPECT_EQ(a.material.extinction_per_m, FogMaterial{}.extinction_per_m);
    EXPECT_EQ(a.material.danger, DangerClass::none);
    const FogInstanceDesc& b = s.media.fog_instances[1];
    EXPECT_EQ(b.scale, 2.5f);
    // Yaw 90 degrees turns the model's +x to the world's -z (right-handed, +Y up).
    const glm::vec3 x = b.rotation * glm::vec3(1, 0, 0);
    EXPECT_NEAR(x.z, -1.0f, 1e-6f);
    EXPECT_EQ(b.material.scattering_albedo, glm::vec3(0.8f, 0.7f, 0.6f));
    EXPECT_EQ(b.material.extinction_per_m, 0.2f);
    EXPECT_EQ(b.material.noise_type, 3u);
    EXPECT_EQ(b.material.noise_scale_m, 48.0f);
    EXPECT_EQ(b.material.noise_strength, 0.25f);
    EXPECT_EQ(b.material.danger, DangerClass::dangerous);
}

TEST_F(FogInstancesScene, RotationIsYawPitchRollAsAMediumBoxs) {
    // R = Ry Rx Rz: roll first, then pitch, then yaw, each about the world's axes.
    const glm::quat q = fog_instance_rotation({30.0f, 45.0f, 60.0f});
    const glm::quat want = glm::angleAxis(glm::radians(45.0f), glm::vec3(0, 1, 0)) *
                           glm::angleAxis(glm::radians(30.0f), glm::vec3(1, 0, 0)) *
                           glm::angleAxis(glm::radians(60.0f), glm::vec3(0, 0, 1));
    EXPECT_NEAR(std::fabs(glm::dot(q, want)), 1.0f, 1e-6f);
}

TEST_F(FogInstancesScene, RefusalsNameTheInstanceAndTheKey) {
    EXPECT_THAT(error(R"([{"model": "models/bank.brumefog", "position": [0, 0, 0]},
                          {"model": "models/gone.brumefog", "position": [0, 0, 0]}])"),
                HasSubstr("scene.json: /media/fog_instances/1/model: fog model "
                          "\"models/gone.brumefog\" not found (looked for " +
                          (dir_ / "models/gone.brumefog").lexically_normal().string() + ")"));
    EXPECT_THAT(error(R"([{"position": [0, 0, 0]}])"),
                HasSubstr("/media/fog_instances/0/model: required key is missing"));
    EXPECT_THAT(error(R"([{"model": "", "position": [0, 0, 0]}])"),
                HasSubstr("/media/fog_instances/0/model"));
    EXPECT_THAT(error(R"([{"model": "models/bank.brumefog"}])"),
                HasSubstr("/media/fog_instances/0/position: required key is missing"));
    EXPECT_THAT(error(R"([{"model": "models/bank.brumefog", "position": [0, 0, 0], "scale": 0}])"),
                HasSubstr("/media/fog_instances/0/scale: must be a finite number >= 0.001"));
    EXPECT_THAT(
        error(
            R"([{"model": "models/bank.brumefog", "position": [0, 0, 0], "rotation": [0, 400, 0]}])"),
        HasSubstr("/media/fog_instances/0/rotation/1"));
    EXPECT_THAT(error(R"([{"model": "models/bank.brumefog", "position": [0, 0, 0],
                           "material": {"danger": "deadlly"}}])"),
                HasSubstr("/media/fog_instances/0/material/danger: unknown danger class "
                          "\"deadlly\" (did you mean \"deadly\"?)"));
    EXPECT_THAT(error(R"([{"model": "models/bank.brumefog", "position": [0, 0, 0],
                           "material": {"noise_type": 4}}])"),
                HasSubstr("/media/fog_instances/0/material/noise_type"));
    EXPECT_THAT(error(R"([{"model": "models/bank.brumefog", "position": [0, 0, 0],
                           "material": {"albedo": [0.5, 1.5, 0.5]}}])"),
                HasSubstr("/media/fog_instances/0/material/albedo/1"));
    EXPECT_THAT(error(R"([{"model": "models/bank.brumefog", "position": [0, 0, 0],
                           "material": {"extinction": -1}}])"),
                HasSubstr("/media/fog_instances/0/material/extinction"));
    EXPECT_THAT(error(R"([{"model": "models/bank.brumefog", "position": [0, 0, 0],
                           "material": {"albedoo": [1, 1, 1]}}])"),
                HasSubstr("(did you mean \"albedo\"?)"));
    EXPECT_THAT(
        error(R"([{"model": "models/bank.brumefog", "position": [0, 0, 0], "density": 2}])"),
        HasSubstr("/media/fog_instances/0/density: does not apply to a fog instance"));
    EXPECT_THAT(error(R"({"model": "models/bank.brumefog"})"),
                HasSubstr("/media/fog_instances: must be an array of fog instances"));
}

TEST_F(FogInstancesScene, TooManyInstancesAreRefusedWhileParsing) {
    std::string many = "[";
    for (std::uint32_t i = 0; i <= SceneLimits::max_fog_instances; ++i)
        many += std::string(i ? "," : "") + "{}";
    EXPECT_THAT(error(many + "]"), HasSubstr("SceneLimits::max_fog_instances"));
}

TEST_F(FogInstancesScene, WrittenAndReadBack) {
    const Scene a = parse(R"([
        {"model": "models/bank.brumefog", "position": [1.5, -2, 3], "rotation": [12, -70, 33],
         "scale": 0.75, "material": {"albedo": [0.3, 0.2, 0.1], "extinction": 0.5, "noise_type": 1,
         "noise_scale": 20, "noise_strength": 1, "danger": "deadly"}}])");
    const std::string text = write_scene_json(a);
    EXPECT_THAT(text, HasSubstr("\"model\": \"models/bank.brumefog\"")) << "relative to the scene";
    const Scene b = parse_scene(text, "written.json", dir_.string());
    ASSERT_EQ(b.media.fog_instances.size(), 1u);
    const FogInstanceDesc& x = a.media.fog_instances[0];
    const FogInstanceDesc& y = b.media.fog_instances[0];
    EXPECT_EQ(x.model, y.model);
    EXPECT_EQ(x.position, y.position);
    EXPECT_EQ(x.scale, y.scale);
    // Degrees from the quaternion and back: float rounding, a few 1e-7 of the unit quaternion.
    EXPECT_NEAR(std::fabs(glm::dot(x.rotation, y.rotation)), 1.0f, 1e-6f);
    EXPECT_EQ(x.material.scattering_albedo, y.material.scattering_albedo);
    EXPECT_EQ(x.material.extinction_per_m, y.material.extinction_per_m);
    EXPECT_EQ(x.material.noise_type, y.material.noise_type);
    EXPECT_EQ(x.material.noise_scale_m, y.material.noise_scale_m);
    EXPECT_EQ(x.material.noise_strength, y.material.noise_strength);
    EXPECT_EQ(x.material.danger, y.material.danger);
    // A pitch of 90 degrees (yaw and roll about one axis) comes back as the same rotation.
    const Scene c = parse(R"([{"model": "models/bank.brumefog", "position": [0, 0, 0],
                               "rotation": [90, 30, 20]}])");
    const Scene d = parse_scene(write_scene_json(c), "written.json", dir_.string());
    EXPECT_NEAR(
        std::fabs(glm::dot(c.media.fog_instances[0].rotation, d.media.fog_instances[0].rotation)),
        1.0f, 1e-6f);
}

}  // namespace
}  // namespace brume::scene
