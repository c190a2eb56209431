// The barrier seed on the GPU against its CPU twin (the same shared body), from a smooth
// classification source at its own resolution and mapping and the demo host's geometry
// voxelised; then the field of that seed against the exact transform (geometry-blocked fog
// on real terrain).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "barrier/barrier_gpu.h"
#include "demo/host_reference.h"
#include "demo/host_state.h"
#include "scene/scene_file.h"
#include "world/barrier_cpu.h"

namespace brume {
namespace {

// The demo host's scene (terrain and primitives) voxelised: 255 where the scene's signed
// distance at the texel centre is negative. The host's own CPU evaluation of its geometry
// (demo/host_reference.h), the same code its G-buffer pass runs.
std::vector<std::uint8_t> voxelise_host(const Scene& scene, glm::vec3 origin_m, float texel_m,
                                        glm::ivec3 extent) {
    const HostSceneData data = make_host_scene_data(scene);
    const CameraState cam = camera_for_frame(scene, 0, 64, 64);
    shd::HostCpuEvaluator e;
    e.frame = make_frame_constants(scene, data, host_settings(Quality::medium), cam, cam, 64, 64);
    e.data = &data;
    std::vector<std::uint8_t> out(std::size_t(extent.x) * extent.y * extent.z);
    for (int z = 0; z < extent.z; ++z)
        for (int y = 0; y < extent.y; ++y)
            for (int x = 0; x < extent.x; ++x) {
                const glm::vec3 p = origin_m + (glm::vec3(x, y, z) + 0.5f) * texel_m;
                out[(std::size_t(z) * extent.y + y) * extent.x + x] =
                    e.scene_distance(p) < 0.0f ? 255 : 0;
            }
    return out;
}

// A smooth shroud: dangerous fog in the valleys, thinning with height, deadly at its core.
glm::vec2 shroud_density(glm::vec3 p) {
    const float dangerous = std::clamp(
        0.6f + 0.35f * std::sin(p.x / 6.1f) * std::cos(p.z / 8.3f) - (p.y - 12.0f) / 14.0f, 0.0f,
        1.0f);
    return {dangerous, std::clamp((dangerous - 0.35f) * 1.6f, 0.0f, 1.0f)};
}

class BarrierSeedGpu : public test::GpuTest {};

TEST_F(BarrierSeedGpu, ClassesMatchTwinWithTerrainGeometry) {
    const std::uint32_t n = 64;
    world::BarrierSettings s;
    s.resolution = n;
    const glm::vec3 camera(0.3f, 6.2f, -0.7f);
    const Scene scene = scene::load_scene_file(test::test_scene_path("heightmap.json"));

    // The classification: R16G16_UNORM at 2.5 m, its corner off the box's grid.
    const glm::ivec3 c_extent(40);
    const glm::vec3 c_origin(-50.3f, -40.7f, -49.1f);
    const float c_texel = 2.5f;
    std::vector<glm::vec2> c_texels;  // as the GPU decodes them: u16 / 65535
    std::vector<std::uint16_t> c_u16;
    for (int z = 0; z < c_extent.z; ++z)
        for (int y = 0; y < c_extent.y; ++y)
            for (int x = 0; x < c_extent.x; ++x) {
                const glm::vec2 d =
                    shroud_density(c_origin + (glm::vec3(x, y, z) + 0.5f) * c_texel);
                for (int c = 0; c < 2; ++c)
                    c_u16.push_back(std::uint16_t(std::lround(d[c] * 65535.0f)));
                c_texels.push_back(glm::vec2(c_u16[c_u16.size() - 2], c_u16.back()) / 65535.0f);
            }
    gpu::Image classification = test::make_volume(ctx(), "shroud", VK_FORMAT_R16G16_UNORM,
                                                  glm::uvec3(c_extent), gpu::as_bytes_of(c_u16));
    // The occupancy: R8_UNORM at 1 m, half a voxel off the box's grid, a little larger.
    const glm::ivec3 o_extent(int(n) + 2);
    const glm::vec3 o_origin = glm::floor(camera) - float(n / 2) - 0.5f;
    const auto o_u8 = voxelise_host(scene, o_origin, 1.0f, o_extent);
    std::vector<float> o_texels(o_u8.size());
    for (std::size_t i = 0; i < o_u8.size(); ++i) o_texels[i] = float(o_u8[i]) / 255.0f;
    gpu::Image occupancy = test::make_volume(ctx(), "terrain occupancy", VK_FORMAT_R8_UNORM,
                                             glm::uvec3(o_extent), gpu::as_bytes_of(o_u8));

    const world::BarrierVolume c_volume{&classification, c_origin, c_texel};
    const world::BarrierVolume o_volume{&occupancy, o_origin, 1.0f};
    test::BarrierRunner runner(ctx(), s);
    runner.frame(camera, c_volume, &o_volume);
    const auto gpu_classes = runner.classes();

    // The twin at the thresholds, and just above and below them: a voxel whose density the
    // GPU's float (fused multiply-adds of the mapping, 1e-6 texel) puts on the other side of
    // a threshold lies within 1e-5 of it, and must then match one of the perturbed twins.
    auto twin = [&](float eps) {
        world::BarrierSettings t = s;
        t.inside_density += eps;
        t.solid_occupancy += eps;
        const auto params =
            world::barrier_seed_params(t, runner.field().box(), c_volume, &o_volume);
        return world::barrier_seed_cpu(params, {c_extent, c_texels}, {o_extent, o_texels});
    };
    const auto cpu = twin(0.0f), above = twin(1e-5f), below = twin(-1e-5f);
    std::size_t geometry = 0, dangerous = 0, deadly = 0, near_threshold = 0, wrong = 0;
    for (std::size_t i = 0; i < cpu.size(); ++i) {
        geometry += (cpu[i] & shd::BARRIER_GEOMETRY) != 0;
        dangerous += (cpu[i] & shd::BARRIER_DANGEROUS) != 0;
        deadly += (cpu[i] & shd::BARRIER_DEADLY) != 0;
        // Geometry holds no fog; deadly fog is dangerous fog too.
        ASSERT_FALSE((cpu[i] & shd::BARRIER_GEOMETRY) && (cpu[i] & ~shd::BARRIER_GEOMETRY));
        ASSERT_FALSE((cpu[i] & shd::BARRIER_DEADLY) && !(cpu[i] & shd::BARRIER_DANGEROUS));
        if (gpu_classes[i] == cpu[i]) continue;
        if (gpu_classes[i] == above[i] || gpu_classes[i] == below[i])
            ++near_threshold;
        else
            ++wrong;
    }
    std::printf(
        "barrier seed %u^3: %zu geometry, %zu dangerous, %zu deadly voxels; %zu differ "
        "within 1e-5 of a threshold\n",
        n, geometry, dangerous, deadly, near_threshold);
    EXPECT_EQ(wrong, 0u);
    EXPECT_LE(near_threshold, 4u);  // a handful at most: 1e-5 of a smooth field's range
    // The seed is not degenerate: every class is present.
    EXPECT_GT(geometry, cpu.size() / 10);
    EXPECT_GT(dangerous, cpu.size() / 20);
    EXPECT_GT(deadly, cpu.size() / 100);

    // The field of the GPU's own seed against the exact transform of it: fog against terrain,
    // surfaces only (bounds 1 voxel, mean 0.05: barrier_field_gpu_test.cpp).
    const auto exact = world::barrier_exact_distances(gpu_classes, n);
    const auto field = runner.field_texels();
    const float range = float(n / 2), lsb = range / shd::BARRIER_SNORM_STEPS;
    double max_err = 0.0, sum = 0.0;
    for (std::size_t i = 0; i < field.size(); ++i)
        for (int c = 0; c < 2; ++c) {
            const float v = float(std::max<int>(field[i][c], -32767)) / 32767.0f * range;
            const double err = std::abs(v - std::clamp(exact[i][c], -range, range));
            max_err = std::max(max_err, err);
            sum += err;
        }
    std::printf("barrier %u^3 shroud over terrain vs exact: max %.4f mean %.5f voxels\n", n,
                max_err, sum / (2.0 * double(field.size())));
    EXPECT_LE(max_err, 1.0 + lsb);
    EXPECT_LE(sum / (2.0 * double(field.size())), 0.05 + lsb);
}

}  // namespace
}  // namespace brume
