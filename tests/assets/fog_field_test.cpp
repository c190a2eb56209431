// The fog model field (decoded tiles, filtered trilinearly) along rays through a baked sphere
// of constant density, against the analytic optical depth: chord length x density.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "bake_fixtures.h"
#include "voxel/fog_model_field.h"

namespace brume {
namespace {

// R = 20 m, density 0.5, sampled every f = 0.5 m and baked at h = 2 m voxels. Along a chord the
// field differs from the ideal sphere in two ways: the recipe's sampling puts each crossing
// within f / 2 of the surface (f rho for both ends, worst case), and the down-sampling and
// the trilinear filter blur the edge symmetrically (mass is kept), which along a chord of a
// surface with curvature 1 / R leaves at most about h^2 / R per crossing. BC4 adds up to half
// a step of 1/255 of the density scale along the whole chord. Tolerance:
//   rho (f + 2 h^2 / R) + rho L / 510.
TEST(FogModelField, OpticalDepthThroughABakedSphereMatchesTheChord) {
    const double R = 20.0, rho = 0.5, f = 0.5, h = 2.0;
    const assets::BakeResult b = test::bake_recipe_text(test::sphere_recipe(R, rho, f), h);
    voxel::FogModelFile file =
        voxel::FogModelFile::from_bytes("sphere.brumefog", assets::fog_model_bytes(b.model));
    const voxel::FogModelField field(file);
    const glm::dvec3 dirs[] = {
        glm::normalize(glm::dvec3(1, 0, 0)), glm::normalize(glm::dvec3(1, 1, 0)),
        glm::normalize(glm::dvec3(1, 2, 3)), glm::normalize(glm::dvec3(-0.3, 0.9, -0.4))};
    double worst = 0.0;
    for (const glm::dvec3& d : dirs) {
        // A unit vector perpendicular to d, to offset the ray by the impact parameter.
        const glm::dvec3 side = glm::normalize(
            glm::cross(d, std::fabs(d.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0)));
        for (double frac : {0.0, 0.25, 0.5, 0.7}) {
            const double impact = frac * R;
            const glm::dvec3 origin = side * impact - d * (3.0 * R);
            const double tau = field.optical_depth(origin, d, 0.0, 6.0 * R);
            const double chord = 2.0 * std::sqrt(R * R - impact * impact);
            const double expected = rho * chord;
            const double tol = rho * (f + 2.0 * h * h / R) + expected / 510.0;
            worst = std::max(worst, std::fabs(tau - expected) / tol);
            EXPECT_NEAR(tau, expected, tol)
                << "direction " << d.x << ", " << d.y << ", " << d.z << ", impact " << impact;
        }
    }
    std::printf("largest |tau - rho L| / tolerance: %.3f\n", worst);
}

// The exact integration (Gauss-Legendre per lattice cell) against a fine midpoint sum of
// the same field: the field is a cubic along each piece, so the two agree to the midpoint
// rule's own error, O(step^2) of the field's second derivative: 1e-4 relative at 1/64 voxel.
TEST(FogModelField, OpticalDepthIsTheIntegralOfTheSampledField) {
    const assets::BakeResult b = test::bake_recipe_text(test::sphere_recipe(9.0, 1.0, 0.5), 2.0);
    voxel::FogModelFile file =
        voxel::FogModelFile::from_bytes("sphere.brumefog", assets::fog_model_bytes(b.model));
    const voxel::FogModelField field(file);
    const glm::dvec3 o(-30.0, 1.3, -0.7), d = glm::normalize(glm::dvec3(1.0, 0.1, 0.05));
    const double L = 60.0, step = 2.0 / 64.0;
    double sum = 0.0;
    for (double t = 0.5 * step; t < L; t += step) sum += field.sample(o + d * t).density * step;
    const double tau = field.optical_depth(o, d, 0.0, L);
    EXPECT_NEAR(tau, sum, 1e-4 * sum);
}

// Outside the lattice there is no fog, so an unbounded segment, or one reaching a million
// kilometres, has the optical depth of its part inside (the same pieces: equal to 1e-12
// relative), and takes as long; a segment that is not a number has none.
TEST(FogModelField, UnboundedSegmentsAreClippedToTheLattice) {
    const assets::BakeResult b = test::bake_recipe_text(test::sphere_recipe(9.0, 1.0, 0.5), 2.0);
    voxel::FogModelFile file =
        voxel::FogModelFile::from_bytes("sphere.brumefog", assets::fog_model_bytes(b.model));
    const voxel::FogModelField field(file);
    const glm::dvec3 o(-30.0, 1.3, -0.7), d = glm::normalize(glm::dvec3(1.0, 0.1, 0.05));
    const double inside = field.optical_depth(o, d, 0.0, 60.0);
    ASSERT_GT(inside, 0.0);
    EXPECT_NEAR(field.optical_depth(o, d, 0.0, INFINITY), inside, 1e-12 * inside);
    EXPECT_NEAR(field.optical_depth(o, d, -1e12, 1e12), inside, 1e-12 * inside);
    EXPECT_EQ(field.optical_depth(glm::dvec3(NAN), d, 0.0, 60.0), 0.0);
    EXPECT_EQ(field.optical_depth(o, glm::dvec3(NAN), 0.0, 60.0), 0.0);
}

// Uniform and empty tiles sample as their value; outside the lattice the density is 0 and
// the distance grows with the distance to the lattice's box; a position that is not a number
// holds no fog and allows no step.
TEST(FogModelField, OutsideTheLatticeIsEmptyAndFar) {
    const assets::BakeResult b = test::bake_recipe_text(test::sphere_recipe(9.0, 1.0, 0.5), 2.0);
    voxel::FogModelFile file =
        voxel::FogModelFile::from_bytes("sphere.brumefog", assets::fog_model_bytes(b.model));
    const voxel::FogModelField field(file);
    const glm::dvec3 far = b.model.header.origin - glm::dvec3(100.0, 0.0, 0.0);
    EXPECT_EQ(field.sample(far).density, 0.0f);
    EXPECT_GE(field.sample(far).distance, 100.0f - 1e-3f);
    EXPECT_GT(field.sample(glm::dvec3(0.0)).density, 0.9f);
    EXPECT_LT(field.sample(glm::dvec3(0.0)).distance, 0.0f);
    const voxel::FogSample nan = field.sample(glm::dvec3(std::nan(""), 0.0, 0.0));
    EXPECT_EQ(nan.density, 0.0f);
    EXPECT_EQ(nan.distance, 0.0f);
}

}  // namespace
}  // namespace brume
