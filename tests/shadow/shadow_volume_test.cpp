// The volumetric shadow volume: its sweep against the same shared body on the CPU, its
// converged transmittance against the exact optical depth along the light (the reference
// renderer's media), its temporal behaviour (no swimming under a moving camera, a light or
// media change never blended into stale shadows) and its bad input.
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "brume/error.h"
#include "brume/volumetrics.h"
#include "core/frame_ring.h"
#include "froxel/froxel_volume.h"
#include "gpu/context_state.h"
#include "io/gpu_readback.h"
#include "shadow/shadow_readback.h"
#include "reference/media.h"
#include "shadow/shadow_volume.h"
#include "support/gpu_fixture.h"

namespace brume {

namespace shd {

// The sweep's and the sampling function's shared bodies on the CPU, over read-back texels.
struct ShadowCpu {
    ShadowVolumeConstants sv{};
    std::vector<GpuFogVolume> volumes;
    shadow::SweepBins bins;
    std::vector<std::uint8_t> density_texels;
    const std::vector<float>* history = nullptr;  // last frame's optical depth, x fastest
    std::vector<float> out;                       // this frame's (the sweep's result)
    const std::vector<float>* texels = nullptr;   // what the sampling function reads

    std::size_t index(ivec3 v) const {
        return (std::size_t(v.z) * sv.size.y + std::size_t(v.y)) * sv.size.x + std::size_t(v.x);
    }
    GpuFogVolume br_fog_volume(uint i) const { return volumes[i]; }
    uint br_sweep_bin_count(uint bin) const { return bins.bins[bin].y; }
    uint br_sweep_bin_entry(uint bin, uint i) const { return bins.entries[bins.bins[bin].x + i]; }
    float br_density_texel(uint i) const { return float(density_texels[i]) * (1.0f / 255.0f); }
    float br_shadow_history(ivec3 v) const { return (*history)[index(v)]; }
    void br_shadow_store(ivec3 v, float tau) { out[index(v)] = tau; }
    float br_world_extinction(vec3) const { return 0.0f; }  // these tests hold no world
    float br_shadow_volume_fetch(vec3 uvw) const {
        const ivec3 n(int(sv.size.x), int(sv.size.y), int(sv.size.z));
        const vec3 p = clamp(uvw * vec3(n) - vec3(0.5f), vec3(0.0f), vec3(n - ivec3(1)));
        const ivec3 p0 = ivec3(p);
        const ivec3 p1 = min(p0 + ivec3(1), n - ivec3(1));
        const vec3 f = p - vec3(p0);
        auto at = [&](int x, int y, int z) { return (*texels)[index(ivec3(x, y, z))]; };
        auto row = [&](int y, int z) { return mix(at(p0.x, y, z), at(p1.x, y, z), f.x); };
        return mix(mix(row(p0.y, p0.z), row(p1.y, p0.z), f.y),
                   mix(row(p0.y, p1.z), row(p1.y, p1.z), f.y), f.z);
    }

#include "shared/shadow_volume_sweep_body.h"
#include "shared/shadow_volume_sample_body.h"
};

}  // namespace shd

namespace {

constexpr double k_inf = std::numeric_limits<double>::infinity();

const glm::vec3 k_sun = glm::normalize(glm::vec3(0.3f, 0.8f, 0.2f));

// A grey box of fog (sigma_t 0.05 /m: tau 1 over 20 m) and a sphere with a density texture,
// both inside the default box (256 m around the camera at the origin), and a height fog.
Scene shadow_scene() {
    Scene s;
    s.source = "<shadow>";
    MediumVolume box;
    box.shape = VolumeShape::box;
    box.center = {10.0f, 30.0f, -20.0f};
    box.half_extents = {20.0f, 8.0f, 15.0f};
    box.rotation_y_deg = 25.0f;
    box.sigma_s = glm::vec3(0.045f);
    box.sigma_a = glm::vec3(0.005f);
    MediumVolume sphere;
    sphere.shape = VolumeShape::sphere;
    sphere.center = {-40.0f, 20.0f, 30.0f};
    sphere.radius_m = 18.0f;
    sphere.sigma_s = glm::vec3(0.08f);
    sphere.falloff_m = 4.0f;
    auto texture = std::make_shared<DensityTexture>();
    texture->dims = {4, 4, 4};
    for (int i = 0; i < 64; ++i) texture->texels.push_back(std::uint8_t(40 + (i * 37) % 200));
    sphere.density_texture.texture = texture;
    s.media.volumes = {box, sphere};
    s.media.height_fog.enabled = true;
    s.media.height_fog.density_per_m = 0.004f;
    s.media.height_fog.falloff_per_m = 0.02f;
    s.media.height_fog.base_height_m = 0.0f;
    return s;
}

std::vector<shd::GpuFogVolume> gpu_volumes(const Scene& s, std::vector<std::uint8_t>& texels) {
    std::vector<shd::GpuFogVolume> out;
    for (const MediumVolume& v : s.media.volumes) {
        out.push_back(froxel::make_gpu_fog_volume(v));
        if (v.density_texture.texture) {
            out.back().texture.w = std::uint32_t(texels.size());
            texels.insert(texels.end(), v.density_texture.texture->texels.begin(),
                          v.density_texture.texture->texels.end());
            while (texels.size() % 4) texels.push_back(0);
        }
    }
    return out;
}

// A shadow volume fed the scene's volumes, as the context feeds it.
struct Sweeper {
    gpu::Context& ctx;
    core::FrameRing ring;
    shadow::ShadowVolume volume;
    std::vector<std::uint8_t> texels;
    std::vector<shd::GpuFogVolume> volumes;
    gpu::Buffer density;
    std::uint64_t frame = 0;

