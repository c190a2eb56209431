// The volumetrics context as an engine meets it: its depth conventions against their
// closed forms, the same picture through another convention and a separate output, and
// frames it must refuse, each naming the field.
#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "brume/error.h"
#include "brume/host_scene.h"
#include "brume/volumetrics.h"
#include "context/volumetrics_state.h"
#include "core/view.h"
#include "demo/host_state.h"
#include "io/gpu_readback.h"
#include "io/image_io.h"
#include "scene/scene_file.h"
#include "support/gpu_fixture.h"
#include "support/test_files.h"

namespace brume {
namespace {

using ::testing::HasSubstr;

constexpr float k_near = 0.1f, k_far = 100000.0f;

// Vulkan-clip projections of one frustum in each convention (y down, depth in [0, 1]).
glm::mat4 projection(DepthConvention convention, float fov_y = 1.0f, float aspect = 16.0f / 9.0f) {
    glm::mat4 p = reverse_z_infinite_perspective(fov_y, aspect, k_near);
    const float n = k_near, f = k_far;
    switch (convention) {
        case DepthConvention::reverse_z_infinite:
            break;
        case DepthConvention::reverse_z_finite:
            p[2][2] = n / (f - n);
            p[3][2] = n * f / (f - n);
            break;
        case DepthConvention::forward_z:
            p[2][2] = f / (n - f);
            p[3][2] = n * f / (n - f);
            break;
    }
    return p;
}

// Device depth of view depth z under projection p (its closed form: (a (-z) + b) / z).
float device_depth(const glm::mat4& p, float z) {
    const glm::vec4 clip = p * glm::vec4(0.0f, 0.0f, -z, 1.0f);
    return clip.z / clip.w;
}

TEST(DepthConvention, EveryConventionMapsToBrumesDepthAsItsClosedForm) {
    for (DepthConvention c : {DepthConvention::reverse_z_infinite,
                              DepthConvention::reverse_z_finite, DepthConvention::forward_z}) {
        const glm::mat4 p = projection(c);
        const core::PerspectiveDepth d = core::check_projection(p, c, "camera");
        EXPECT_NEAR(d.near_m, k_near, 1e-6f * k_near) << core::to_string(c);
        const shd::DepthConversion conv = core::depth_conversion(d, c, 4, 4);
        // The clear value is "no surface" in every convention.
        const float clear = c == DepthConvention::forward_z ? 1.0f : 0.0f;
        EXPECT_EQ(shd::brume_depth_from_host(conv, clear), 0.0f) << core::to_string(c);
        for (float z : {0.1f, 0.5f, 3.0f, 40.0f, 700.0f, 9000.0f}) {
            const float got = shd::brume_depth_from_host(conv, device_depth(p, z));
            const float want = k_near / z;
            // Forward-Z loses digits where d nears 1: the map computes 1 - d ~ n / z, and d
            // (three roundings to make it) and the map (two) each err by at most half an ulp
            // of 1 (1.2e-7): 2.4e-7 absolute, 2.4e-7 z / n relative (2% at 9 km with n = 10
            // cm: forward-Z's own precision). Reverse-Z keeps a few ulps everywhere.
            const float tol =
                c == DepthConvention::forward_z ? 2.4e-7f * z / k_near + 1e-6f : 4e-7f;
            EXPECT_NEAR(got / want, 1.0f, tol) << core::to_string(c) << " at " << z << " m";
        }
    }
    // Reverse-Z infinite passes through bit for bit: the demo host's depth is Brume's own.
    const core::PerspectiveDepth d = core::check_projection(
        projection(DepthConvention::reverse_z_infinite), DepthConvention::reverse_z_infinite, "c");
    const shd::DepthConversion conv =
        core::depth_conversion(d, DepthConvention::reverse_z_infinite, 4, 4);
    EXPECT_EQ(conv.params.x, 1.0f);
    EXPECT_EQ(conv.params.y, 0.0f);
}

TEST(DepthConvention, AProjectionOfAnotherConventionIsRefusedNamingBoth) {
    const std::string m = test::error_message_of([] {
        core::check_projection(projection(DepthConvention::forward_z),
                               DepthConvention::reverse_z_infinite, "frame.camera");
    });
    EXPECT_THAT(m, HasSubstr("frame.camera.projection"));
    EXPECT_THAT(m, HasSubstr("reverse_z_infinite"));
    EXPECT_THAT(m, HasSubstr("forward_z"));
    glm::mat4 ortho(1.0f);
    EXPECT_THAT(test::error_message_of(
                    [&] { core::check_projection(ortho, DepthConvention::forward_z, "cam"); }),
                HasSubstr("not a perspective projection"));
    glm::mat4 up = projection(DepthConvention::forward_z);
    up[1][1] = -up[1][1];
    EXPECT_THAT(test::error_message_of(
                    [&] { core::check_projection(up, DepthConvention::forward_z, "cam"); }),
                HasSubstr("y points up"));
    glm::mat4 singular = projection(DepthConvention::forward_z);
    singular[0][0] = 0.0f;
    EXPECT_THAT(test::error_message_of(
                    [&] { core::check_projection(singular, DepthConvention::forward_z, "cam"); }),
                HasSubstr("singular"));
    glm::mat4 nan = projection(DepthConvention::forward_z);
    nan[3][2] = NAN;
    EXPECT_THAT(test::error_message_of(
                    [&] { core::check_projection(nan, DepthConvention::forward_z, "cam"); }),
                HasSubstr("not finite"));
}

TEST(View, TheCameraFromMatricesIsTheCameraThatMadeThem) {
    const CameraState a =
        make_camera({3.0f, 2.0f, 9.0f}, {0.0f, 1.0f, 0.0f}, 50.0f, 0.1f, 64, 36, {0.25f, -0.375f});
    const CameraState b = core::camera_from_matrices(
        {a.view, a.proj, a.jitter_px}, DepthConvention::reverse_z_infinite, 64, 36, "camera");
    EXPECT_LT(glm::length(b.position - a.position), 1e-5f);
    EXPECT_LT(glm::length(b.forward - a.forward), 1e-6f);
    EXPECT_NEAR(b.fov_y_rad, a.fov_y_rad, 1e-6f);
    EXPECT_NEAR(b.aspect, a.aspect, 1e-6f);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) {
            EXPECT_EQ(b.view_proj[c][r], a.view_proj[c][r]);
            EXPECT_EQ(b.view_proj_jittered[c][r], a.view_proj_jittered[c][r]);
        }
}

class VolumetricsContextTest : public test::GpuTest {
protected:
    static gpu::Image image(gpu::Context& ctx, const char* name, VkFormat format, std::uint32_t w,
                            std::uint32_t h, VkImageUsageFlags usage) {
        gpu::ImageDesc d;
        d.name = name;
        d.format = format;
        d.width = w;
        d.height = h;
        d.usage = usage;
        return gpu::Image::create(ctx, d);
    }
};

// The demo host renders a foggy, sunlit scene in Brume's own convention. The same depth as
// forward-Z D32 and the host's lit colour (volumetrics off) through a second context
// created for forward-Z with a separate output must give the same picture.
TEST_F(VolumetricsContextTest, ForwardZAndASeparateOutputGiveTheHostsPicture) {
    constexpr std::uint32_t w = 64, h = 36;
    // The demo scene: terrain, a house, height fog, a fog sphere, the atmosphere, a lamp.
    Scene scene = scene::default_scene();
    scene.quality = Quality::low;
    // The fog volumes' shadows on the surfaces come with the froxel volume's media, which the
    // bare host has not: the shadow volume is off in all three, so that the surfaces are lit
    // alike (tests/shadow/ covers it).
    HostScene full(ctx(), scene, w, h);
    full.set_volumetric_shadow(false);
    test::submit_and_wait([&](VkCommandBuffer cmd) { full.record_frame(cmd, 0, nullptr); });
    const io::ImageRGBA32F want = test::read_radiance(full);

    HostScene bare(ctx(), scene, w, h);
    bare.set_volumetric_shadow(false);
    bare.set_sky_pass(false);
    bare.set_froxel_fog(false);
    test::submit_and_wait([&](VkCommandBuffer cmd) { bare.record_frame(cmd, 0, nullptr); });
    const io::ImageR32F reverse = io::read_image_channel(ctx(), bare.depth());

    // The engine's depth: forward-Z, D32, far plane 100 km.
    const CameraState& cam = bare.camera();
    glm::mat4 proj = cam.proj;
    proj[2][2] = k_far / (cam.near_m - k_far);
    proj[3][2] = cam.near_m * k_far / (cam.near_m - k_far);
    std::vector<float> forward(reverse.pixels.size());
    for (std::size_t i = 0; i < forward.size(); ++i)
        forward[i] =
            reverse.pixels[i] > 0.0f ? device_depth(proj, cam.near_m / reverse.pixels[i]) : 1.0f;
    gpu::Image depth = image(ctx(), "engine depth", VK_FORMAT_D32_SFLOAT, w, h,
                             VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
    gpu::upload_image(ctx(), depth, gpu::as_bytes_of(forward));
    gpu::Image output = image(ctx(), "engine output", VK_FORMAT_R16G16B16A16_SFLOAT, w, h,
                              VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    const io::ImageRGBA32F lit = test::read_radiance(bare);

    VolumetricsDesc desc;
    desc.context = &ctx();
    desc.quality = scene.quality;
    desc.width = w;
    desc.height = h;
    desc.depth_convention = DepthConvention::forward_z;
    desc.depth_format = VK_FORMAT_D32_SFLOAT;
    desc.color_output = ColorOutput::separate;
    auto volumetrics = VolumetricsContext::create(desc);
    VolumetricsOptions options;
    options.volumetric_shadow = false;
    volumetrics->set_options(options);
    VolumetricsFrame f;
    f.depth = &depth;
    f.color = &bare.color();
    f.output = &output;
    f.camera = {cam.view, proj, cam.jitter_px};
    f.camera_cut = true;
    f.exposure = f.previous_exposure = io::exposure_scale_from_ev100(scene.camera.exposure_ev100);
    fill_scene_frame(scene, scene.media.volumes, f);
    f.cascades = bare.state().shadow_cascades;
    test::submit_and_wait([&](VkCommandBuffer cmd) {
        f.command_buffer = cmd;
        volumetrics->record(f);
    });
    // The output is pre-exposed like the engine's colour.
    io::ImageRGBA32F got = io::read_image_rgba(ctx(), output);
    for (std::size_t i = 0; i < got.pixels.size(); ++i)
        if (i % 4 != 3) got.pixels[i] /= f.exposure;
    const io::ImageRGBA32F untouched = test::read_radiance(bare);

    std::size_t surfaces = 0;
    for (float d : reverse.pixels) surfaces += d > 0.0f ? 1 : 0;
    ASSERT_GT(surfaces, reverse.pixels.size() / 4)
        << "the view must hold surfaces, or depth is not tested";
    double worst = 0.0, sum = 0.0, fog = 0.0;
    for (std::uint32_t y = 0; y < h; ++y)
        for (std::uint32_t x = 0; x < w; ++x) {
            for (int c = 0; c < 4; ++c)
                ASSERT_EQ(untouched.at(x, y)[c], lit.at(x, y)[c])
                    << "separate output: the engine's colour is only read";
            for (int c = 0; c < 3; ++c) {
                const double a = got.at(x, y)[c], b = want.at(x, y)[c];
                const double rel = std::abs(a - b) / std::max(std::abs(b), 1e-3);
                worst = std::max(worst, rel);
                sum += rel;
                fog += std::abs(b - lit.at(x, y)[c]) / std::max(std::abs(b), 1e-3);
            }
        }
    const double mean = sum / (3.0 * w * h);
    std::printf(
        "forward-Z vs the host: worst %.2e, mean %.2e relative (the fog and sky change the lit "
        "colour by %.2f)\n",
        worst, mean, fog / (3.0 * w * h));
    // The pictures differ by the forward-Z depth's rounding alone (relative view depth
    // error 2.4e-7 z / n, under 1e-3 at the scene's few hundred metres) and the near plane
    // read back from the projection (an ulp): a colour may land one half-float step
    // (2^-10 relative) away, so at most two steps anywhere and a mean far below one
    // (measured: worst 9.6e-4, mean 7.5e-6; a 1% depth error gives 1.2e-2 and 7.6e-4).
    EXPECT_LT(worst, 2e-3);
    EXPECT_LT(mean, 1e-4);
    // Measured 0.033: the demo scene's 8 m scale-height fog along each pixel's own ray (at
    // 64 x 36 and quality low the froxel columns alone, 4 x 3 of them, overstated it: 0.06).
    EXPECT_GT(fog / (3.0 * w * h), 0.02)
        << "the scene must have visible fog and sky, or this test shows nothing";
}

class VolumetricsFrameCheck : public VolumetricsContextTest {
protected:
    static constexpr std::uint32_t w = 16, h = 8;
    void SetUp() override {
        VolumetricsContextTest::SetUp();
        depth = image(ctx(), "depth", VK_FORMAT_D32_SFLOAT, w, h,
                      VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
        color =
            image(ctx(), "color", VK_FORMAT_R16G16B16A16_SFLOAT, w, h, VK_IMAGE_USAGE_STORAGE_BIT);
        small = image(ctx(), "small", VK_FORMAT_R16G16B16A16_SFLOAT, w / 2, h,
                      VK_IMAGE_USAGE_STORAGE_BIT);
        VolumetricsDesc desc;
        desc.context = &ctx();
        desc.width = w;
        desc.height = h;
        desc.depth_convention = DepthConvention::forward_z;
        volumetrics = VolumetricsContext::create(desc);
        const CameraState cam =
            make_camera({0.0f, 2.0f, 5.0f}, {0.0f, 0.0f, 0.0f}, 60.0f, k_near, w, h);
        frame.depth = &depth;
        frame.color = &color;
        frame.camera = {
            cam.view, projection(DepthConvention::forward_z, cam.fov_y_rad, cam.aspect), {}};
        frame.media.height_fog.enabled = true;
        frame.media.height_fog.density_per_m = 0.01f;
    }
    // The message of the refusal, which must name `field`.
    void expect_refused(const std::string& field) {
        std::string m;
        test::submit_and_wait([&](VkCommandBuffer cmd) {
            VolumetricsFrame f = frame;
            if (!null_command_buffer) f.command_buffer = cmd;
            m = test::error_message_of([&] { volumetrics->record(f); });
        });
        EXPECT_THAT(m, HasSubstr(field));
    }
    gpu::Image depth, color, small;
    std::unique_ptr<VolumetricsContext> volumetrics;
    VolumetricsFrame frame;
    bool null_command_buffer = false;
};

TEST_F(VolumetricsFrameCheck, MissingOrWrongImagesAreRefusedNamingTheField) {
    frame.depth = nullptr;
    expect_refused("frame.depth: missing");
    frame.depth = &color;
    expect_refused("frame.depth: is R16G16B16A16_SFLOAT, the context was created for D32_SFLOAT");
    frame.depth = &depth;
    frame.color = &small;
    expect_refused("frame.color: is 8x8, the context renders 16x8");
    frame.color = &color;
    frame.output = &small;
    expect_refused("frame.output: set, but the context composites in place");
    frame.output = nullptr;
    null_command_buffer = true;
    expect_refused("frame.command_buffer: missing");
}

TEST_F(VolumetricsFrameCheck, ACameraOrConventionThatCannotBeUsedIsRefused) {
    frame.camera.projection = reverse_z_infinite_perspective(1.0f, 2.0f, k_near);
    expect_refused("frame.camera.projection: the context's depth convention is forward_z");
    frame.camera.projection = projection(DepthConvention::forward_z);
    frame.camera.view[3][0] = NAN;
    expect_refused("frame.camera.view: not finite");
    frame.camera.view = glm::mat4(2.0f);
    frame.camera.view[3][3] = 1.0f;
    expect_refused("frame.camera.view: not a rigid transform");
    frame.camera.view = glm::mat4(1.0f);
    frame.camera.projection[0][0] = 0.0f;
    expect_refused("frame.camera.projection: singular");
}

TEST_F(VolumetricsFrameCheck, CascadesLightsAndMediaThatCannotBeUsedAreRefused) {
    gpu::ImageDesc cd;
    cd.name = "cascades";
    cd.format = VK_FORMAT_D32_SFLOAT;
    cd.kind = gpu::ImageKind::image2d_array;
    cd.width = cd.height = 8;
    cd.layers = 2;
    cd.usage = VK_IMAGE_USAGE_SAMPLED_BIT;
    gpu::Image cascades = gpu::Image::create(ctx(), cd);
    frame.cascades.image = &cascades;
    frame.cascades.count = 3;
    expect_refused("frame.cascades.count: 3 with an image of 2 layers");
    frame.cascades.count = 2;
    frame.cascades.world_to_clip = {glm::mat4(1.0f), glm::mat4(1.0f), glm::mat4(1.0f),
                                    glm::mat4(1.0f)};
    frame.cascades.end_depth_m = {10.0f, 40.0f, 0.0f, 0.0f};
    frame.cascades.world_to_clip[1][2][2] = INFINITY;
    expect_refused("frame.cascades.world_to_clip[1]: not finite");
    frame.cascades.world_to_clip[1] = glm::mat4(0.0f);
    expect_refused("frame.cascades.world_to_clip[1]: singular");
    frame.cascades.world_to_clip[1] = glm::mat4(1.0f);
    frame.cascades.end_depth_m[1] = 5.0f;
    expect_refused("frame.cascades.end_depth_m[1]: must be finite, positive and increasing");
    frame.cascades = {};
    const std::vector<PointLight> lights = {PointLight{}, PointLight{{NAN, 0.0f, 0.0f}}};
    frame.point_lights = lights;
    expect_refused("frame.point_lights[1].position: not finite");
    frame.point_lights = {};
    frame.media.height_fog.albedo = glm::vec3(1.5f);
    expect_refused("frame.media.height_fog.albedo");
    frame.media.height_fog.albedo = glm::vec3(0.5f);
    frame.sun.direction = glm::vec3(0.0f);
    expect_refused("frame.sun.direction");
    frame.sun = {};
    frame.exposure = 0.0f;
    expect_refused("frame.exposure");
}

TEST_F(VolumetricsContextTest, ADescriptionItCannotServeIsRefused) {
    VolumetricsDesc desc;
    EXPECT_THAT(test::error_message_of([&] { VolumetricsContext::create(desc); }),
                HasSubstr("VolumetricsDesc.context"));
    desc.context = &ctx();
    EXPECT_THAT(test::error_message_of([&] { VolumetricsContext::create(desc); }),
                HasSubstr("VolumetricsDesc.width"));
    desc.width = desc.height = 8;
    desc.depth_format = VK_FORMAT_R8G8B8A8_UNORM;
    EXPECT_THAT(test::error_message_of([&] { VolumetricsContext::create(desc); }),
                HasSubstr("VolumetricsDesc.depth_format"));
    desc.depth_format = VK_FORMAT_D32_SFLOAT;
    desc.color_format = VK_FORMAT_B10G11R11_UFLOAT_PACK32;
    EXPECT_THAT(test::error_message_of([&] { VolumetricsContext::create(desc); }),
                HasSubstr("VolumetricsDesc.color_format"));
    desc.color_format = VK_FORMAT_R16G16B16A16_SFLOAT;
    desc.barrier.resolution = 48;
    EXPECT_THAT(test::error_message_of([&] { VolumetricsContext::create(desc); }),
                HasSubstr("VolumetricsDesc.barrier.resolution: 48"));
    desc.barrier.resolution = 128;
    desc.barrier.inside_density = NAN;
    EXPECT_THAT(test::error_message_of([&] { VolumetricsContext::create(desc); }),
                HasSubstr("VolumetricsDesc.barrier.inside_density"));
}

// Gameplay's barrier queries need a barrier field: without a fog world there is none, and
// the request says so rather than answering nothing; an engine's geometry that is not an
// R8 3D volume is refused before anything is recorded.
TEST_F(VolumetricsFrameCheck, BarrierRequestsAndGeometryThatCannotBeUsedAreRefused) {
    const std::vector<glm::vec3> points = {glm::vec3(0.0f)};
    EXPECT_THAT(test::error_message_of([&] { volumetrics->request_barrier_distances(points); }),
                HasSubstr("request_barrier_distances: no barrier field"));
    EXPECT_EQ(volumetrics->barrier_query_status(BarrierTicket{}), BarrierQueryStatus::gone);
    EXPECT_FALSE(volumetrics->take_barrier_distances(BarrierTicket{}).has_value());
    EXPECT_EQ(volumetrics->barrier_field().field, nullptr);
    frame.barrier_geometry.occupancy = &depth;
    expect_refused("frame.barrier_geometry.occupancy: image 'depth' is not a 3D image");
    frame.barrier_geometry.occupancy = nullptr;
}

}  // namespace
}  // namespace brume
