// The shroud's ground fog in the froxel volume (shared/froxel_media_body.h,
// froxel_ground_fog_extinction): a dangerous shroud lying on flat ground, the demo host's
// geometry voxelised for the barrier; the populate pass's media against its CPU twin over the
// barrier field read back, and against the closed form the flat ground gives.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "assets/fog_model_writer.h"
#include "brume/host_scene.h"
#include "context/volumetrics_state.h"
#include "demo/host_state.h"
#include "froxel/froxel_cpu.h"
#include "froxel/froxel_volume.h"
#include "io/gpu_readback.h"
#include "demo/host_reference.h"
#include "reference/media.h"
#include "world/world_gpu_rig.h"

namespace brume {
namespace {

class BarrierGroundFogGpu : public test::GpuTest {};

// A dangerous shroud (a soft sphere of radius 40 m, its centre 10 m up) on flat ground, its
// ground fog on, the camera inside it looking down along the ground.
Scene shroud_on_ground() {
    const std::filesystem::path folder =
        std::filesystem::temp_directory_path() / "brume-barrier-ground-fog";
    std::filesystem::create_directories(folder);
    const std::string model_path = (folder / "shroud.brumefog").string();
    assets::write_fog_model(model_path,
                            test::bake_recipe_text(test::soft_sphere_recipe(40.0), 4.0).model);
    Scene s;
    s.source = "<shroud ground fog>";
    s.geometry.terrain.enabled = false;
    SdfPrimitive ground;  // its top face at y = 0, on a voxel face of the 1 m barrier
    ground.center = {0.0f, -2.0f, 0.0f};
    ground.half_extents = {300.0f, 2.0f, 300.0f};
    ground.radius_m = 0.0f;
    s.geometry.primitives = {ground};
    s.camera.position = {0.0f, 4.0f, 12.0f};  // inside the shroud, looking down along it
    s.camera.target = {0.0f, 0.0f, -10.0f};
    s.camera.fov_y_deg = 60.0f;
    s.sun.direction = glm::normalize(glm::vec3(0.3f, 0.8f, 0.2f));
    s.sky_luminance = {800.0f, 1000.0f, 1300.0f};
    s.quality = Quality::low;
    s.output = {64, 48, 1};
    FogInstanceDesc shroud;
    shroud.model = model_path;
    shroud.position = {0.0f, 10.0f, 0.0f};
    shroud.material.danger = DangerClass::dangerous;
    s.media.fog_instances = {shroud};
    s.media.shroud_ground_fog.enabled = true;
    s.media.shroud_ground_fog.extinction_per_m = 0.2f;
    s.media.shroud_ground_fog.height_m = 2.0f;
    s.media.shroud_ground_fog.phase = {0.5f, 0.0f, 0.0f};
    return s;
}

// Runs frames until the world is written (its model tiles load on a thread).
std::uint32_t until_written(HostScene& host) {
    VolumetricsContext& vc = *host.state().volumetrics;
    std::uint32_t frame = 0;
    for (; frame < 200; ++frame) {
        test::submit_and_wait([&](VkCommandBuffer cmd) { host.record_frame(cmd, frame, nullptr); });
        const FogWorldStats st = vc.fog_world().stats();
        if (st.dirty_cells == 0 && st.own_tiles + st.uniform_cells > 0) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return frame;
}

TEST_F(BarrierGroundFogGpu, FroxelsHoldTheGroundFogOfTheBarrierField) {
    const Scene s = shroud_on_ground();
    HostScene host(ctx(), s, s.output.width, s.output.height);
    host.set_volumetric_shadow(false);
    VolumetricsContext& vc = *host.state().volumetrics;
    const std::uint32_t frame = until_written(host);
    ASSERT_LT(frame, 200u) << "the world was never written";
    // One frame more without history, so that populate is a plain evaluation.
    host.reset_history();
    test::submit_and_wait([&](VkCommandBuffer cmd) { host.record_frame(cmd, frame + 1, nullptr); });

    ASSERT_TRUE(vc.state().froxels) << "the ground fog needs the froxel volume";
    froxel::FroxelVolume& fv = *vc.state().froxels;
    shd::FroxelCpu cpu;
    cpu.froxel = fv.constants();
    ASSERT_LT(cpu.froxel.prev_camera_position.w, 0.5f);
    ASSERT_GT(cpu.froxel.ground_fog.z, 0.5f) << "the ground fog must be on";
    cpu.sky = vc.state().sky;
    cpu.shadow_volume = vc.state().shadow_volume->constants();
    cpu.bins = froxel::bin_fog_volumes(cpu.volumes, cpu.froxel, host.state().camera.view_proj);
    cpu.lights = host.state().data.lights;
    const std::vector<float> cascades = io::read_image_channel(ctx(), host.cascades()).pixels;
    cpu.cascade_texels = &cascades;
    const VolumetricsContext::BarrierFieldImage f = vc.barrier_field();
    ASSERT_NE(f.field, nullptr);
    const auto bytes = gpu::readback_image(ctx(), *f.field);
    std::vector<glm::i16vec2> texels(bytes.size() / 4);
    std::memcpy(texels.data(), bytes.data(), bytes.size());
    cpu.barrier_texels = &texels;

    // The media against the twin: the same functions on the same inputs, apart by float
    // rounding and the half floats they are stored in (2e-3 relative with a floor of 1e-3 of
    // the largest, as the froxel passes' own test). And over flat ground deep in the shroud
    // the closed form: the field is -height exactly at voxel centres and linear in height
    // between them (tests/barrier/barrier_host_gpu_test.cpp), so there the extinction is
    // 0.2 exp(-y / 2) at the sample point's height y: within the half float's 2^-11 and the
    // field's SNORM step (2 mm of 64 m, 1e-3 relative of exp at a 2 m height).
    const shd::Volume4 media = shd::read_volume(ctx(), fv.media());
    const glm::uvec3 grid = fv.grid();
    float media_max = 0.0f;
    for (std::size_t i = 3; i < media.texels.size(); i += 4)
        media_max = std::max(media_max, media.texels[i]);
    float worst_twin = 0.0f, worst_closed = 0.0f;
    std::size_t fogged = 0, closed = 0;
    for (std::uint32_t z = 0; z < grid.z; ++z)
        for (std::uint32_t y = 0; y < grid.y; ++y)
            for (std::uint32_t x = 0; x < grid.x; ++x) {
                const glm::ivec3 fr(x, y, z);
                glm::vec4 m, r;
                glm::vec3 ph;
                cpu.froxel_populate(fr, m, r, ph);
                const glm::vec4 gm = media.at(fr);
                for (int c = 0; c < 4; ++c)
                    worst_twin =
                        std::max(worst_twin, std::abs(gm[c] - m[c]) /
                                                 std::max(std::abs(m[c]), 1e-3f * media_max));
                const glm::vec3 p = shd::froxel_world_position(
                    cpu.froxel, glm::vec3(fr) + glm::vec3(0.5f) + glm::vec3(cpu.froxel.jitter));
                const float sigma = cpu.froxel_ground_fog_extinction(p);
                fogged += sigma > 1e-3f;
                if (p.y > 0.5f && p.y < 6.0f && glm::length(glm::vec2(p.x, p.z)) < 15.0f) {
                    const float want = 0.2f * std::exp(-p.y / 2.0f) * shd::BR_FROXEL_MEDIA_SCALE;
                    worst_closed = std::max(worst_closed, std::abs(gm.w - want) / want);
                    ++closed;
                }
            }
    std::printf(
        "ground fog: %zu froxels hold it; media vs twin %.2e, vs the closed form %.2e over %zu\n",
        fogged, worst_twin, worst_closed, closed);
    EXPECT_LT(worst_twin, 2e-3f);
    // Not vacuous: the low preset's froxels over 64 x 48 pixels are few (4 x 3 columns of
    // 16 px); 95 hold the fog, 61 of them over the flat ground deep in the shroud.
    EXPECT_GT(fogged, 50u);
    EXPECT_GT(closed, 30u);
    EXPECT_LT(worst_closed, 2e-3f);
}

// The brute-force march (per pixel, the media at each step's point) against the reference's
// medium (reference/media.h, ShroudGroundFog: the exact transform of the same classes,
// Gauss-Legendre): the transmittance to the ground along every pixel's ray. Allowed: the
// march's quadrature error, measured as twice its change from 256 to 512 steps; the half
// float of the layer (2^-11 relative); and the transform against the exact one, which over
// flat ground agree exactly and differ only near the shroud's surface, where the ground fog
// is 0 (1e-4).
TEST_F(BarrierGroundFogGpu, TheMarchedGroundFogMatchesTheReference) {
    const Scene s = shroud_on_ground();
    HostScene host(ctx(), s, s.output.width, s.output.height);
    host.set_volumetric_shadow(false);
    const std::uint32_t frame = until_written(host);
    ASSERT_LT(frame, 200u) << "the world was never written";
    auto march = [&](std::uint32_t steps, std::uint32_t at) {
        host.set_fog_brute_force(steps);
        test::submit_and_wait([&](VkCommandBuffer cmd) { host.record_frame(cmd, at, nullptr); });
        return io::read_image_rgba(ctx(), host.fog_transmittance());
    };
    const io::ImageRGBA32F t256 = march(256, frame + 1), t512 = march(512, frame + 2);
    const io::ImageRGBA32F depth = io::read_image_rgba(ctx(), host.depth());
    const reference::MediaSet set = reference::MediaSet::from_scene(s, 0.0, s.camera.position);
    const reference::ShroudGroundFog* ground = nullptr;
    for (const auto& m : set.media())
        if (const auto* g = std::get_if<reference::ShroudGroundFog>(&m)) ground = g;
    ASSERT_NE(ground, nullptr);
    shd::HostCpuEvaluator e;
    e.frame = host.state().constants;
    double worst = 0.0, darkest = 1.0;
    std::size_t fogged = 0;
    for (std::uint32_t y = 0; y < s.output.height; ++y)
        for (std::uint32_t x = 0; x < s.output.width; ++x) {
            glm::vec3 o, dir;
            e.camera_ray(glm::vec2(x, y) + 0.5f, o, dir);
            const float d = depth.at(x, y)[0];
            const double t_end = d > 0.0f
                                     ? double(e.frame.camera_position.w / d) /
                                           double(glm::dot(dir, glm::vec3(e.frame.camera_forward)))
                                     : 500.0;
            reference::Ray ray{glm::dvec3(o), glm::normalize(glm::dvec3(dir))};
            const double want = std::exp(-ground->optical_depth(ray, 0.0, t_end, 0));
            const double got = t256.at(x, y)[0];
            const double allowed =
                2.0 * std::abs(double(t512.at(x, y)[0]) - got) + std::ldexp(1.0, -11) * want + 1e-4;
            worst = std::max(worst, std::abs(got - want) / allowed);
            fogged += want < 0.99;
            darkest = std::min(darkest, want);
        }
    std::printf(
        "marched ground fog vs the reference: worst %.2f of the bound, %zu pixels in "
        "it, the darkest T %.3f\n",
        worst, fogged, darkest);
    EXPECT_LT(worst, 1.0);
    EXPECT_GT(fogged, std::size_t(s.output.width) * s.output.height / 4);
}

}  // namespace
}  // namespace brume