    Sweeper(gpu::Context& c, const Scene& s, shadow::ShadowVolumeSettings settings)
        : ctx(c), ring(c, 2), volume(c, ring, settings) {
        set_scene(s);
    }
    void set_scene(const Scene& s) {
        texels.clear();
        volumes = gpu_volumes(s, texels);
        if (texels.empty()) texels.assign(4, 0);
        density = gpu::Buffer::create(
            ctx, "test density", texels.size(),
            VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT);
        test::submit_and_wait([&](VkCommandBuffer cmd) {
            gpu::Recorder rec(ctx, cmd, nullptr);
            rec.update_buffer(density, texels.data(), std::uint32_t(texels.size()));
        });
        fog = s.media.height_fog;
    }
    HeightFogDesc fog;
    void sweep(glm::vec3 camera, glm::vec3 light, bool history = true) {
        shadow::ShadowVolumeFrame f;
        f.camera_position = camera;
        f.light_direction = light;
        f.height_fog = fog;
        f.fog_volumes = volumes;
        f.density = &density;
        f.jitter_index = std::uint32_t(frame);
        f.history_valid = history;
        ring.begin_frame(frame++);
        test::submit_and_wait([&](VkCommandBuffer cmd) {
            gpu::Recorder rec(ctx, cmd, nullptr);
            volume.record(rec, f);
        });
    }
    shd::ShadowCpu cpu_for_frame() const {
        shd::ShadowCpu c;
        c.sv = volume.constants();
        c.volumes.assign(volume.volumes().begin(), volume.volumes().end());
        c.bins = volume.bins();
        c.density_texels = texels;
        return c;
    }
};

shadow::ShadowVolumeSettings small_settings(std::uint32_t resolution = 48) {
    shadow::ShadowVolumeSettings s =
        shadow::shadow_volume_settings(Quality::low, 128.0f, resolution);
    s.samples = 2;  // the bounds below count 2 strata per step and frame
    return s;
}

// The exact optical depth from p to the sun (the reference renderer's media: closed forms,
// and Gauss-Legendre on quarter texels for the density texture).
double exact_depth(const reference::MediaSet& media, glm::vec3 p, glm::vec3 light) {
    return media.optical_depth({glm::dvec3(p), glm::dvec3(light)}, 0.0, k_inf, 1);
}

}  // namespace

class ShadowVolumeTest : public test::GpuTest {};

// One frame without history and one after the camera moved by whole and fractional voxels
// (history shifted, blended): the GPU's sweep equals the shared body run on the CPU with
// the same inputs, to the half float the result is stored in (2^-11 relative) plus float
// rounding of the accumulated sum (1e-5 absolute).
TEST_F(ShadowVolumeTest, SweepMatchesItsSharedCodeOnTheCpu) {
    const Scene scene = shadow_scene();
    Sweeper s(ctx(), scene, small_settings());
    s.sweep({0.0f, 10.0f, 0.0f}, k_sun);
    const std::vector<float> first = test::read_optical_depths(ctx(), s.volume.optical_depth());
    shd::ShadowCpu cpu = s.cpu_for_frame();
    ASSERT_FLOAT_EQ(cpu.sv.sweep.y, 1.0f);
    ASSERT_GT(cpu.bins.entries.size(), 0u);
    cpu.out.assign(first.size(), -1.0f);
    cpu.history = &first;  // unread: no history on this frame
    for (uint32_t y = 0; y < cpu.sv.size.y; ++y)
        for (uint32_t x = 0; x < cpu.sv.size.x; ++x) cpu.shadow_volume_sweep_column(cpu.sv, {x, y});
    auto compare = [&](const std::vector<float>& gpu, const std::vector<float>& want) {
        float worst = 0.0f, largest = 0.0f;
        for (std::size_t i = 0; i < gpu.size(); ++i) {
            worst =
                std::max(worst, std::abs(gpu[i] - want[i]) / (std::abs(want[i]) * 9.8e-4f + 1e-5f));
            largest = std::max(largest, want[i]);
        }
        EXPECT_GT(largest, 0.5f) << "the box and sphere must cast optical depths of order 1";
        return worst;
    };
    EXPECT_LT(compare(first, cpu.out), 1.0f);

    s.sweep({9.3f, 7.1f, -4.6f}, k_sun);
    const std::vector<float> second = test::read_optical_depths(ctx(), s.volume.optical_depth());
    shd::ShadowCpu cpu2 = s.cpu_for_frame();
    EXPECT_GT(cpu2.sv.sweep.z, 0.5f);
    EXPECT_FLOAT_EQ(cpu2.sv.sweep.y, 0.5f);  // the running mean's second frame
    EXPECT_NE(glm::ivec3(cpu2.sv.history), glm::ivec3(0));
    cpu2.out.assign(second.size(), -1.0f);
    cpu2.history = &first;
    for (uint32_t y = 0; y < cpu2.sv.size.y; ++y)
        for (uint32_t x = 0; x < cpu2.sv.size.x; ++x)
            cpu2.shadow_volume_sweep_column(cpu2.sv, {x, y});
    EXPECT_LT(compare(second, cpu2.out), 1.0f);
}

// After 8 frames of a static scene the sweep holds the running mean of 8 van der Corput
// offsets x 2 stratified samples: 16 strata per voxel step, so each place where the fog's
// density jumps (a box face) is integrated to within sigma_t x step / 16, and the smooth
// parts (the falloff's ramp, the texture's trilinear field) far better. Read through the
// sampling function at voxel centres (where trilinear filtering returns the texel), the
// transmittance to the sun must match exp(-exact optical depth) of the same media: height
// fog (closed form on both sides), the box and the textured sphere, up to that bound for
// the two faces a ray crosses (2 x 0.05 x 5.33 m / 16 = 0.033 in tau) plus the half
// float's 2^-11. The mean error over all voxels in the volumes' shadows is far smaller.
TEST_F(ShadowVolumeTest, ConvergedTransmittanceMatchesExactOpticalDepth) {
    const Scene scene = shadow_scene();
    const reference::MediaSet media = reference::MediaSet::from_scene(scene);
    for (const glm::vec3 light :
         {k_sun, glm::normalize(glm::vec3(-0.9f, 0.15f, 0.4f)), glm::vec3(0.0f, 1.0f, 0.0f)}) {
        Sweeper s(ctx(), scene, small_settings());
        for (int i = 0; i < 8; ++i) s.sweep({0.0f, 10.0f, 0.0f}, light);
        ASSERT_EQ(s.volume.accumulated_frames(), 8u);
        const std::vector<float> texels =
            test::read_optical_depths(ctx(), s.volume.optical_depth());
        shd::ShadowCpu cpu = s.cpu_for_frame();
        cpu.texels = &texels;
        const float step = cpu.sv.axis_w.w;
        const double bound = 2.0 * 0.05 * step / 16.0;
        double worst = 0.0, sum = 0.0, shadowed = 0.0;
        std::size_t count = 0, in_shadow = 0;
        for (uint32_t z = 0; z < cpu.sv.size.z; z += 2)
            for (uint32_t y = 0; y < cpu.sv.size.y; y += 2)
                for (uint32_t x = 0; x < cpu.sv.size.x; x += 2) {
                    const glm::vec3 p = shd::shadow_volume_world(
                        cpu.sv, glm::vec3(float(x), float(y), float(z)) + 0.5f);
                    const glm::vec3 c = shd::shadow_volume_voxel_coord(cpu.sv, p);
                    if (shd::shadow_volume_edge_weight(cpu.sv, c) < 1.0f) continue;
                    const double tau = exact_depth(media, p, light);
                    const double hf = shd::shadow_volume_height_fog_depth(cpu.sv, p);
                    const double got = cpu.shadow_volume_optical_depth(cpu.sv, p);
                    // Fog volumes above the box's face nearest the light are not swept: the
                    // scene keeps them inside, so the exact depth counts the same media.
                    const double err = std::abs(std::exp(-got) - std::exp(-tau));
                    const double allowed = bound + 4.9e-4 * (got - hf) + 1e-5;
                    worst = std::max(worst, err / allowed);
                    sum += std::abs(got - tau);
                    ++count;
                    if (tau - hf > 0.05) {
                        shadowed += std::abs(got - tau);
                        ++in_shadow;
                    }
                }
        ASSERT_GT(in_shadow, 100u) << "the volumes must shadow part of the box";
        EXPECT_LT(worst, 1.0) << "light " << light.x << " " << light.y << " " << light.z;
        // The mean over shadowed voxels: each face's error spreads over +-(bound / 2) with
        // where the face falls in the step, so the mean of |error| stays below bound / 2.
        EXPECT_LT(shadowed / double(in_shadow), 0.5 * bound);
        EXPECT_LT(sum / double(count), 0.5 * bound);
        std::printf(
            "light (%.2f %.2f %.2f): worst %.2f of the bound, mean |dtau| %.4f in shadow "
            "(bound %.4f)\n",
            light.x, light.y, light.z, worst, shadowed / double(in_shadow), bound);
    }
}

// The box moves in whole voxels with the camera, so a static scene seen by a moving camera
// keeps every voxel at its world position: once converged, the transmittance at fixed world
// points changes from frame to frame only by the blend's new sample, weight 1/8, whose error
// is at most the single frame's (sigma_t x step / 2 per face, two faces): 1/8 x 0.27 in tau.
// A volume that followed the camera unsnapped would move its voxel centres by up to half a
// voxel, a change of order sigma_t x step / 2 = 0.13 in tau at every shadow edge.
TEST_F(ShadowVolumeTest, MovingCameraLeavesNoSwimming) {
    const Scene scene = shadow_scene();
    Sweeper s(ctx(), scene, small_settings());
    glm::vec3 camera(0.0f, 10.0f, 0.0f);
    for (int i = 0; i < 24; ++i) s.sweep(camera, k_sun);
    std::vector<glm::vec3> points;
    for (int i = 0; i < 200; ++i)
        points.push_back(glm::vec3(-60.0f + float(i % 20) * 6.1f, 2.0f + float(i / 20) * 2.3f,
                                   -50.0f + float(i % 13) * 7.3f));
    auto sample = [&]() {
        const std::vector<float> texels =
            test::read_optical_depths(ctx(), s.volume.optical_depth());
        shd::ShadowCpu cpu = s.cpu_for_frame();
        cpu.texels = &texels;
        std::vector<float> t;
        for (const glm::vec3& p : points) t.push_back(cpu.shadow_volume_transmittance(cpu.sv, p));
        return t;
    };
    std::vector<float> last = sample();
    float worst = 0.0f;
    const float bound = 1.0f / 8.0f * 2.0f * 0.05f * s.volume.constants().axis_w.w / 2.0f + 2e-3f;
    for (int i = 0; i < 6; ++i) {
        camera += glm::vec3(1.37f, 0.21f, -0.83f);  // a third of a voxel a frame, off-axis
        s.sweep(camera, k_sun);
        EXPECT_GT(s.volume.constants().sweep.z, 0.5f) << "a camera move keeps the history";
        const std::vector<float> now = sample();
        for (std::size_t j = 0; j < now.size(); ++j)
            worst = std::max(worst, std::abs(now[j] - last[j]));
        last = now;
    }
    EXPECT_LT(worst, bound);
}

// A change of the light or of the media is never blended into the old shadows: the next
// frame starts the mean again and equals, texel for texel, what a fresh volume sweeps for
// the new state (converged after one frame to the midpoint rule, after 8 to the bound of
// ConvergedTransmittanceMatchesExactOpticalDepth).
TEST_F(ShadowVolumeTest, LightAndMediaChangesRestartTheMean) {
    Scene scene = shadow_scene();
    Sweeper s(ctx(), scene, small_settings());
    for (int i = 0; i < 10; ++i) s.sweep({0.0f, 10.0f, 0.0f}, k_sun);
    const glm::vec3 turned = glm::normalize(k_sun + glm::vec3(0.0f, 0.0f, 0.001f));
    s.sweep({0.0f, 10.0f, 0.0f}, turned);
    EXPECT_EQ(s.volume.accumulated_frames(), 1u);
    Sweeper fresh(ctx(), scene, small_settings());
    fresh.sweep({0.0f, 10.0f, 0.0f}, turned);
    EXPECT_EQ(test::read_optical_depths(ctx(), s.volume.optical_depth()),
              test::read_optical_depths(ctx(), fresh.volume.optical_depth()));

    scene.media.volumes[0].center.x += 3.0f;
    s.set_scene(scene);
    fresh.set_scene(scene);
    s.sweep({0.0f, 10.0f, 0.0f}, turned);
    EXPECT_EQ(s.volume.accumulated_frames(), 1u);
    Sweeper fresh2(ctx(), scene, small_settings());
    fresh2.sweep({0.0f, 10.0f, 0.0f}, turned);
    EXPECT_EQ(test::read_optical_depths(ctx(), s.volume.optical_depth()),
              test::read_optical_depths(ctx(), fresh2.volume.optical_depth()));
    // A camera cut drops the history too.
    s.sweep({0.0f, 10.0f, 0.0f}, turned, false);
    EXPECT_EQ(s.volume.accumulated_frames(), 1u);
}

// A light with no usable direction is not swept (readers take the closed forms); lights
// straight up, straight down and along each axis give a finite basis and a sweep.
TEST_F(ShadowVolumeTest, DegenerateLightsAreHandled) {
    const Scene scene = shadow_scene();
    Sweeper s(ctx(), scene, small_settings(16));
    for (const glm::vec3 light : {glm::vec3(0.0f), glm::vec3(std::nanf(""), 1.0f, 0.0f)}) {
        s.sweep({0.0f, 10.0f, 0.0f}, light);
        EXPECT_FALSE(s.volume.swept());
    }
    for (const glm::vec3 light : {glm::vec3(0, 1, 0), glm::vec3(0, -1, 0), glm::vec3(1, 0, 0),
                                  glm::vec3(0, 0, -1), glm::vec3(0, 0.9999f, 0.0141f)}) {
        s.sweep({0.0f, 10.0f, 0.0f}, light);
        const shd::ShadowVolumeConstants& k = s.volume.constants();
        EXPECT_TRUE(s.volume.swept());
        for (const glm::vec4& a : {k.axis_u, k.axis_v, k.axis_w}) {
            EXPECT_NEAR(glm::length(glm::vec3(a)), 1.0f, 1e-5f);
            EXPECT_TRUE(std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z));
        }
        EXPECT_NEAR(glm::dot(glm::vec3(k.axis_u), glm::vec3(k.axis_w)), 0.0f, 1e-5f);
        EXPECT_NEAR(glm::dot(glm::vec3(k.axis_v), glm::vec3(k.axis_w)), 0.0f, 1e-5f);
        for (float v : test::read_optical_depths(ctx(), s.volume.optical_depth()))
            ASSERT_TRUE(std::isfinite(v));
    }
    // No fog volume in reach: nothing swept, and the closed form alone is read.
    Scene far = scene;
    for (MediumVolume& v : far.media.volumes) v.center += glm::vec3(5000.0f, 0.0f, 0.0f);
    s.set_scene(far);
    s.sweep({0.0f, 10.0f, 0.0f}, k_sun);
    EXPECT_FALSE(s.volume.swept());
}

// Settings a volume cannot use are refused naming the field, at context creation.
TEST_F(ShadowVolumeTest, BadSettingsAreRefused) {
    auto create = [&](ShadowVolumeDesc sv) {
        VolumetricsDesc d;
        d.context = &ctx();
        d.width = 64;
        d.height = 32;
        d.shadow_volume = sv;
        return VolumetricsContext::create(d);
    };
    auto refuses = [&](ShadowVolumeDesc sv, const char* field) {
        try {
            create(sv);
            ADD_FAILURE() << "accepted " << field;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
        }
    };
    refuses({0.0f, 0}, "shadow_volume.range_m");
    refuses({-5.0f, 0}, "shadow_volume.range_m");
    refuses({std::nanf(""), 0}, "shadow_volume.range_m");
    refuses({std::numeric_limits<float>::infinity(), 0}, "shadow_volume.range_m");
    refuses({256.0f, 4}, "shadow_volume.resolution");
    refuses({256.0f, 100000}, "shadow_volume.resolution");
    EXPECT_NO_THROW(create({64.0f, 32}));
}

}  // namespace brume
