// The asset commands end to end, as an artist runs them: the shipped example recipe baked
// and inspected, a small noise texture generated, and each refusing a missing input with
// exit 1 and writing nothing.
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli/cli_run.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string k_recipe = std::string(BRUME_SOURCE_DIR) + "/assets/fog/example_recipe.json";

TEST(CliAssets, TheExampleRecipeBakesAndInspects) {
    const fs::path dir = brume::test::cli_temp_dir("bake");
    const std::string model = (dir / "example.brumefog").string();
    const auto bake = brume::test::run_cli("bake " + k_recipe + " --out " + model);
    ASSERT_EQ(bake.exit_code, 0) << bake.output;
    // The summary a user reads: tiles by kind, bytes per voxel, the mass kept, conservative
    // distances.
    EXPECT_THAT(bake.output, HasSubstr("tiles: "));
    EXPECT_THAT(bake.output, HasSubstr("B per voxel"));
    EXPECT_THAT(bake.output, HasSubstr("(conservative)"));
    EXPECT_TRUE(fs::is_regular_file(model));

    const auto inspect = brume::test::run_cli("inspect " + model + " --out " +
                                              (dir / "slices").string() + " --source " + k_recipe);
    ASSERT_EQ(inspect.exit_code, 0) << inspect.output;
    EXPECT_THAT(inspect.output, HasSubstr("density error max"));
    std::size_t pngs = 0;
    for (const auto& e : fs::directory_iterator(dir / "slices"))
        pngs += e.path().extension() == ".png";
    EXPECT_EQ(pngs, 2u) << "a density and a distance slice";
    fs::remove_all(dir);
}

TEST(CliAssets, ASmallNoiseTextureIsGenerated) {
    const fs::path dir = brume::test::cli_temp_dir("noise");
    const fs::path config = dir / "noise.json";
    std::ofstream(config) << R"({"size": 16, "seed": 3, "channels": [
        {"kind": "alligator", "frequency": 2, "octaves": 2, "lacunarity": 2, "gain": 0.5, "remap": [0, 0.5]},
        {"kind": "alligator", "frequency": 4, "octaves": 1, "lacunarity": 2, "gain": 0.5, "remap": [0, 0.5]},
        {"kind": "curly_alligator", "frequency": 2, "octaves": 2, "lacunarity": 2, "gain": 0.5,
         "curl_strength": 0.5, "remap": [0, 0.5]},
        {"kind": "curly_alligator", "frequency": 4, "octaves": 1, "lacunarity": 2, "gain": 0.5,
         "curl_strength": 0.5, "remap": [0, 0.5]}]})";
    const std::string out = (dir / "noise.ktx2").string();
    const auto r = brume::test::run_cli("noise " + config.string() + " --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // 16^3 RGBA8 texels and the KTX2 header, index and format descriptor around them.
    EXPECT_GT(fs::file_size(out), 16u * 16u * 16u * 4u);
    fs::remove_all(dir);
}

TEST(CliAssets, MissingInputsAreRefusedAndWriteNothing) {
    const fs::path dir = brume::test::cli_temp_dir("missing");
    for (const std::string command : {"bake", "noise"}) {
        const std::string out = (dir / (command + ".out")).string();
        const auto r =
            brume::test::run_cli(command + " " + (dir / "nothing.json").string() + " --out " + out);
        EXPECT_EQ(r.exit_code, 1) << command << ": " << r.output;
        EXPECT_THAT(r.output, HasSubstr("nothing.json")) << command;
        EXPECT_FALSE(fs::exists(out)) << command;
    }
    const auto r = brume::test::run_cli("inspect " + (dir / "nothing.brumefog").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_THAT(r.output, HasSubstr("nothing.brumefog"));
    fs::remove_all(dir);
}

}  // namespace
