#include "scene/terrain.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <png.h>

#include "brume/error.h"
#include "support/test_files.h"

namespace brume::scene {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

namespace fs = std::filesystem;

// The message of the brume::Error that f throws (a test failure if none is thrown).
std::string error_of(const std::function<void()>& f) {
    return test::error_message_of(f);
}

// A fresh folder under the system temp dir, removed when the test ends.
struct TempDir : test::TempDir {
    TempDir() : test::TempDir("brume_terrain_test") {}
};

TerrainDesc small_desc() {
    TerrainDesc d;
    d.seed = 3;
    d.resolution = 65;
    d.octaves = 5;
    d.feature_size_m = 40.0f;
    d.metres_per_texel = 1.5f;
    d.height_min_m = -3.0f;
    d.height_max_m = 17.0f;
    return d;
}

TerrainDesc heightmap_desc(const std::string& file, float lo, float hi, float step = 1.0f) {
    TerrainDesc d;
    d.heightmap = file;
    d.height_min_m = lo;
    d.height_max_m = hi;
    d.metres_per_texel = step;
    return d;
}

// Writes a PNG with libpng's simplified API: an independent writer, so the reader is not
// only tested against our own writer's byte order.
void write_png_simplified(const std::string& path, std::uint32_t w, std::uint32_t h,
                          std::uint32_t format, const void* pixels) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = w;
    image.height = h;
    image.format = format;
    ASSERT_NE(png_image_write_to_file(&image, path.c_str(), 0, pixels, 0, nullptr), 0)
        << image.message;
}

// ---- Procedural --------------------------------------------------------------------

TEST(Terrain, ProceduralIsDeterministicAndSeedDependent) {
    const Heightfield a = build_heightfield(small_desc(), "", "scene.json");
    const Heightfield b = build_heightfield(small_desc(), "", "scene.json");
    EXPECT_EQ(a.heights_m, b.heights_m);
    EXPECT_EQ(a.max_slope, b.max_slope);

    TerrainDesc other = small_desc();
    other.seed = 4;
    const Heightfield c = build_heightfield(other, "", "scene.json");
    std::size_t differing = 0;
    for (std::size_t k = 0; k < a.heights_m.size(); ++k) {
        differing += std::fabs(a.heights_m[k] - c.heights_m[k]) > 1e-3f;
    }
    EXPECT_GT(differing, a.heights_m.size() * 9 / 10);
}

TEST(Terrain, ProceduralSpansTheRequestedRange) {
    const TerrainDesc d = small_desc();
    const Heightfield hf = build_heightfield(d, "", "scene.json");
    ASSERT_EQ(hf.width, 65u);
    ASSERT_EQ(hf.height, 65u);
    ASSERT_EQ(hf.heights_m.size(), 65u * 65u);
    EXPECT_FLOAT_EQ(hf.min_height_m, d.height_min_m);
    EXPECT_FLOAT_EQ(hf.max_height_m, d.height_max_m);
    for (float h : hf.heights_m) {
        ASSERT_TRUE(std::isfinite(h));
        ASSERT_GE(h, d.height_min_m);
        ASSERT_LE(h, d.height_max_m);
    }
}

TEST(Terrain, GridIsCentredOnTheOrigin) {
    const Heightfield hf = build_heightfield(small_desc(), "", "scene.json");
    EXPECT_FLOAT_EQ(hf.metres_per_texel, 1.5f);
    EXPECT_FLOAT_EQ(hf.origin_xz.x, -48.0f);  // (65 - 1) / 2 texels of 1.5 m
    EXPECT_FLOAT_EQ(hf.origin_xz.y, -48.0f);
    EXPECT_FLOAT_EQ(sample_height_bilinear(hf, {0.0f, 0.0f}), hf.heights_m[32 * 65 + 32]);
}

TEST(Terrain, ProceduralHasAValleyAlongZ) {
    TerrainDesc d = small_desc();
    d.resolution = 257;
    d.metres_per_texel = 2.0f;
    d.feature_size_m = 120.0f;
    const Heightfield hf = build_heightfield(d, "", "scene.json");
    double centre = 0.0, flanks = 0.0;
    int n_centre = 0, n_flanks = 0;
    for (std::uint32_t j = 0; j < hf.height; ++j) {
        for (std::uint32_t i = 0; i < hf.width; ++i) {
            const double u = std::fabs(i / (hf.width - 1.0) * 2.0 - 1.0);  // 0 mid, 1 edge
            const float h = hf.heights_m[j * hf.width + i];
            if (u < 0.1) centre += h, ++n_centre;
            if (u > 0.7) flanks += h, ++n_flanks;
        }
    }
    EXPECT_LT(centre / n_centre + 0.3 * (d.height_max_m - d.height_min_m), flanks / n_flanks);
}

