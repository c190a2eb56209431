// `brume bake` and `brume inspect` as library calls: a recipe baked to a file, inspected
// with its source, and bad runs leaving nothing behind.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "app/bake_job.h"
#include "app/inspect_job.h"
#include "support/test_files.h"

namespace brume {
namespace {

class BakeJob : public test::TempDirTest {
protected:
    std::string recipe() {
        const std::string p = path("cloud.json");
        std::ofstream(p) << R"({"version": 1, "voxel_size": 2, "sample_spacing": 0.5,
            "falloff": 1.5, "edge_noise": {"amplitude": 1, "wavelength": 5, "seed": 2},
            "shapes": [{"type": "torus", "center": [0, 0, 0], "major_radius": 14,
                        "minor_radius": 5, "axis": "z"}]})";
        return p;
    }
};

// The inspected errors are measured at every lattice point, each read from one tile, so they
// are at most the bake's, which covers every texel of every compressed tile (shared planes
// included); the density's largest error is found by both (float rounding, 1e-6).
TEST_F(BakeJob, BakesAndInspectsARecipe) {
    BakeOptions o;
    o.input = recipe();
    o.out = path("out/cloud.brumefog");
    int reports = 0;
    o.progress = [&](const std::string&, double) { ++reports; };
    const BakeReport r = run_bake(o);
    EXPECT_GT(reports, 0);
    EXPECT_TRUE(std::filesystem::exists(o.out));
    EXPECT_EQ(r.header.voxel_size, 2.0);  // the recipe's
    EXPECT_NE(r.source.find("recipe of 1 shapes"), std::string::npos) << r.source;
    const std::string summary = format_fog_model_summary(r.header);
    EXPECT_NE(summary.find("(conservative)"), std::string::npos) << summary;

    InspectOptions i;
    i.model = o.out;
    i.out_dir = path("slices");
    i.source = o.input;
    const InspectReport ir = run_inspect(i);
    ASSERT_EQ(ir.files.size(), 2u);
    for (const auto& f : ir.files) EXPECT_TRUE(std::filesystem::exists(f)) << f;
    ASSERT_TRUE(ir.density_max_error && ir.distance_max_error);
    EXPECT_LE(*ir.density_max_error, r.header.stats.density_max_error + 1e-6);
    EXPECT_LE(*ir.distance_max_error, r.header.stats.distance_max_error + 1e-6);
    EXPECT_NEAR(*ir.density_max_error, r.header.stats.density_max_error, 1e-6);
    EXPECT_EQ(ir.summary.rfind(summary, 0), 0u);

    i.slice = 1000;
    EXPECT_EQ(test::error_message_of([&] { run_inspect(i); }),
              "--slice: 1000 is outside the model's lattice [0, 15]");
}

TEST_F(BakeJob, AFailedBakeWritesNothing) {
    const std::string bad = path("bad.json");
    std::ofstream(bad) << R"({"version": 1, "shapes": [{"type": "sphere", "radius": 3}]})";
    BakeOptions o;
    o.input = bad;
    o.out = path("bad.brumefog");
    EXPECT_EQ(test::error_message_of([&] { run_bake(o); }),
              bad + ": /shapes/0/center: is required");
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir_), {}), 1);
}

}  // namespace
}  // namespace brume
