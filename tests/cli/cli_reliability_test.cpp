// The `brume` command line under long runs and hostile input: each case with its exact
// message and exit code (tools/brume/main.cpp lists the codes).
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli/cli_run.h"
#include "io/image_io.h"

namespace {

namespace fs = std::filesystem;
using brume::test::CliRun;
using ::testing::HasSubstr;
using ::testing::StartsWith;

CliRun run(const std::string& args, const std::string& env = "") {
    return brume::test::run_cli(args, env);
}

// Files a writer left under a temporary name (io/atomic_file.h: ".<name>.tmp.<pid>.<n>").
std::vector<std::string> temporaries(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.path().filename().string().find(".tmp.") != std::string::npos)
            out.push_back(e.path().string());
    return out;
}

TEST(CliReliability, AMistypedCommandNamesTheCommands) {
    const CliRun r = run("rendr scene.json");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_THAT(r.output,
                StartsWith("error: unknown command \"rendr\" (did you mean \"render\"?); the "
                           "commands are: render, info, reference, atmosphere, compare"));
    const CliRun far = run("paint");
    EXPECT_EQ(far.exit_code, 2) << far.output;
    EXPECT_THAT(far.output, StartsWith("error: unknown command \"paint\"; the commands are: "));
}

TEST(CliReliability, OutOfRangeIntegersNameTheRange) {
    struct Case {
        std::string args, message;
    };
    const Case cases[] = {
        {"render --width 99999999999",
         "error: --width 99999999999: out of range; must be an integer in 1..16384\n"},
        {"render --height 0", "error: --height 0: out of range; must be an integer in 1..16384\n"},
        {"render --frames 100001",
         "error: --frames 100001: out of range; must be an integer in 1..100000\n"},
        {"render --frames -3", "error: --frames \"-3\": must be an integer in 1..100000\n"},
        {"reference --spp 0", "error: --spp 0: out of range; must be an integer in 1..1048576\n"},
        {"reference --width 18446744073709551616",
         "error: --width 18446744073709551616: out of range; must be an integer in 1..16384\n"},
        {"reference --frame 100000",
         "error: --frame 100000: out of range; must be an integer in 0..99999\n"},
    };
    for (const Case& c : cases) {
        const CliRun r = run(c.args);
        EXPECT_EQ(r.exit_code, 1) << c.args << ": " << r.output;
        EXPECT_EQ(r.output, c.message) << c.args;
    }
}

// The output folder is checked before any work: a file, a folder under a file, a folder that
// cannot be created. `reference` refuses at once (a million samples per pixel would take
// hours), with no internal error.
TEST(CliReliability, BadOutputFoldersAreRefusedBeforeTheWork) {
    const fs::path dir = brume::test::cli_temp_dir("bad-out");
    const std::string file = (dir / "a-file").string();
    std::ofstream(file) << "x";
    const std::string small = " --width 8 --height 8";
    struct Case {
        std::string args, message;
    };
    const Case cases[] = {
        {"render --out " + file + small, "error: --out " + file + ": is a file, not a folder\n"},
        {"render --out " + file + "/sub" + small,
         "error: --out " + file + "/sub: '" + file +
             "' is a file, so no folder can be made under it\n"},
        {"reference --spp 1000000 --out " + file + small,
         "error: --out " + file + ": is a file, not a folder\n"},
        {"atmosphere " + std::string(BRUME_TEST_SCENES) + "/atmosphere_noon.json --dump " + file,
         "error: --dump " + file + ": is a file, not a folder\n"},
        {"compare a.exr b.exr --out " + file,
         "error: --out " + file + ": is a file, not a folder\n"},
    };
    for (const Case& c : cases) {
        const auto t0 = std::chrono::steady_clock::now();
        const CliRun r = run(c.args);
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        EXPECT_EQ(r.exit_code, 1) << c.args << ": " << r.output;
        EXPECT_EQ(r.output, c.message) << c.args;
        // No Vulkan device, no render: well under the ~0.2 s a Vulkan instance alone takes
        // on lavapipe with validation, but 5 s for a loaded machine.
        EXPECT_LT(s, 5.0) << c.args;
    }
    // A folder that cannot be made (sysfs refuses even root).
    const CliRun sys = run("render --out /sys/brume-out" + small);
    EXPECT_EQ(sys.exit_code, 1) << sys.output;
    EXPECT_THAT(sys.output, StartsWith("error: --out /sys/brume-out: cannot create the output "
                                       "folder: "));
    EXPECT_THAT(sys.output, ::testing::Not(HasSubstr("internal error")));
    fs::remove_all(dir);
}

