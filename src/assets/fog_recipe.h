// Procedural fog model recipes (JSON; format in docs/fog_model_format.md, "Recipes"): signed
// distance shapes (sphere, box, torus, capsule) combined in order by smooth union and
// smooth subtraction, the surface shaped by fractal value noise, and density from the
// distance with a falloff. Tests and the demo bake them, so they need no binary assets.
//
// Errors name the file, the JSON pointer of the key and the reason: unknown keys (with "did
// you mean"), missing keys, wrong types, values out of range, a recipe over its sample limit.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "assets/fine_volume.h"

namespace brume::assets {

struct RecipeLimits {
    static constexpr std::size_t max_shapes = 64;
    static constexpr double max_coordinate = 1e5;  // metres, any position or size
    // Fine samples the recipe is evaluated at (2^27, about 512^3).
    static constexpr std::uint64_t max_samples = 1ull << 27;
    static constexpr std::uint32_t max_octaves = 8;
};

struct RecipeShape {
    enum class Type { sphere, box, torus, capsule };
    enum class Op { add, subtract };
    Type type = Type::sphere;
    Op op = Op::add;
    double blend = 0.0;  // smoothing width of the union / subtraction, metres
    glm::dvec3 center{0.0};
    double radius = 0.0;        // sphere, capsule; torus: the tube's
    glm::dvec3 half_size{0.0};  // box
    double rounding = 0.0;      // box
    double major_radius = 0.0;  // torus, around `axis`
    int axis = 1;               // torus: 0 x, 1 y, 2 z
    glm::dvec3 a{0.0}, b{0.0};  // capsule
};

struct Recipe {
    std::string source;                    // file name, for messages
    std::optional<double> voxel_size;      // the model's, when the bake is not told
    std::optional<double> sample_spacing;  // default: a quarter of the model's voxel
    double density = 1.0;
    double falloff = 0.0;  // metres: density ramps from 0 at the surface to full this deep
    double noise_amplitude = 0.0, noise_wavelength = 1.0;
    std::uint32_t noise_octaves = 1, noise_seed = 0;
    std::vector<RecipeShape> shapes;
};

Recipe parse_recipe(const std::string& text, const std::string& source);
Recipe load_recipe(const std::string& path);

// The recipe's signed distance (metres, negative inside) and density at a point.
double recipe_distance(const Recipe& recipe, glm::dvec3 p);
double recipe_density(const Recipe& recipe, glm::dvec3 p);

// The recipe sampled at `spacing` (its own, or a quarter of `voxel_size`) as boxes.
FineVolume recipe_volume(const Recipe& recipe, double voxel_size);

}  // namespace brume::assets
