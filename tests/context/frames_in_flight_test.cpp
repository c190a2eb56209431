// A game's frame loop: three frames in flight, and every frame new fog volumes, new
// density textures (of changing sizes, so the pool is reallocated), new lights and a moving
// camera. Nothing a frame in flight uses may be freed or overwritten (the validation layer,
// synchronization validation included, reports any hazard; ASan any use after free) and
// memory must stay flat.
#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "brume/volumetrics.h"
#include "context/volumetrics_state.h"
#include "support/gpu_fixture.h"

namespace brume {
namespace {

class FramesInFlight : public test::GpuTest {};

std::uint64_t total_bytes(const gpu::Context& ctx) {
    std::uint64_t bytes = 0;
    for (const auto& r : ctx.memory_report()) bytes += r.bytes;
    return bytes;
}

std::shared_ptr<const DensityTexture> texture(std::uint32_t side, std::uint32_t seed) {
    auto t = std::make_shared<DensityTexture>();
    t->dims = glm::uvec3(side);
    t->texels.resize(std::size_t(side) * side * side);
    for (std::size_t i = 0; i < t->texels.size(); ++i)
        t->texels[i] = std::uint8_t((i * 37u + seed * 101u) & 0xFFu);
    return t;
}

TEST_F(FramesInFlight, ThreeFramesOfChangingMediaKeepMemoryFlatAndRaceFree) {
    constexpr std::uint32_t w = 32, h = 18, frames = 100, in_flight = 3;
    gpu::Context& gpu = ctx();
    VkDevice device = gpu.device();

    VolumetricsDesc desc;
    desc.context = &gpu;
    desc.quality = Quality::low;
    desc.width = w;
    desc.height = h;
    desc.depth_convention = DepthConvention::reverse_z_infinite;
    desc.depth_format = VK_FORMAT_R32_SFLOAT;
    desc.frames_in_flight = in_flight;
    auto volumetrics = VolumetricsContext::create(desc);

    gpu::ImageDesc id;
    id.name = "engine depth";
    id.format = VK_FORMAT_R32_SFLOAT;
    id.width = w;
    id.height = h;
    gpu::Image depth = gpu::Image::create(gpu, id);
    std::vector<float> depths(std::size_t(w) * h);
    for (std::size_t i = 0; i < depths.size(); ++i)
        depths[i] = i % 3 == 0 ? 0.0f : 0.1f / (5.0f + float(i % 17));
    gpu::upload_image(gpu, depth, gpu::as_bytes_of(depths));
    id.name = "engine colour";
    id.format = VK_FORMAT_R16G16B16A16_SFLOAT;
    gpu::Image color = gpu::Image::create(gpu, id);

    // The engine's side: a command buffer and a fence per frame in flight.
    VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pool_info.queueFamilyIndex = gpu.queue_family();
    VkCommandPool pool = VK_NULL_HANDLE;
    ASSERT_EQ(vkCreateCommandPool(device, &pool_info, nullptr, &pool), VK_SUCCESS);
    std::array<VkCommandBuffer, in_flight> cmds{};
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = pool;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = in_flight;
    ASSERT_EQ(vkAllocateCommandBuffers(device, &alloc, cmds.data()), VK_SUCCESS);
    std::array<VkFence, in_flight> fences{};
    for (VkFence& f : fences) {
        VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        fi.flags = VK_FENCE_CREATE_SIGNALED_BIT;
        ASSERT_EQ(vkCreateFence(device, &fi, nullptr, &f), VK_SUCCESS);
    }

    std::uint64_t bytes_at_20 = 0, bytes_at_end = 0;
    std::size_t most_retired = 0;
    std::vector<MediumVolume> volumes;
    std::vector<PointLight> lights;
    for (std::uint32_t i = 0; i < frames; ++i) {
        const std::uint32_t slot = i % in_flight;
        // The engine's promise: frame i - in_flight has completed before frame i records.
        ASSERT_EQ(vkWaitForFences(device, 1, &fences[slot], VK_TRUE, UINT64_MAX), VK_SUCCESS);
        ASSERT_EQ(vkResetFences(device, 1, &fences[slot]), VK_SUCCESS);

        // New media every frame: 1-5 volumes, two new textures of 4^3-16^3 texels each.
        const auto a = texture(4u << (i % 3), i), b = texture(4u << ((i + 1) % 3), i + 7);
        volumes.assign(1 + i % 5, MediumVolume{});
        for (std::size_t v = 0; v < volumes.size(); ++v) {
            volumes[v].center = {float(v) * 2.0f - 3.0f, 1.0f, -6.0f - float(i % 7)};
            volumes[v].half_extents = glm::vec3(1.5f);
            volumes[v].sigma_s = glm::vec3(0.3f);
            volumes[v].density_texture.texture = v % 2 ? a : b;
        }
        lights.assign(1 + i % 4, PointLight{});
        for (std::size_t l = 0; l < lights.size(); ++l)
            lights[l].position = {float(l), 2.0f, -4.0f - 0.1f * float(i)};

        VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        ASSERT_EQ(vkResetCommandBuffer(cmds[slot], 0), VK_SUCCESS);
        ASSERT_EQ(vkBeginCommandBuffer(cmds[slot], &begin), VK_SUCCESS);
        const CameraState cam = make_camera({0.1f * float(i), 1.5f, 2.0f}, {0.0f, 1.0f, -10.0f},
                                            60.0f, 0.1f, w, h, halton_jitter(i));
        const CameraState prev =
            make_camera({0.1f * float(i) - 0.1f, 1.5f, 2.0f}, {0.0f, 1.0f, -10.0f}, 60.0f, 0.1f, w,
                        h, halton_jitter(i + 15));
        VolumetricsFrame f;
        f.command_buffer = cmds[slot];
        f.depth = &depth;
        f.color = &color;
        f.camera = {cam.view, cam.proj, cam.jitter_px};
        f.previous_camera = {prev.view, prev.proj, prev.jitter_px};
        f.camera_cut = i == 0;
        f.clock = {double(i) / 30.0, 1.0f / 30.0f, i, i};
        f.point_lights = lights;
        f.media.height_fog.enabled = true;
        f.media.height_fog.density_per_m = 0.01f + 0.001f * float(i % 5);
        f.media.fog_volumes = volumes;
        f.media.sky_luminance = glm::vec3(1000.0f);
        volumetrics->record(f);
        ASSERT_EQ(vkEndCommandBuffer(cmds[slot]), VK_SUCCESS);
        VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
        submit.commandBufferCount = 1;
        submit.pCommandBuffers = &cmds[slot];
        ASSERT_EQ(vkQueueSubmit(gpu.queue(), 1, &submit, fences[slot]), VK_SUCCESS);

        most_retired = std::max(most_retired, volumetrics->state().ring->retired());
        if (i == 20) bytes_at_20 = total_bytes(gpu);
        if (i == frames - 1) bytes_at_end = total_bytes(gpu);
    }
    ASSERT_EQ(vkWaitForFences(device, in_flight, fences.data(), VK_TRUE, UINT64_MAX), VK_SUCCESS);
    for (VkFence f : fences) vkDestroyFence(device, f, nullptr);
    vkDestroyCommandPool(device, pool, nullptr);

    // Every allocation settles within the first three-frame cycle of each size: the staging
    // slots at their largest frame's need, the density pool at the largest set of textures.
    // After that nothing may grow, to the byte.
    EXPECT_EQ(bytes_at_end, bytes_at_20);
    // Retired resources wait at most frames_in_flight frames: a handful, never a backlog.
    EXPECT_LE(most_retired, std::size_t(2 * in_flight));
}

}  // namespace
}  // namespace brume
