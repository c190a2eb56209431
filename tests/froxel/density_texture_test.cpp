// Fog volumes with a 3D density texture: read from a greyscale PNG flipbook by the scene
// file (refused with file, key and reason when it is not one), rendered by the froxel
// volume against the reference, which samples the texture by the same definition and
// integrates its optical depth numerically.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "brume/host_scene.h"
#include "compare/image_compare.h"
#include "io/gpu_readback.h"
#include "io/image_io.h"
#include "reference/reference_renderer.h"
#include "scene/scene_file.h"
#include "froxel/fog_light.h"
#include "support/gpu_fixture.h"
#include "support/test_files.h"

namespace brume {
namespace {

namespace fs = std::filesystem;

// A 16 x 16 x 8 texture of soft blobs, as a PNG of 16 x 128 (8 slices stacked).
void write_blobs_png(const fs::path& path, bool colour = false) {
    io::ImageRGBA8 img = io::ImageRGBA8::make(16, 16 * 8, {0, 0, 0, 255});
    for (std::uint32_t z = 0; z < 8; ++z)
        for (std::uint32_t y = 0; y < 16; ++y)
            for (std::uint32_t x = 0; x < 16; ++x) {
                const float v = 0.5f + 0.5f * std::sin(0.8f * float(x)) *
                                           std::cos(0.6f * float(y)) * std::cos(1.1f * float(z));
                const auto b = std::uint8_t(std::lround(255.0f * std::clamp(v, 0.0f, 1.0f)));
                std::uint8_t* p =
                    &img.pixels[(std::size_t(z) * 16 + y) * 16 * 4 + std::size_t(x) * 4];
                p[0] = p[1] = p[2] = b;
                if (colour && x == 3 && y == 5) p[1] = std::uint8_t(b ^ 0x40);
            }
    io::write_png(path.string(), img);
}

std::string scene_json(const std::string& png, std::uint32_t slices) {
    return R"({"brume_scene": 1,
      "camera": {"position": [0, 2, 10], "target": [0, 2, -10], "fov": 30, "exposure": 6},
      "sun": {"direction": [0.3, 0.8, 0.2], "illuminance": 0},
      "sky": {"luminance": [40, 50, 60], "ground_luminance": [10, 10, 10]},
      "geometry": {"terrain": null, "primitives": [
        {"shape": "box", "center": [0, 0, -30], "half_extents": [40, 40, 1], "radius": 0, "albedo": [0.2, 0.2, 0.2]}]},
      "media": {"volumes": [{"shape": "box", "center": [0, 2, -6], "half_extents": [3, 2, 3],
        "rotation_y": 20, "scattering": [0.5, 0.5, 0.5], "absorption": [0.1, 0.1, 0.1],
        "density_texture": {"file": ")" +
           png + R"(", "slices": )" + std::to_string(slices) +
           R"(, "scale": [1, 1, 1], "offset": [0.1, 0, 0]}}]},
      "quality": "high", "output": {"width": 128, "height": 72}})";
}

class DensityTextures : public test::GpuTest {};

// Lit by the ambient alone (the froxel path does not yet dim lights through fog volumes:
// under a sun this dense box would be 1.8x too bright, the volumetric shadow volume's
// job). The texture has 16 texels across a 6 m box, about one froxel column each here.
// Measured after 16 jittered frames: light added 1.061 of the reference's, PSNR 27.5 dB,
// mean relative error 9.0%; the brute-force march of the same media against the same
// reference gives 1.001, 27.0 dB and 6.0%: the texture's definition agrees, the
// reference's noise at 8 spp is much of the per-pixel error, and the froxels' averaging of
// the blobs' extinction over each froxel (the mean of exp above the exp of the mean) adds
// the 6% of light. Allowed: [1.0, 1.12], 25 dB, 12%.
TEST_F(DensityTextures, ABoxWithADensityTextureMatchesTheReference) {
    test::TempDir dir("density");
    write_blobs_png(dir.path() / "blobs.png");
    { std::ofstream(dir.path() / "scene.json") << scene_json("blobs.png", 8); }
    const Scene scene = scene::load_scene_file((dir.path() / "scene.json").string());
    ASSERT_TRUE(scene.media.volumes[0].density_texture.texture);
    EXPECT_EQ(scene.media.volumes[0].density_texture.texture->dims, glm::uvec3(16, 16, 8));
    HostScene host(ctx(), scene, scene.output.width, scene.output.height);
    for (std::uint32_t f = 0; f < 16; ++f)
        test::submit_and_wait([&](VkCommandBuffer cmd) { host.record_frame(cmd, f, nullptr); });
    const io::ImageRGBA32F gpu = test::read_radiance(host);
    reference::Options o;
    o.spp = 8;
    const reference::Result ref = reference::render(scene, o);
    compare::CompareOptions co;
    co.reference_stderr = &ref.standard_error;
    const compare::CompareResult c = compare::compare_images(gpu, ref.radiance, co);
    const double ratio = test::fog_light_ratio(ctx(), scene, gpu, ref.radiance);
    const std::string summary = compare::format_compare_summary(c);
    std::printf("density texture (reference %.1f s), light added %.3f:\n%s", ref.seconds, ratio,
                summary.c_str());
    EXPECT_GT(c.psnr_db, 25.0) << summary;
    EXPECT_LT(c.mean_rel_error, 0.12) << summary;
    EXPECT_GT(ratio, 1.0);
    EXPECT_LT(ratio, 1.12);
}

// Bad textures are refused with the file, the JSON pointer and the reason.
TEST(DensityTextureFiles, BadTexturesAreRefusedWithFileKeyAndReason) {
    test::TempDir dir("density-bad");
    write_blobs_png(dir.path() / "blobs.png");
    write_blobs_png(dir.path() / "colour.png", true);
    { std::ofstream(dir.path() / "text.png") << "not a png"; }
    struct Case {
        const char* png;
        std::uint32_t slices;
        const char* reason;
    };
    const Case cases[] = {
        {"colour.png", 8, "coloured"},  {"blobs.png", 7, "does not divide into 7 slices"},
        {"text.png", 8, "cannot read"}, {"missing.png", 8, "cannot read"},
        {"blobs.png", 1, "slices"},
    };
    for (const Case& k : cases) {
        const fs::path scene = dir.path() / "scene.json";
        { std::ofstream(scene) << scene_json(k.png, k.slices); }
        const std::string message =
            test::error_message_of([&] { (void)scene::load_scene_file(scene.string()); });
        EXPECT_NE(message.find("/media/volumes/0/density_texture"), std::string::npos) << message;
        EXPECT_NE(message.find(k.reason), std::string::npos) << k.png << ": " << message;
        EXPECT_NE(message.find("scene.json"), std::string::npos) << message;
    }
}

}  // namespace
}  // namespace brume
