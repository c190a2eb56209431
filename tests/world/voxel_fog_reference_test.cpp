// The reference renderer's voxel fog (reference/voxel_fog_world.h): a scene's fog instances,
// baked by the asset pipeline, built into the world volume on the CPU, against the GPU's
// world update (WorldAtlas, TileUpdatePass) of the same instances, and rendered.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "reference/media.h"
#include "reference/reference_renderer.h"
#include "reference/voxel_fog_world.h"
#include "support/test_files.h"
#include "world/world_gpu_rig.h"
#include "world/world_state.h"

namespace brume::reference {
namespace {

FogInstanceDesc instance(const std::string& model, glm::vec3 position, glm::quat rotation,
                         float scale, glm::vec3 albedo, float extinction) {
    FogInstanceDesc d;
    d.model = model;
    d.position = position;
    d.rotation = rotation;
    d.scale = scale;
    d.material.scattering_albedo = albedo;
    d.material.extinction_per_m = extinction;
    return d;
}

// An empty world lit by a constant sky only (no sun, no terrain), as the known-answer tests.
Scene empty_scene() {
    Scene s;
    s.source = "voxel_fog.json";
    s.geometry.terrain.enabled = false;
    s.sun.illuminance_lux = 0.0f;
    s.sky_luminance = glm::vec3(1000.0f);
    s.ground_luminance = glm::vec3(1000.0f);
    s.camera.fov_y_deg = 90.0f;
    s.output = {16, 12, 1};
    return s;
}

class VoxelFogReference : public test::GpuTest {};

TEST_F(VoxelFogReference, OpticalDepthAlongRaysIsTheGpuFields) {
    // Four instances of two models baked at the test world's 4 m voxels (a soft sphere and a
    // carved box: compressed, uniform and empty tiles), rotated, scaled, overlapping.
    test::TempDir dir;
    const WorldVolumeSettings settings = test::test_world_settings();
    assets::write_fog_model(dir.file("sphere.brumefog"),
                            test::bake_recipe_text(test::soft_sphere_recipe(30.0), 4.0).model);
    assets::write_fog_model(dir.file("box.brumefog"),
                            test::bake_recipe_text(test::carved_box_recipe(), 4.0).model);
    Scene scene = empty_scene();
    scene.media.fog_instances = {
        instance(dir.file("sphere.brumefog"), {-30, 0, 0}, glm::quat(1, 0, 0, 0), 1.0f,
                 {0.9f, 0.8f, 0.7f}, 0.05f),
        instance(
            dir.file("box.brumefog"), {20, 5, -10},
            glm::angleAxis(0.52f, glm::vec3(0, 1, 0)) * glm::angleAxis(0.26f, glm::vec3(1, 0, 0)),
            1.5f, {0.3f, 0.5f, 0.9f}, 0.02f),
        instance(dir.file("sphere.brumefog"), {40, -20, 30},
                 glm::angleAxis(1.1f, glm::normalize(glm::vec3(1, 1, 0))), 0.7f, {1, 1, 1}, 0.1f),
        instance(dir.file("box.brumefog"), {-60, 20, -40}, glm::angleAxis(0.8f, glm::vec3(0, 1, 0)),
                 0.5f, {0.95f, 0.9f, 0.95f}, 0.01f),
    };
    const glm::vec3 camera(0.0f, 0.0f, 0.0f);
    VoxelFogBuildOptions build;
    build.camera = camera;
    const VoxelFogWorld cpu = build_voxel_fog_world(scene, settings, build);
    ASSERT_GT(cpu.tile_writes, 0u);

    // The GPU: the same world's updates recorded frame by frame until every cell is written.
    test::WorldRig rig(ctx(), settings);
    FogWorld world(settings);
    world.spawn_all(scene.media.fog_instances);
    for (int f = 0; f < 200 && world.state().grid.dirty_cells() > 0; ++f) {
        rig.record(world.update(camera));
        world.state().cache.wait_idle();
    }
    ASSERT_EQ(world.state().grid.dirty_cells(), 0u);
    const auto ind = world.state().grid.indirection();
    const world::WorldVolumeField gpu(rig.atlas.constants(),
                                      std::vector<std::uint16_t>(ind.begin(), ind.end()),
                                      rig.read_layers());
    EXPECT_EQ(cpu.field->indirection().size(), ind.size());

    // The layers' largest difference over the cells' tiles (CPU packed atlas vs GPU atlas):
    // the two composites agree to float rounding and the encoders bit for bit, except a
    // rare BC5 block where lavapipe's division settles the search elsewhere
    // (tile_composite_gpu_test).
    const std::uint32_t T = shd::FOG_TILE_TEXELS;
    double d_density = 0.0, d_k = 0.0;
    std::size_t texels = 0, differing = 0;
    for (std::size_t c = 0; c < ind.size(); ++c) {
        const std::uint16_t g = ind[c], p = cpu.field->indirection()[c];
        ASSERT_EQ(g & world::indirection_empty_bit, p & world::indirection_empty_bit) << c;
        if (g & world::indirection_empty_bit) continue;
        const glm::uvec3 gt(gpu.constants().atlas_tiles), pt(cpu.field->constants().atlas_tiles);
        const glm::uvec3 go = shd::world_atlas_tile(g, gt) * T,
                         po = shd::world_atlas_tile(p, pt) * T;
        for (std::uint32_t z = 0; z < T; ++z)
            for (std::uint32_t y = 0; y < T; ++y)
                for (std::uint32_t x = 0; x < T; ++x) {
                    const std::size_t gi =
                        ((std::size_t(go.z + z) * gt.y * T) + go.y + y) * gt.x * T + go.x + x;
                    const std::size_t pi =
                        ((std::size_t(po.z + z) * pt.y * T) + po.y + y) * pt.x * T + po.x + x;
                    const glm::vec2 a = gpu.layers().density[gi],
                                    b = cpu.field->layers().density[pi];
                    d_density = std::max(d_density, double(std::abs(a.x - b.x)));
                    d_k = std::max(d_k, double(std::abs(a.y - b.y)));
                    differing += a != b ||
                                 gpu.layers().distance[gi] != cpu.field->layers().distance[pi] ||
                                 gpu.layers().material[gi] != cpu.field->layers().material[pi];
                    ++texels;
                }
    }
    std::printf("layers: %zu of %zu texels differ; largest density u %.4g, k u %.4g\n", differing,
                texels, d_density, d_k);

    // Optical depth along random rays through the world, fog, empty cells and outside. Bound:
    // the texels' largest differences carried to sigma_t = rho k along the ray (d sigma <=
    // d rho k + rho d k + d rho d k, d rho = d_density x WORLD_DENSITY_MAX, dk = k (exp(log
    // range x d_k) - 1)), integrated by a fine midpoint march over the CPU field, plus both
    // quadratures' error estimates. Zero when the layers are equal.
    const reference::VoxelFog fog = reference::VoxelFog::from_field(cpu.field, hg_phase({}));
    const double log_range = std::log(shd::WORLD_K_MAX / shd::WORLD_K_MIN);
    const double drho = d_density * shd::WORLD_DENSITY_MAX;
    const double dk_rel = std::exp(log_range * d_k) - 1.0;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    const glm::vec3 lo = settings.origin_m, size = glm::vec3(settings.cells) * settings.cell_size_m;
    double worst = 0.0, largest = 0.0, worst_ratio = 0.0;
    for (int i = 0; i < 96; ++i) {
        const glm::vec3 a = lo + (glm::vec3(u01(rng), u01(rng), u01(rng)) * 1.1f - 0.05f) * size;
        const glm::vec3 b = lo + (glm::vec3(u01(rng), u01(rng), u01(rng)) * 1.1f - 0.05f) * size;
        Ray ray;
        ray.o = glm::dvec3(a);
        ray.d = glm::normalize(glm::dvec3(b) - glm::dvec3(a));
        const double len = glm::length(glm::dvec3(b) - glm::dvec3(a));
        double gpu_error = 0.0, cpu_error = 0.0;
        const double tau_gpu = gpu.optical_depth(ray.o, ray.d, 0.0, len, &gpu_error);
        const Interval in = fog.clip(ray, 0.0, len);
        const double tau_ref = fog.optical_depth(ray, 0.0, len, 0);
        if (!in.empty()) cpu.field->optical_depth(ray.o, ray.d, in.t0, in.t1, &cpu_error);
        double bound = gpu_error + cpu_error + 1e-9;
        const int n = 2048;
        for (int k = 0; k < n; ++k) {
            const shd::WorldFogSample s = cpu.field->sample(glm::vec3(ray.at((k + 0.5) * len / n)));
            const double kk =
                s.density > 0.0f ? double(s.extinction) / s.density : shd::WORLD_K_MAX;
            bound += (drho * kk + s.density * kk * dk_rel + drho * kk * dk_rel) * len / n;
        }
        const double diff = std::abs(tau_ref - tau_gpu);
        worst = std::max(worst, diff);
        largest = std::max(largest, tau_gpu);
        worst_ratio = std::max(worst_ratio, diff / bound);
        EXPECT_LE(diff, bound) << "ray " << i << ": reference " << tau_ref << ", GPU field "
                               << tau_gpu;
    }
    std::printf(
        "optical depth: largest %.4g, worst |reference - GPU field| %.3g (%.3g of its bound)\n",
        largest, worst, worst_ratio);
    EXPECT_GT(largest, 0.5) << "the rays must cross the fog";
}

TEST(VoxelFogReferenceRender, FogDarkensTheSkyByItsTransmittance) {
    // A sphere of 300 m at the talk's 16 m voxels in the default world volume, a pure absorber
    // (albedo 0) in front of a sky of 1000: each pixel is 1000 exp(-tau) with tau the
    // medium's optical depth along its ray. With nothing scattered, single scattering's
    // estimate has no variance: only float rounding (1e-5 relative) remains; the path tracer
    // scores exp(-tau) by its free flights, within 4 of its standard errors.
    test::TempDir dir;
    assets::write_fog_model(
        dir.file("sphere.brumefog"),
        test::bake_recipe_text(test::sphere_recipe(300.0, 1.0, 8.0), 16.0).model);
    Scene clear = empty_scene();
    clear.camera.position = {0.0f, 400.0f, 1500.0f};
    clear.camera.target = {0.0f, 400.0f, 0.0f};
    Scene foggy = clear;
    foggy.media.fog_instances = {instance(dir.file("sphere.brumefog"), {0, 400, 0},
                                          glm::quat(1, 0, 0, 0), 1.0f, glm::vec3(0.0f), 0.002f)};
    const MediaSet media = MediaSet::from_scene(foggy);
    ASSERT_EQ(media.media().size(), 1u);
    ASSERT_TRUE(std::holds_alternative<VoxelFog>(media.media()[0]));
    // The ray through the sphere's centre: its chord of 600 m at density 1 x 0.002 /m, tau =
    // 1.2 up to the baked sphere's edge (a voxel of 16 m smeared over its two ends, 16 / 600
    // = 2.7% each) and the density's 8-bit code (0.4% at 1 of 2).
    Ray centre;
    centre.o = glm::dvec3(clear.camera.position);
    centre.d = glm::dvec3(0.0, 0.0, -1.0);
    const double tau_centre = media.optical_depth(centre, 0.0, 3000.0, 0);
    std::printf("centre ray: tau %.4f (a 600 m chord at 0.002 /m: 1.2)\n", tau_centre);
    EXPECT_NEAR(tau_centre, 1.2, 1.2 * 0.06);

    // The medium's optical depth along a ray and its quadrature's error estimate (the
    // renderer integrates the same field along its own float ray, cut at other lattice
    // planes: its estimate is of the same size, so the two differ by at most twice it).
    const VoxelFog& fog = std::get<VoxelFog>(media.media()[0]);
    const auto tau_of = [&](const Ray& ray, double& error) {
        const Interval in = fog.clip(ray, 0.0, 1e5);
        error = 0.0;
        return in.empty() ? 0.0 : fog.field->optical_depth(ray.o, ray.d, in.t0, in.t1, &error);
    };

    Options o;
    o.spp = 2;
    const Result without = render(clear, o);
    const Result with = render(foggy, o);
    const double w = with.radiance.width, h = with.radiance.height;
    double darkest = 1.0, worst_error = 0.0, worst_relative = 0.0;
    for (std::uint32_t y = 0; y < with.radiance.height; ++y)
        for (std::uint32_t x = 0; x < with.radiance.width; ++x) {
            const double ndc_x = (x + 0.5) / w * 2.0 - 1.0, ndc_y = (y + 0.5) / h * 2.0 - 1.0;
            Ray ray;
            ray.o = centre.o;
            ray.d = glm::normalize(glm::dvec3(ndc_x * w / h, -ndc_y, -1.0));
            double error = 0.0, e = 0.0;
            const double tau = tau_of(ray, error);
            const double T = std::exp(-tau);
            // The renderer's ray comes from the host camera's float matrices (a direction
            // good to ~1e-5 at 1500 m from the origin): tau's change over 1e-4 of it, x and y.
            double ray_error = 0.0;
            for (const glm::dvec3 tilt : {glm::dvec3(1e-4, 0, 0), glm::dvec3(0, 1e-4, 0)}) {
                Ray tilted = ray;
                tilted.d = glm::normalize(ray.d + tilt);
                ray_error += std::abs(tau_of(tilted, e) - tau);
            }
            const double l = with.radiance.at(x, y)[0];
            ASSERT_TRUE(std::isfinite(l));
            EXPECT_NEAR(without.radiance.at(x, y)[0], 1000.0, 1e-2);
            EXPECT_NEAR(l, 1000.0 * T, 1000.0 * T * (2.0 * error + ray_error + 1e-5))
                << x << ", " << y;
            worst_relative = std::max(worst_relative, std::abs(l / (1000.0 * T) - 1.0));
            worst_error = std::max(worst_error, error);
            darkest = std::min(darkest, l / 1000.0);
        }
    std::printf(
        "single scattering: darkest pixel %.4f of the sky (centre exp(-tau) %.4f), largest "
        "quadrature error estimate %.3g, worst |L / (1000 T) - 1| %.3g\n",
        darkest, std::exp(-tau_centre), worst_error, worst_relative);
    EXPECT_LT(darkest, 0.4);

    // The path tracer at 1 pixel, the centre ray: each path escapes (scores 1000) with probability
    // T, a Bernoulli of standard error 1000 sqrt(T (1 - T) / spp): ~30 at 256 paths.
    o.mode = Mode::multiple;
    o.spp = 256;
    o.width = 1;
    o.height = 1;
    const Result paths = render(foggy, o);
    Ray ray;
    ray.o = centre.o;
    ray.d = glm::dvec3(0.0, 0.0, -1.0);
    double error = 0.0;
    const double T = std::exp(-tau_of(ray, error));
    const double l = paths.radiance.at(0, 0)[0], se = paths.standard_error.at(0, 0)[0];
    std::printf("multiple scattering: centre %.2f +- %.2f, 1000 exp(-tau) %.2f\n", l, se,
                1000.0 * T);
    EXPECT_LT(T, 0.9) << "the pixel's ray must cross the fog";
    EXPECT_NEAR(l, 1000.0 * T, 4.0 * se + 1e-5 * 1000.0);
}

TEST(VoxelFogReferenceRender, MissingModelsAreNamed) {
    Scene s = empty_scene();
    s.media.fog_instances = {instance("/nonexistent/fog.brumefog", {0, 0, 0}, glm::quat(1, 0, 0, 0),
                                      1.0f, glm::vec3(0.5f), 0.01f)};
    const std::string m = test::error_message_of([&] { MediaSet::from_scene(s); });
    EXPECT_NE(m.find("voxel_fog.json"), std::string::npos) << m;
    EXPECT_NE(m.find("media.fog_instances[0]"), std::string::npos) << m;
}

}  // namespace
}  // namespace brume::reference