TEST(Terrain, MaxSlopeBoundsFiniteDifferences) {
    const Heightfield hf = build_heightfield(small_desc(), "", "scene.json");
    ASSERT_GT(hf.max_slope, 0.0f);
    std::mt19937 rng(12345);
    const float extent = (hf.width - 1) * hf.metres_per_texel;
    // Points across the grid and past its edges (the clamped extension), steps from a
    // twentieth of a texel to two texels, in every direction.
    std::uniform_real_distribution<float> pos(hf.origin_xz.x - 5.0f,
                                              hf.origin_xz.x + extent + 5.0f);
    std::uniform_real_distribution<float> angle(0.0f, 6.2831853f);
    std::uniform_real_distribution<float> step(0.05f * hf.metres_per_texel,
                                               2.0f * hf.metres_per_texel);
    float worst = 0.0f;
    for (int n = 0; n < 200000; ++n) {
        const glm::vec2 p(pos(rng), pos(rng));
        const float a = angle(rng), s = step(rng);
        const glm::vec2 q = p + s * glm::vec2(std::cos(a), std::sin(a));
        const float slope =
            std::fabs(sample_height_bilinear(hf, q) - sample_height_bilinear(hf, p)) /
            glm::length(q - p);
        worst = std::max(worst, slope);
        ASSERT_LE(slope, hf.max_slope * 1.0001f + 1e-4f) << "at " << p.x << ", " << p.y;
    }
    // And it is not loose: the steepest cell edge is within sqrt(2) of it.
    float steepest_edge = 0.0f;
    for (std::uint32_t j = 0; j < hf.height; ++j) {
        for (std::uint32_t i = 0; i + 1 < hf.width; ++i) {
            steepest_edge = std::max(steepest_edge, std::fabs(hf.heights_m[j * hf.width + i + 1] -
                                                              hf.heights_m[j * hf.width + i]));
        }
    }
    EXPECT_GE(steepest_edge / hf.metres_per_texel * std::sqrt(2.0f) * 1.0001f, hf.max_slope);
    EXPECT_GT(worst, 0.5f * hf.max_slope);
}

TEST(Terrain, MaxSlopeOfAKnownSurface) {
    // h = 2x + 1z on a 3x3 grid of 0.5 m texels: |gradient| = sqrt(4 + 1) everywhere.
    TempDir dir;
    Heightfield plane;
    plane.width = plane.height = 3;
    plane.metres_per_texel = 0.5f;
    for (int j = 0; j < 3; ++j) {
        for (int i = 0; i < 3; ++i) plane.heights_m.push_back(2.0f * 0.5f * i + 0.5f * j);
    }
    plane.min_height_m = 0.0f;
    plane.max_height_m = 3.0f;
    write_heightmap_png(dir.file("plane.png"), plane);
    const Heightfield hf =
        build_heightfield(heightmap_desc("plane.png", 0.0f, 3.0f, 0.5f), dir.str(), "s.json");
    EXPECT_NEAR(hf.max_slope, std::sqrt(5.0f), 1e-3f);
}

// ---- Sampling ----------------------------------------------------------------------

TEST(Terrain, BilinearSampling) {
    Heightfield hf;
    hf.width = 2;
    hf.height = 2;
    hf.metres_per_texel = 2.0f;
    hf.origin_xz = {-1.0f, -1.0f};
    hf.heights_m = {0.0f, 4.0f,    // z = -1: x = -1, x = +1
                    2.0f, 10.0f};  // z = +1
    EXPECT_FLOAT_EQ(sample_height_bilinear(hf, {-1.0f, -1.0f}), 0.0f);
    EXPECT_FLOAT_EQ(sample_height_bilinear(hf, {1.0f, -1.0f}), 4.0f);
    EXPECT_FLOAT_EQ(sample_height_bilinear(hf, {-1.0f, 1.0f}), 2.0f);
    EXPECT_FLOAT_EQ(sample_height_bilinear(hf, {1.0f, 1.0f}), 10.0f);
    EXPECT_FLOAT_EQ(sample_height_bilinear(hf, {0.0f, 0.0f}), 4.0f);
    EXPECT_FLOAT_EQ(sample_height_bilinear(hf, {0.0f, -1.0f}), 2.0f);
    // Clamped to the edge outside the grid.
    EXPECT_FLOAT_EQ(sample_height_bilinear(hf, {-50.0f, -50.0f}), 0.0f);
    EXPECT_FLOAT_EQ(sample_height_bilinear(hf, {50.0f, 0.0f}), 7.0f);
    EXPECT_FLOAT_EQ(sample_height_bilinear(hf, {NAN, -1.0f}), 0.0f);
    EXPECT_EQ(sample_height_bilinear(Heightfield{}, {0.0f, 0.0f}), 0.0f);
}