TEST(CliReliability, TrailingBytesAfterTheSceneAreRefused) {
    const fs::path dir = brume::test::cli_temp_dir("trailing");
    const std::string path = (dir / "nul.json").string();
    {
        std::ofstream out(path, std::ios::binary);
        out << R"({"brume_scene":1})";
        out.put('\0');
        out << "anything";
    }
    const CliRun r = run("render " + path + " --out " + (dir / "out").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_EQ(r.output, "error: " + path +
                            ": line 1, column 18: invalid JSON: a NUL byte (byte offset 17); "
                            "JSON text never contains one\n");
    fs::remove_all(dir);
}

TEST(CliReliability, LongKeysAreCutInMessages) {
    const fs::path dir = brume::test::cli_temp_dir("long-key");
    const std::string path = (dir / "key.json").string();
    const std::string key(10u << 20, 'k');
    std::ofstream(path) << R"({"brume_scene": 1, ")" << key << R"(": 1})";
    const CliRun r = run("render " + path + " --out " + (dir / "out").string());
    EXPECT_EQ(r.exit_code, 1);
    const std::string cut = std::string(64, 'k') + "...";
    EXPECT_THAT(r.output,
                StartsWith("error: " + path + ": /" + cut + ": unknown key \"" + cut + "\";"));
    // The message is one readable line, not the 10 MB key.
    EXPECT_LT(r.output.size(), 500u);
    fs::remove_all(dir);
}

// Ctrl-C during a long sequence: the frame in flight is finished, timing.json is written
// for the frames done, every file is whole, and the exit code is 130.
TEST(CliReliability, InterruptedRenderWritesTheTimingsSoFar) {
    const fs::path out = brume::test::cli_temp_dir("render-interrupt");
    const std::string cmd =
        "sh -c 'timeout 120 " + std::string(BRUME_CLI) + " render " +
        std::string(BRUME_TEST_SCENES) +
        "/ka_height_fog.json --width 16 --height 16 --quality low --frames 100000 --out " +
        out.string() + " >" + (out / "log.txt").string() + " 2>&1 & pid=$!; sleep 2; " +
        "while kill -INT $pid 2>/dev/null; do sleep 0.5; done; wait $pid; echo exit=$?'";
    FILE* pipe = popen(cmd.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string output;
    std::array<char, 256> buf;
    while (std::fgets(buf.data(), buf.size(), pipe)) output += buf.data();
    pclose(pipe);
    std::ifstream log_file(out / "log.txt");
    const std::string log((std::istreambuf_iterator<char>(log_file)),
                          std::istreambuf_iterator<char>());
    EXPECT_NE(output.find("exit=130"), std::string::npos) << output << log;
    EXPECT_THAT(log, HasSubstr("of 100000 frames rendered"));
    ASSERT_TRUE(fs::exists(out / "timing.json")) << log;
    ASSERT_TRUE(fs::exists(out / "timing.txt"));
    EXPECT_TRUE(temporaries(out).empty());
    std::size_t beauty = 0;
    for (const auto& e : fs::directory_iterator(out))
        if (e.path().extension() == ".exr") {
            const auto image = brume::io::read_exr(e.path().string());  // throws if cut short
            EXPECT_EQ(image.width, 16u);
            ++beauty;
        }
    EXPECT_GT(beauty, 0u);
    fs::remove_all(out);
}

// A validation message fails the run (exit 4) after the outputs. The layer's best-practices
// checks are turned on through its environment to have messages to report.
TEST(CliReliability, ValidationMessagesFailTheRun) {
    const std::string env = "VK_LAYER_ENABLES=VK_VALIDATION_FEATURE_ENABLE_BEST_PRACTICES_EXT";
    const CliRun r = run("info --validation", env);
    EXPECT_EQ(r.exit_code, 4) << r.output;
    EXPECT_THAT(r.output, HasSubstr("validation warning: "));
    EXPECT_THAT(r.output, ::testing::ContainsRegex(
                              "error: the Vulkan validation layer reported [0-9]+ messages?\n$"));
    const fs::path out = brume::test::cli_temp_dir("validation");
    const CliRun render =
        run("render --validation --width 8 --height 8 --quality low --out " + out.string(), env);
    EXPECT_EQ(render.exit_code, 4) << render.output;
    EXPECT_TRUE(fs::exists(out / "beauty.exr"));
    fs::remove_all(out);
}

// Every scene the repository ships renders (tiny, one frame, validation on) with exit 0;
// one test per scene file, so that they run in parallel.
std::vector<std::string> shipped_scenes() {
    std::vector<std::string> scenes;
    for (const char* folder : {BRUME_SOURCE_DIR "/scenes", BRUME_TEST_SCENES})
        for (const auto& e : fs::directory_iterator(folder))
            if (e.path().extension() == ".json") scenes.push_back(e.path().string());
    std::sort(scenes.begin(), scenes.end());
    return scenes;
}

class ShippedScene : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedScene, Renders) {
    const fs::path scene = GetParam();
    const fs::path out = brume::test::cli_temp_dir("shipped-" + scene.stem().string());
    const CliRun r =
        run("render " + scene.string() +
            " --width 16 --height 9 --frames 1 --quality low --validation --out " + out.string());
    EXPECT_EQ(r.exit_code, 0) << scene << "\n" << r.output;
    EXPECT_TRUE(fs::exists(out / "beauty.exr"));
    EXPECT_TRUE(temporaries(out).empty());
    fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(CliReliability, ShippedScene, ::testing::ValuesIn(shipped_scenes()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                             // scenes/x.json -> x, tests/scenes/x.json -> tests_x
                             const bool test_scene =
                                 param_info.param.rfind(BRUME_TEST_SCENES, 0) == 0;
                             std::string name = std::string(test_scene ? "tests_" : "") +
                                                fs::path(param_info.param).stem().string();
                             for (char& c : name)
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return name;
                         });

TEST(CliReliability, AllShippedScenesAreRendered) {
    // scenes/default.json and the eleven of tests/scenes/ at the time of writing: the list
    // is read from the folders, so a lost folder must not pass as "nothing to render".
    EXPECT_GE(shipped_scenes().size(), 12u);
}

// The depth AOV holds linear depth in metres and 0 where there is no surface (the sky), so
// every pixel is finite and `brume compare` reads it.
TEST(CliReliability, DepthAovIsFiniteAndComparable) {
    const fs::path out = brume::test::cli_temp_dir("depth");
    const CliRun r =
        run("render --width 32 --height 18 --quality low --aov depth --out " + out.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto depth = brume::io::read_exr((out / "depth.exr").string());
    std::size_t sky = 0, surface = 0;
    for (std::size_t i = 0; i < depth.pixel_count(); ++i) {
        const float d = depth.pixels[i * 4];
        ASSERT_TRUE(std::isfinite(d));
        ASSERT_GE(d, 0.0f);
        (d == 0.0f ? sky : surface) += 1;
    }
    // The default scene has both sky and ground in view.
    EXPECT_GT(sky, 0u);
    EXPECT_GT(surface, 0u);
    const std::string exr = (out / "depth.exr").string();
    const CliRun cmp = run("compare " + exr + " " + exr + " --min-psnr 60");
    EXPECT_EQ(cmp.exit_code, 0) << cmp.output;
    fs::remove_all(out);
}

}  // namespace
