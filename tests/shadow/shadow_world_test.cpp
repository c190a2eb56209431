// The shadow volume sweeps the world volume's voxel fog: the swept optical depth along the
// light against the exact optical depth of the same decoded field (WorldVolumeField, the
// reference renderer's definition of voxel fog), and a world that changes restarts the mean.
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "io/gpu_readback.h"
#include "shadow/shadow_volume.h"
#include "world/world_gpu_rig.h"

namespace brume {
namespace {

std::vector<float> read_depths(gpu::Context& ctx, gpu::Image& image) {
    const std::size_t n =
        std::size_t(image.desc().width) * image.desc().height * image.desc().depth;
    const std::vector<float> rgba =
        io::decode_texels(image.desc().format, gpu::readback_image(ctx, image), n);
    std::vector<float> r(n);
    for (std::size_t i = 0; i < n; ++i) r[i] = rgba[i * 4];
    return r;
}

}  // namespace

class ShadowWorld : public test::GpuTest {};

// The voxel fog of five instances (test::CompositeScene: soft spheres, a carved box, a
// uniform box; k from 0.002 to 0.5 /m) swept for 8 frames, read at the voxel centres. The
// sweep samples the same trilinear field the reference integrates; what differs is the
// quadrature (16 strata of a 5.3 m step after 8 frames, on a field whose density ramps over
// 3-6 m falloffs: second-order small, 0.01 allowed) and lavapipe's sampler against the C++
// filter: per fetch and channel up to one 8-bit step plus 3 x 2^-8 of the 8 texels' spread
// (tests/world/world_sampling_test.cpp), in the density (x WORLD_DENSITY_MAX) and in the
// k code, whose log scale turns a step into ln(k_max / k_min) / 255 = 4.2% of k. The bound
// is that error integrated along each voxel's path to the light.
TEST_F(ShadowWorld, SweptVoxelFogMatchesTheFieldsOpticalDepth) {
    const WorldVolumeSettings settings = test::test_world_settings();
    test::WorldRig rig(ctx(), settings);
    test::CompositeScene scene(settings);
    rig.record(scene.update);
    const world::WorldVolumeField field(rig.atlas.constants(), scene.indirection,
                                        rig.read_layers());

    core::FrameRing ring(ctx(), 2);
    shadow::ShadowVolume volume(ctx(), ring,
                                shadow::shadow_volume_settings(Quality::low, 128.0f, 48));
    shadow::ShadowWorldInputs world;
    world.constants = rig.atlas.constants();
    world.indirection = &rig.atlas.indirection();
    world.density = &rig.atlas.density_layer();
    const glm::vec3 light = glm::normalize(glm::vec3(0.3f, 0.8f, 0.2f));
    auto sweep = [&](std::uint64_t frame, bool changed) {
        world.changed = changed;
        shadow::ShadowVolumeFrame f;
        f.camera_position = glm::vec3(0.0f);
        f.light_direction = light;
        f.world = &world;
        f.history_valid = frame > 0;
        ring.begin_frame(frame);
        test::submit_and_wait([&](VkCommandBuffer cmd) {
            gpu::Recorder rec(ctx(), cmd, nullptr);
            volume.record(rec, f);
        });
    };
    for (std::uint64_t i = 0; i < 8; ++i) sweep(i, false);
    ASSERT_EQ(volume.accumulated_frames(), 8u);
    const std::vector<float> tau = read_depths(ctx(), volume.optical_depth());
    const shd::ShadowVolumeConstants& k = volume.constants();
    // d k / k per unit of the k code: the log scale spans ln(k_max / k_min).
    const double k_code_range = std::log(double(shd::WORLD_K_MAX) / double(shd::WORLD_K_MIN));
    EXPECT_EQ(k.sources.x, 1u);
    double worst = 0.0, sum_err = 0.0, sum_tau = 0.0;
    std::size_t fogged = 0;
    for (std::uint32_t z = 0; z < k.size.z; z += 2)
        for (std::uint32_t y = 0; y < k.size.y; y += 2)
            for (std::uint32_t x = 0; x < k.size.x; x += 2) {
                const glm::vec3 p =
                    shd::shadow_volume_world(k, glm::vec3(float(x), float(y), float(z)) + 0.5f);
                // Back to the box's face nearest the light: what the sweep integrates.
                const double to_face = (float(z) + 0.5f) * k.axis_w.w;
                const double want =
                    field.optical_depth(glm::dvec3(p), glm::dvec3(light), 0.0, to_face);
                const double got = tau[(std::size_t(z) * k.size.y + y) * k.size.x + x];
                const double err = std::abs(got - want);
                // The sampler's bound along this path (see above), summed in 0.5 m steps.
                double allowed = 0.01;
                for (double s = 0.25; s < to_face; s += 0.5) {
                    world::WorldVolumeField::Footprint fp;
                    const shd::WorldFogSample w = field.sample(p + light * float(s), fp);
                    if (!fp.filtered || !(w.density > 0.0f)) continue;
                    const double du = 1.0 / 255.0 + 3.0 / 256.0 * (fp.field_hi.y - fp.field_lo.y);
                    const double dk = 1.0 / 255.0 + 3.0 / 256.0 * (fp.field_hi.z - fp.field_lo.z);
                    const double k_per_density = double(w.extinction / w.density);
                    allowed += 0.5 * (k_per_density * shd::WORLD_DENSITY_MAX * du +
                                      double(w.extinction) * k_code_range * dk);
                }
                worst = std::max(worst, err / allowed);
                if (want > 0.05) {
                    sum_err += err;
                    sum_tau += want;
                    ++fogged;
                }
            }
    std::printf(
        "voxel fog swept: worst %.2f of the bound, mean |dtau| / mean tau %.4f over %zu "
        "voxels in its shadow\n",
        worst, sum_err / std::max(sum_tau, 1e-9), fogged);
    ASSERT_GT(fogged, 500u) << "the voxel fog must shadow part of the volume";
    EXPECT_LT(worst, 1.0);
    EXPECT_LT(sum_err / sum_tau, 0.015);  // the sampler's step, on the mean

    // A frame that writes tiles restarts the mean: the world changed under the history.
    sweep(8, true);
    EXPECT_EQ(volume.accumulated_frames(), 1u);
}

}  // namespace brume
