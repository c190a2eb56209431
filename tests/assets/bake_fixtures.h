// Shared set-up of the bake tests: recipes baked in memory, and the exact distance from a
// point to a source's fog (the union of its boxes with density above zero).
#pragma once

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "assets/fog_bake.h"
#include "assets/fog_model_writer.h"
#include "assets/fog_recipe.h"

namespace brume::test {

inline assets::BakeResult bake_recipe_text(const std::string& text, double voxel_size) {
    const assets::Recipe recipe = assets::parse_recipe(text, "test.json");
    return assets::bake_fog_model(assets::recipe_volume(recipe, voxel_size), voxel_size, nullptr,
                                  "test.json");
}

// A sphere of constant density: the recipe the file and field tests bake.
inline std::string sphere_recipe(double radius, double density, double spacing) {
    return "{\"version\": 1, \"sample_spacing\": " + std::to_string(spacing) +
           ", \"density\": " + std::to_string(density) +
           ", \"shapes\": [{\"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": " +
           std::to_string(radius) + "}]}";
}

struct FogBoxes {
    std::vector<assets::FineBox> boxes;

    explicit FogBoxes(const assets::FineVolume& v) {
        v.visit(
            [&](const assets::FineBox* b, std::size_t n) { boxes.insert(boxes.end(), b, b + n); });
    }
    // Only the boxes `keep` accepts (those that can hold the fog's boundary): the nearest fog
    // to a point outside lies on the boundary.
    template <typename Keep>
    FogBoxes(const assets::FineVolume& v, Keep keep) {
        v.visit([&](const assets::FineBox* b, std::size_t n) {
            for (std::size_t i = 0; i < n; ++i)
                if (keep(b[i])) boxes.push_back(b[i]);
        });
    }
    // Distance from p to the nearest fog box (0 inside one).
    double distance(glm::dvec3 p) const {
        double best = std::numeric_limits<double>::infinity();
        for (const auto& b : boxes) {
            const glm::dvec3 d = glm::max(glm::max(b.lo - p, p - b.hi), 0.0);
            best = std::min(best, glm::dot(d, d));
        }
        return std::sqrt(best);
    }
};

}  // namespace brume::test