// ---- PNG heightmaps ----------------------------------------------------------------

TEST(Terrain, PngRoundTrip) {
    TempDir dir;
    const Heightfield original = build_heightfield(small_desc(), "", "scene.json");
    write_heightmap_png(dir.file("sub/dir/terrain.png"), original);  // creates folders
    const TerrainDesc d = heightmap_desc("sub/dir/terrain.png", original.min_height_m,
                                         original.max_height_m, original.metres_per_texel);
    const Heightfield loaded = build_heightfield(d, dir.str(), "scene.json");
    ASSERT_EQ(loaded.width, original.width);
    ASSERT_EQ(loaded.height, original.height);
    EXPECT_EQ(loaded.origin_xz, original.origin_xz);
    const float tolerance = (original.max_height_m - original.min_height_m) / 65535.0f;
    for (std::size_t k = 0; k < original.heights_m.size(); ++k) {
        ASSERT_NEAR(loaded.heights_m[k], original.heights_m[k], tolerance) << k;
    }
    EXPECT_NEAR(loaded.max_slope, original.max_slope, 0.01f * original.max_slope);
}

TEST(Terrain, PngRoundTripNonSquare) {
    TempDir dir;
    Heightfield hf;
    hf.width = 7;
    hf.height = 3;
    hf.metres_per_texel = 4.0f;
    for (std::uint32_t k = 0; k < 21; ++k) hf.heights_m.push_back(float(k % 5) * 2.5f - 1.0f);
    hf.min_height_m = -1.0f;
    hf.max_height_m = 9.0f;
    write_heightmap_png(dir.file("wide.png"), hf);
    const Heightfield loaded =
        build_heightfield(heightmap_desc("wide.png", -1.0f, 9.0f, 4.0f), dir.str(), "s.json");
    EXPECT_EQ(loaded.width, 7u);
    EXPECT_EQ(loaded.height, 3u);
    EXPECT_FLOAT_EQ(loaded.origin_xz.x, -12.0f);
    EXPECT_FLOAT_EQ(loaded.origin_xz.y, -4.0f);
    for (std::size_t k = 0; k < 21; ++k) EXPECT_NEAR(loaded.heights_m[k], hf.heights_m[k], 1e-3f);
    // Row 0 is the most negative z, column 0 the most negative x.
    EXPECT_FLOAT_EQ(sample_height_bilinear(loaded, {-12.0f, -4.0f}), loaded.heights_m[0]);
    EXPECT_FLOAT_EQ(sample_height_bilinear(loaded, {12.0f, 4.0f}), loaded.heights_m[20]);
}

TEST(Terrain, FlatHeightfieldWritesZeros) {
    TempDir dir;
    Heightfield hf;
    hf.width = hf.height = 2;
    hf.heights_m.assign(4, 5.0f);
    hf.min_height_m = hf.max_height_m = 5.0f;
    write_heightmap_png(dir.file("flat.png"), hf);
    const Heightfield loaded =
        build_heightfield(heightmap_desc("flat.png", 2.0f, 3.0f), dir.str(), "s.json");
    for (float h : loaded.heights_m) EXPECT_EQ(h, 2.0f);
    EXPECT_EQ(loaded.max_slope, 0.0f);
}

TEST(Terrain, ReadsSixteenBitPngFromAnotherWriter) {
    TempDir dir;
    const std::vector<std::uint16_t> samples = {0, 1, 256, 65535, 32768, 4660};  // 3 x 2
    write_png_simplified(dir.file("other.png"), 3, 2, PNG_FORMAT_LINEAR_Y, samples.data());
    const Heightfield hf =
        build_heightfield(heightmap_desc("other.png", 0.0f, 65535.0f), dir.str(), "s.json");
    ASSERT_EQ(hf.heights_m.size(), samples.size());
    for (std::size_t k = 0; k < samples.size(); ++k) {
        EXPECT_FLOAT_EQ(hf.heights_m[k], float(samples[k])) << k;
    }
}

TEST(Terrain, RefusesEightBitPng) {
    TempDir dir;
    const std::vector<std::uint8_t> samples(16, 100);
    write_png_simplified(dir.file("grey8.png"), 4, 4, PNG_FORMAT_GRAY, samples.data());
    const std::string message = error_of(
        [&] { build_heightfield(heightmap_desc("grey8.png", 0, 1), dir.str(), "scene.json"); });
    EXPECT_THAT(message, AllOf(StartsWith("scene.json: /geometry/terrain/heightmap: " +
                                          dir.file("grey8.png") + ": "),
                               HasSubstr("8-bit greyscale"), HasSubstr("must be 16-bit greyscale"),
                               HasSubstr("terracing")));
}

