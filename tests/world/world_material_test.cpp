// The material layer's id (shared/world_volume.h): a noise type and a danger class in one
// alpha, the composite's rule for a texel's danger class (the highest among the instances
// that give it density, else the nearest instance's), and the barrier's classification of a
// world volume sample. Exact: all of it is integer bookkeeping on top of 8-bit levels.
#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include "shared/world_volume.h"

namespace brume {
namespace {

constexpr std::uint32_t N = shd::WORLD_NOISE_TYPES;
constexpr std::uint32_t ids = shd::WORLD_MATERIAL_IDS;

// What the rgba8 staging volume and an exact BC3 alpha level hold for an id.
float alpha8(std::uint32_t id) {
    return std::round(shd::world_material_to_unorm(id) * 255.0f) / 255.0f;
}

shd::GpuWorldInstance instance(std::uint32_t noise, std::uint32_t danger) {
    shd::GpuWorldInstance g{};
    g.world_to_model = glm::mat4(1.0f);
    g.albedo_scale = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
    g.material = glm::vec4(0.05f, float(noise), float(danger), 0.0f);
    return g;
}

// The id of a texel: instances added as (model distance, density, noise, danger).
struct Contribution {
    float distance, density;
    std::uint32_t noise, danger;
};
std::uint32_t texel_id(std::initializer_list<Contribution> contributions) {
    shd::WorldTexelAccum a = shd::world_accum_begin(16.0f);
    for (const Contribution& c : contributions)
        shd::world_accum_add(a, c.distance, c.density, instance(c.noise, c.danger));
    glm::vec3 field;
    glm::vec4 material;
    shd::world_accum_encode(a, 16.0f, 4.0f, field, material);
    // As the rgba8 staging volume holds it.
    return shd::world_material_from_unorm(std::round(material.w * 255.0f) / 255.0f);
}

TEST(WorldMaterial, EveryIdSurvivesTheEightBitLayerAndSplitsIntoNoiseAndDanger) {
    for (std::uint32_t danger = 0; danger < shd::WORLD_DANGER_CLASSES; ++danger)
        for (std::uint32_t noise = 0; noise < N; ++noise) {
            const std::uint32_t id = shd::world_material_id(noise, danger);
            EXPECT_LT(id, ids);
            EXPECT_EQ(shd::world_material_noise(id), noise);
            EXPECT_EQ(shd::world_material_danger(id), danger);
            // Threshold: exact. 8-bit rounding moves an id by at most 0.5 / 255 x 11 = 0.022
            // of an id, far from the half id where rounding would change it.
            EXPECT_EQ(shd::world_material_from_unorm(alpha8(id)), id);
            const shd::WorldFogSample s = shd::world_decode(
                glm::vec4(0.5f, 0.25f, 0.5f, 0.0f), glm::vec4(0.5f, 0.5f, 0.5f, alpha8(id)), 16.0f);
            EXPECT_EQ(s.noise_type, noise);
            EXPECT_EQ(s.danger, danger);
        }
    // Out of range alphas clamp to the ends, never to an id beyond them.
    EXPECT_EQ(shd::world_material_from_unorm(-0.1f), 0u);
    EXPECT_EQ(shd::world_material_from_unorm(1.1f), ids - 1);
    EXPECT_EQ(shd::world_no_fog(3.0f).danger, shd::WORLD_DANGER_NONE);
}

TEST(WorldMaterial, FilteringBetweenNoDangerAndDeadlyPassesThroughDangerous) {
    // A blend of the two ends of the danger range, for every pair of noise types: the decoded
    // class never goes down as the weight moves towards the deadly fog, and every class is
    // met on the way (the danger class is the id's high part).
    for (std::uint32_t na = 0; na < N; ++na)
        for (std::uint32_t nb = 0; nb < N; ++nb) {
            const float a = alpha8(shd::world_material_id(na, shd::WORLD_DANGER_NONE));
            const float b = alpha8(shd::world_material_id(nb, shd::WORLD_DANGER_DEADLY));
            std::uint32_t last = 0, seen = 0;
            for (int i = 0; i <= 256; ++i) {
                const float t = float(i) / 256.0f;
                const std::uint32_t danger =
                    shd::world_material_danger(shd::world_material_from_unorm(a + (b - a) * t));
                EXPECT_GE(danger, last) << na << " " << nb << " " << t;
                last = danger;
                seen |= 1u << danger;
            }
            EXPECT_EQ(seen, 7u) << na << " " << nb;
        }
}

TEST(WorldMaterial, ATexelsDangerIsTheHighestClassThatGivesItDensity) {
    using shd::WORLD_DANGER_DANGEROUS;
    using shd::WORLD_DANGER_DEADLY;
    using shd::WORLD_DANGER_NONE;
    const auto danger = [](std::uint32_t id) { return shd::world_material_danger(id); };
    const auto noise = [](std::uint32_t id) { return shd::world_material_noise(id); };
    // A faint deadly fog inside a dense harmless one: deadly, with the dense fog's noise.
    std::uint32_t id =
        texel_id({{-8.0f, 0.9f, 1, WORLD_DANGER_NONE}, {-1.0f, 0.01f, 3, WORLD_DANGER_DEADLY}});
    EXPECT_EQ(danger(id), WORLD_DANGER_DEADLY);
    EXPECT_EQ(noise(id), 1u);
    // The order of the instances does not matter.
    id = texel_id({{-1.0f, 0.01f, 3, WORLD_DANGER_DEADLY}, {-8.0f, 0.9f, 1, WORLD_DANGER_NONE}});
    EXPECT_EQ(danger(id), WORLD_DANGER_DEADLY);
    EXPECT_EQ(noise(id), 1u);
    // Dangerous and deadly without density elsewhere: a nearer deadly fog that gives no
    // density does not make harmless fog deadly.
    id = texel_id({{-2.0f, 0.5f, 2, WORLD_DANGER_NONE}, {-6.0f, 0.0f, 0, WORLD_DANGER_DEADLY}});
    EXPECT_EQ(danger(id), WORLD_DANGER_NONE);
    EXPECT_EQ(noise(id), 2u);
    // Three classes with density: the highest.
    id = texel_id({{-2.0f, 0.5f, 2, WORLD_DANGER_DANGEROUS},
                   {-1.0f, 0.2f, 0, WORLD_DANGER_NONE},
                   {-3.0f, 0.1f, 1, WORLD_DANGER_DEADLY}});
    EXPECT_EQ(danger(id), WORLD_DANGER_DEADLY);
    EXPECT_EQ(noise(id), 2u);
    // No density anywhere: the nearest instance's class and noise, as its other material.
    id = texel_id({{5.0f, 0.0f, 3, WORLD_DANGER_DEADLY},
                   {2.0f, 0.0f, 1, WORLD_DANGER_DANGEROUS},
                   {9.0f, 0.0f, 0, WORLD_DANGER_NONE}});
    EXPECT_EQ(danger(id), WORLD_DANGER_DANGEROUS);
    EXPECT_EQ(noise(id), 1u);
    // No instance at all: no danger.
    EXPECT_EQ(texel_id({}), 0u);
}

TEST(WorldMaterial, TheBarrierClassifiesHarmfulAndDeadlyFog) {
    // x: the density of fog of class dangerous or deadly; y: of deadly fog. barrier_seed_class
    // takes max(x, y) for dangerous and y for deadly, so deadly fog is dangerous fog too.
    shd::WorldFogSample s = shd::world_no_fog(-1.0f);
    s.density = 0.75f;
    s.danger = shd::WORLD_DANGER_NONE;
    EXPECT_EQ(shd::world_barrier_classification(s), glm::vec2(0.0f, 0.0f));
    s.danger = shd::WORLD_DANGER_DANGEROUS;
    EXPECT_EQ(shd::world_barrier_classification(s), glm::vec2(0.75f, 0.0f));
    s.danger = shd::WORLD_DANGER_DEADLY;
    EXPECT_EQ(shd::world_barrier_classification(s), glm::vec2(0.75f, 0.75f));
    // No fog: nothing, whatever the class.
    s.density = 0.0f;
    EXPECT_EQ(shd::world_barrier_classification(s), glm::vec2(0.0f, 0.0f));
}

}  // namespace
}  // namespace brume
