// `brume noise` as a library call (src/app/noise_job.h): the KTX2 it writes reads back as the
// generated noise, the slices are the texture's, and a bad configuration writes nothing.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "app/noise_job.h"
#include "io/image_io.h"
#include "support/test_files.h"
#include "voxel/ktx2.h"

namespace brume {
namespace {

const char* k_small = R"({"size": 16, "seed": 7, "channels": [
    {"kind": "alligator", "frequency": 2},
    {"kind": "alligator", "frequency": 4, "octaves": 2},
    {"kind": "curly_alligator", "frequency": 2, "curl_strength": 0.5},
    {"kind": "curly_alligator", "frequency": 4, "octaves": 1, "remap": [0.0, 0.5]}]})";

TEST(NoiseJob, WritesTheTextureAndSlices) {
    test::TempDir dir("noise_job");
    std::ofstream(dir.file("n.json")) << k_small;
    NoiseJobOptions o{dir.file("n.json"), dir.file("out/n.ktx2"), dir.file("slices")};
    const NoiseJobReport report = run_noise_job(o, {});
    const voxel::Rgba8Volume v = voxel::read_ktx2(o.out_path);
    const assets::DetailNoiseVolume expected = assets::generate_detail_noise(report.config, {});
    EXPECT_EQ(v.width, 16u);
    EXPECT_EQ(v.depth, 16u);
    EXPECT_EQ(v.texels, expected.rgba);
    ASSERT_EQ(report.files.size(), 1u + 4 * 4);  // the KTX2, 4 slices of 4 channels
    EXPECT_EQ(report.ktx2_bytes, std::filesystem::file_size(o.out_path));
    // The slice of channel B at z = 8 is that channel's bytes, grey and opaque.
    const io::ImageRGBA8 slice = io::read_png(dir.file("slices/noise_b_z008.png"));
    ASSERT_EQ(slice.width, 16u);
    for (std::uint32_t y = 0; y < 16; ++y)
        for (std::uint32_t x = 0; x < 16; ++x) {
            const std::uint8_t b = v.texels[((8u * 16 + y) * 16 + x) * 4 + 2];
            ASSERT_EQ(slice.at(x, y)[0], b);
            ASSERT_EQ(slice.at(x, y)[1], b);
            ASSERT_EQ(slice.at(x, y)[3], 255);
        }
    const std::string summary = format_noise_summary(report);
    EXPECT_NE(summary.find("detail noise 16x16x16 RGBA8, seed 7"), std::string::npos) << summary;
    EXPECT_NE(summary.find("curly_alligator"), std::string::npos) << summary;
}

TEST(NoiseJob, ABadConfigurationWritesNothing) {
    test::TempDir dir("noise_job");
    std::ofstream(dir.file("bad.json")) << R"({"size": 16, "channels": [1, 2, 3, 4]})";
    NoiseJobOptions o{dir.file("bad.json"), dir.file("n.ktx2"), dir.file("slices")};
    EXPECT_EQ(test::error_message_of([&] { run_noise_job(o, {}); }),
              dir.file("bad.json") + ": /channels/0: must be an object (got 1)");
    EXPECT_FALSE(std::filesystem::exists(o.out_path));
    EXPECT_FALSE(std::filesystem::exists(o.slices_dir));
}

TEST(NoiseJob, AnUnwritableSlicesFolderIsRefusedBeforeAnyWork) {
    test::TempDir dir("noise_job");
    std::ofstream(dir.file("n.json")) << k_small;
    std::ofstream(dir.file("slices")) << "a file, not a folder";
    NoiseJobOptions o{dir.file("n.json"), dir.file("n.ktx2"), dir.file("slices")};
    const std::string m = test::error_message_of([&] { run_noise_job(o, {}); });
    EXPECT_EQ(m.rfind("--slices " + dir.file("slices") + ": ", 0), 0u) << m;
    EXPECT_FALSE(std::filesystem::exists(o.out_path));
}

}  // namespace
}  // namespace brume