TEST(Terrain, RefusesColourPng) {
    TempDir dir;
    const std::vector<std::uint16_t> samples(4 * 4 * 3, 1000);
    write_png_simplified(dir.file("rgb16.png"), 4, 4, PNG_FORMAT_LINEAR_RGB, samples.data());
    EXPECT_THAT(error_of([&] {
                    build_heightfield(heightmap_desc("rgb16.png", 0, 1), dir.str(), "scene.json");
                }),
                AllOf(HasSubstr("rgb16.png"), HasSubstr("16-bit RGB PNG"),
                      HasSubstr("must be 16-bit greyscale")));
}

TEST(Terrain, RefusesOversizedPngBeforeReadingPixels) {
    TempDir dir;
    const std::uint32_t w = SceneLimits::max_terrain_resolution + 1;
    const std::vector<std::uint16_t> samples(std::size_t{w} * 2, 0);
    write_png_simplified(dir.file("huge.png"), w, 2, PNG_FORMAT_LINEAR_Y, samples.data());
    EXPECT_THAT(error_of([&] {
                    build_heightfield(heightmap_desc("huge.png", 0, 1), dir.str(), "scene.json");
                }),
                AllOf(HasSubstr("huge.png"), HasSubstr("is 8193 x 2 texels"),
                      HasSubstr("SceneLimits::max_terrain_resolution")));
}

TEST(Terrain, RefusesTinyPng) {
    TempDir dir;
    const std::vector<std::uint16_t> samples(5, 0);
    write_png_simplified(dir.file("line.png"), 5, 1, PNG_FORMAT_LINEAR_Y, samples.data());
    EXPECT_THAT(error_of([&] {
                    build_heightfield(heightmap_desc("line.png", 0, 1), dir.str(), "scene.json");
                }),
                HasSubstr("is 5 x 1 texels"));
}

TEST(Terrain, RefusesFilesThatAreNotPng) {
    TempDir dir;
    std::ofstream(dir.file("fake.png")) << "this is not a PNG";
    EXPECT_THAT(error_of([&] {
                    build_heightfield(heightmap_desc("fake.png", 0, 1), dir.str(), "scene.json");
                }),
                AllOf(HasSubstr("fake.png"), HasSubstr("cannot read PNG heightmap")));
}

TEST(Terrain, MissingHeightmapSaysSo) {
    TempDir dir;
    EXPECT_THAT(error_of([&] {
                    build_heightfield(heightmap_desc("gone.png", 0, 1), dir.str(), "scene.json");
                }),
                AllOf(StartsWith("scene.json: /geometry/terrain/heightmap: "),
                      HasSubstr("gone.png"), HasSubstr("cannot open heightmap")));
}

TEST(Terrain, RefusesBadDescriptions) {
    TerrainDesc d = small_desc();
    d.resolution = 1;
    EXPECT_THAT(error_of([&] { build_heightfield(d, "", "scene.json"); }),
                StartsWith("scene.json: /geometry/terrain/resolution: "));
    d = small_desc();
    d.height_max_m = d.height_min_m;
    EXPECT_THAT(error_of([&] { build_heightfield(d, "", "scene.json"); }),
                HasSubstr("/geometry/terrain/height_max: "));
    d = small_desc();
    d.metres_per_texel = NAN;
    EXPECT_THAT(error_of([&] { build_heightfield(d, "", "scene.json"); }),
                HasSubstr("/geometry/terrain/metres_per_texel: "));
    d = small_desc();
    d.octaves = 0;
    EXPECT_THAT(error_of([&] { build_heightfield(d, "", ""); }),
                StartsWith("/geometry/terrain/octaves: "));
}

TEST(Terrain, WriterRefusesInconsistentHeightfields) {
    TempDir dir;
    Heightfield hf;
    hf.width = 3;
    hf.height = 3;
    hf.heights_m.assign(4, 0.0f);
    EXPECT_THAT(error_of([&] { write_heightmap_png(dir.file("bad.png"), hf); }),
                AllOf(StartsWith(dir.file("bad.png") + ": "), HasSubstr("4 heights for 3 x 3")));
}

TEST(Terrain, ResolvesPathsAgainstTheSceneFolder) {
    EXPECT_EQ(resolve_scene_path("scenes/valley", "maps/h.png"), "scenes/valley/maps/h.png");
    EXPECT_EQ(resolve_scene_path("scenes/valley", "../h.png"), "scenes/h.png");
    EXPECT_EQ(resolve_scene_path("scenes", "/abs/h.png"), "/abs/h.png");
    EXPECT_EQ(resolve_scene_path("", "h.png"), "h.png");
}

}  // namespace
}  // namespace brume::scene
