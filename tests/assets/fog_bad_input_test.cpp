// Bad bake inputs: each refused with the exact error, naming the file, the grid or key and the
// reason.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "assets/fog_bake.h"
#include "assets/fog_recipe.h"
#include "assets/vdb_import.h"
#include "bake_fixtures.h"
#include "support/test_files.h"
#include "vdb_fixtures.h"

namespace brume {
namespace {

class BakeBadInput : public test::TempDirTest {
protected:
    std::string write_text(const std::string& name, const std::string& text) {
        const std::string p = path(name);
        std::ofstream(p, std::ios::binary) << text;
        return p;
    }
    std::string sphere_vdb() {
        const std::string p = path("sphere.vdb");
        test::VdbShapeSpec s;
        s.size = 10.0;
        s.name = "sphere";
        test::write_vdb_shape(p, s);
        return p;
    }
    std::string bake_error(const std::string& input, const std::string& grid = "",
                           std::optional<double> voxel = std::nullopt) {
        return test::error_message_of([&] {
            const assets::FogSource s = assets::open_fog_source(input, grid, voxel);
            assets::bake_fog_model(s.volume, s.voxel_size, nullptr, input);
        });
    }
};

TEST_F(BakeBadInput, NotAnOpenVdbFile) {
    const std::string p = write_text("junk.vdb", std::string(4096, 'x'));
    EXPECT_EQ(bake_error(p).rfind(p + ": not a readable OpenVDB file (", 0), 0u) << bake_error(p);
}

TEST_F(BakeBadInput, TruncatedOpenVdbFile) {
    const std::string full = sphere_vdb();
    std::ifstream in(full, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string bytes = ss.str();
    // 48 cuts spread over the file, through its header, metadata and grid data: each one
    // refused (OpenVDB itself reads past the end silently; the reader checks the stream).
    for (std::size_t k = 0; k < 48; ++k) {
        const std::size_t n = bytes.size() * k / 48;
        const std::string p = write_text("cut.vdb", bytes.substr(0, n));
        const std::string e = bake_error(p);
        EXPECT_EQ(e.rfind(p + ": not a readable OpenVDB file (", 0), 0u) << n << ": " << e;
    }
}

TEST_F(BakeBadInput, MissingFile) {
    const std::string p = path("none.vdb");
    EXPECT_EQ(bake_error(p), p + ": no such file");
}

TEST_F(BakeBadInput, GridNameThatDoesNotExist) {
    const std::string p = sphere_vdb();
    EXPECT_EQ(bake_error(p, "density"),
              p + ": --grid: no grid named 'density' (grids there: 'sphere' (float, level set))");
}

TEST_F(BakeBadInput, GridOfTheWrongType) {
    const std::string p = path("v.vdb");
    test::write_vdb_vec3_grid(p, "velocity");
    EXPECT_EQ(bake_error(p, "velocity"),
              p + ": grid 'velocity': is a vec3s grid; a fog model needs a float grid (a density "
                  "fog volume or a level set)");
    EXPECT_EQ(bake_error(p),
              p + ": no float grid to bake (grids there: 'velocity' (vec3s, unknown class))");
}

TEST_F(BakeBadInput, DefaultGridIsTheFirstFloatGrid) {
    const std::string p = path("two.vdb");
    test::write_vdb_two_grids(p);
    const assets::FineVolume v = assets::open_vdb(p, "");
    EXPECT_NE(v.description.find("grid 'density' (the first float grid"), std::string::npos)
        << v.description;
}

TEST_F(BakeBadInput, EmptyGrid) {
    const std::string p = path("empty.vdb");
    test::write_vdb_empty_grid(p, "nothing");
    EXPECT_EQ(bake_error(p), p + ": grid 'nothing': is empty (no active voxels)");
}

TEST_F(BakeBadInput, TransformsItCannotHonour) {
    const std::string a = path("stretched.vdb"), b = path("rotated.vdb");
    test::write_vdb_nonuniform(a);
    test::write_vdb_rotated(b);
    EXPECT_EQ(bake_error(a), a + ": grid 'stretched': its voxel size (1, 2, 1) is not uniform; "
                                 "resample it to cubic voxels first");
    EXPECT_EQ(bake_error(b),
              b + ": grid 'rotated': its transform rotates, mirrors or shears the grid; "
                  "only a uniform scale and a translation are supported");
}

// A 20 m sphere at 0.01 m voxels would be 2000+ lattice points along each axis.
TEST_F(BakeBadInput, ModelLargerThanTheLimit) {
    const std::string p = sphere_vdb();
    EXPECT_EQ(bake_error(p, "", 0.01),
              p + ": the model at 0.01 m voxels needs 2503 lattice points along x, above the "
                  "limit of 1024: use a larger voxel size");
    EXPECT_EQ(bake_error(p, "", 0.05),
              p + ": the model at 0.05 m voxels is a lattice of 511 x 511 x 511 points "
                  "(133432831), above the limit of 8388608: use a larger voxel size");
}

TEST_F(BakeBadInput, UnknownInputType) {
    const std::string p = write_text("model.obj", "v 0 0 0\n");
    EXPECT_EQ(bake_error(p), p + ": unknown input type \".obj\" (expected an OpenVDB file, .vdb, "
                                 "or a recipe, .json)");
}

std::string recipe_error(const std::string& text) {
    return test::error_message_of([&] { assets::parse_recipe(text, "r.json"); });
}

TEST(RecipeBadInput, AHugeUnknownKeyIsNamedByItsFirstCharacters) {
    // A key of a million characters: named by its first 64 and "...", in the pointer and in
    // the reason alike, so the message stays readable (under 300 characters).
    const std::string key(1000000, 'k');
    const std::string message = recipe_error(R"({"version": 1, ")" + key + R"(": 1})");
    EXPECT_LT(message.size(), 300u) << message.substr(0, 300);
    EXPECT_EQ(message, "r.json: /" + key.substr(0, 64) + "...: unknown key \"" + key.substr(0, 64) +
                           "...\"; expected one of: " +
                           message.substr(message.find("expected one of: ") + 17));
}

TEST(RecipeBadInput, EachErrorNamesTheKeyAndTheReason) {
    const std::string sphere = R"({"type": "sphere", "center": [0, 0, 0], "radius": 4})";
    EXPECT_EQ(recipe_error(R"({"version": 1, "shapes": [{"type": "sphere", "center": [0, 0, 0],
                               "radiuss": 4}]})"),
              "r.json: /shapes/0/radiuss: unknown key \"radiuss\" (did you mean \"radius\"?)");
    EXPECT_EQ(recipe_error(R"({"version": 1, "shapes": [{"type": "sphere", "center": [0, 0, 0],
                               "radius": -1}]})"),
              "r.json: /shapes/0/radius: must be in (0, 100000] (got -1)");
    EXPECT_EQ(recipe_error(R"({"version": 1, "shapes": [{"type": "cone"}]})"),
              "r.json: /shapes/0/type: unknown shape \"cone\"; expected one of: sphere, box, "
              "torus, capsule");
    EXPECT_EQ(recipe_error(R"({"version": 2, "shapes": [)" + sphere + "]}"),
              "r.json: /version: must be 1, the recipe format this build reads (got 2)");
    EXPECT_EQ(recipe_error(R"({"version": 1, "colour": 3, "shapes": [)" + sphere + "]}"),
              "r.json: /colour: unknown key \"colour\"; expected one of: version, voxel_size, "
              "sample_spacing, density, falloff, edge_noise, shapes");
    EXPECT_EQ(recipe_error(R"({"version": 1, "shapes": []})"),
              "r.json: /shapes: must be an array of 1 to 64 shapes (got 0 shapes)");
    EXPECT_EQ(recipe_error(R"({"version": 1, "edge_noise": {"amplitude": 1, "wavelength": 0},
                               "shapes": [)" +
                           sphere + "]}"),
              "r.json: /edge_noise/wavelength: must be in (0, 100000] (got 0)");
    EXPECT_EQ(recipe_error(R"({"version": 1, "shapes": [{"type": "box", "center": [0, 0, 0],
                               "half_size": [1, 2, 3], "rounding": 1.5}]})"),
              "r.json: /shapes/0/rounding: must be in [0, 1] (got 1.5)");
    EXPECT_EQ(recipe_error(R"({"version": 1, "shapes": [{"type": "sphere", "center": [0, 0],
                               "radius": 1}]})"),
              "r.json: /shapes/0/center: must be an array of 3 numbers (got an array)");
    EXPECT_EQ(recipe_error(R"({"version": 1, "shapes": [{"type": "sphere", "op": "subtract",
                               "center": [0, 0, 0], "radius": 1}]})"),
              "r.json: /shapes/0/op: the first shape must be a union: there is nothing to "
              "subtract from");
    EXPECT_EQ(recipe_error("{\"version\": 1,").rfind("r.json: not valid JSON at byte 15: ", 0), 0u)
        << recipe_error("{\"version\": 1,");
    EXPECT_EQ(recipe_error(R"({"shapes": [)" + sphere + "]}"), "r.json: /version: is required");
    EXPECT_EQ(recipe_error(R"({"version": 1, "version": 1, "shapes": [)" + sphere + "]}"),
              "r.json: duplicate key \"version\" (each key once per object)");
    EXPECT_EQ(recipe_error(std::string(100000, '[') + std::string(100000, ']')),
              "r.json: nested deeper than 16 levels: not a recipe");
}

TEST(RecipeBadInput, TooManySamples) {
    const std::string text = R"({"version": 1, "sample_spacing": 0.01, "shapes": [
        {"type": "sphere", "center": [0, 0, 0], "radius": 10}]})";
    const assets::Recipe r = assets::parse_recipe(text, "r.json");
    const std::string e = test::error_message_of([&] { assets::recipe_volume(r, 1.0); });
    EXPECT_EQ(e.rfind("r.json: /sample_spacing: the recipe at 0.01 m samples needs ", 0), 0u) << e;
    EXPECT_NE(e.find("above the limit of 134217728"), std::string::npos) << e;
}

}  // namespace
}  // namespace brume
