// The soak: a scene with every medium Brume renders (height fog, fog volumes with density
// textures and emission, point lights, the atmosphere, a moving camera) drawn frame after
// frame through the demo host and the volumetrics context, as an engine would, with the
// process's and Brume's own memory sampled along the way. Shared by the soak test and the
// long soak benchmark (bench/soak.cpp).
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "brume/gpu.h"
#include "brume/host_scene.h"
#include "brume/scene.h"
#include "gpu/context_state.h"
#include "scene/scene_file.h"

#if defined(__SANITIZE_ADDRESS__)
// The sanitizer runtime's own count of live heap bytes (GCC ships no header for it).
extern "C" std::size_t __sanitizer_get_current_allocated_bytes();
#define BRUME_SOAK_SANITIZED 1
#else
#define BRUME_SOAK_SANITIZED 0
#endif

namespace brume::soak {

// Under AddressSanitizer the resident size says little about the program: freed memory
// waits in the sanitizer's quarantine and its allocator keeps the pages it hands out. What
// the program holds is the live heap, which the sanitizer counts (0 without it).
inline std::uint64_t live_heap_bytes() {
#if BRUME_SOAK_SANITIZED
    return __sanitizer_get_current_allocated_bytes();
#else
    return 0;
#endif
}

// Resident set size of this process (bytes), from /proc/self/statm.
inline std::uint64_t resident_bytes() {
    std::FILE* f = std::fopen("/proc/self/statm", "r");
    if (f == nullptr) return 0;
    unsigned long long size = 0, resident = 0;
    const int n = std::fscanf(f, "%llu %llu", &size, &resident);
    std::fclose(f);
    return n == 2 ? resident * static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE)) : 0;
}

inline std::uint64_t brume_bytes(const gpu::Context& ctx) {
    std::uint64_t bytes = 0;
    for (const auto& r : ctx.memory_report()) bytes += r.bytes;
    return bytes;
}

inline std::shared_ptr<const DensityTexture> density_texture(std::uint32_t side,
                                                             std::uint32_t seed) {
    auto t = std::make_shared<DensityTexture>();
    t->dims = glm::uvec3(side);
    t->texels.resize(std::size_t(side) * side * side);
    for (std::size_t i = 0; i < t->texels.size(); ++i)
        t->texels[i] = std::uint8_t((i * 37u + seed * 101u) & 0xFFu);
    return t;
}

// The camera flies a loop of 40 s (at 30 fps: 1200 frames) over terrain, past the volumes.
inline Scene soak_scene() {
    Scene scene = scene::parse_scene(R"({
      "brume_scene": 1,
      "camera": {"fov": 70, "fps": 30, "path": [
        {"time": 0,  "position": [-20, 6, 20],  "target": [0, 2, -10]},
        {"time": 10, "position": [20, 9, 20],   "target": [0, 2, -10]},
        {"time": 20, "position": [20, 4, -25],  "target": [0, 2, -5]},
        {"time": 30, "position": [-20, 12, -25], "target": [0, 2, -5]},
        {"time": 40, "position": [-20, 6, 20],  "target": [0, 2, -10]}]},
      "sun": {"direction": [-0.4, 0.6, 0.3], "illuminance": 100000},
      "atmosphere": "earth",
      "lights": [
        {"type": "point", "position": [0, 2, -6], "intensity": 2000, "color": [1, 0.6, 0.3]},
        {"type": "point", "position": [6, 1, -12], "intensity": 500}],
      "geometry": {"terrain": {"resolution": 64, "metres_per_texel": 1.0, "height_min": -2,
                               "height_max": 6}},
      "media": {
        "height_fog": {"density": 0.02, "falloff": 0.15, "albedo": [0.9, 0.9, 0.9]},
        "volumes": [
          {"shape": "box", "center": [0, 2, -8], "half_extents": [3, 2, 3],
           "scattering": [0.2, 0.2, 0.2], "absorption": [0.05, 0.05, 0.05],
           "emission": [50, 20, 5]},
          {"shape": "sphere", "center": [5, 3, -14], "radius": 3,
           "scattering": [0.1, 0.1, 0.1], "absorption": [0.01, 0.01, 0.01]},
          {"shape": "box", "center": [-6, 1, -4], "half_extents": [2, 1, 2],
           "scattering": [0.3, 0.3, 0.3]}]}
    })",
                                     "soak.json", "");
    for (std::size_t v = 0; v < scene.media.volumes.size(); ++v)
        scene.media.volumes[v].density_texture.texture =
            density_texture(8u << (v % 2), std::uint32_t(v));
    return scene;
}

struct Sample {
    std::uint32_t frame;
    std::uint64_t resident_bytes, brume_bytes, live_heap_bytes;
};

struct SoakOptions {
    std::uint32_t width = 32, height = 18, frames = 1000;
    Quality quality = Quality::low;
    // Every frame: new fog volumes (moved, resized, 1-3 of them) with new density textures
    // of changing sizes, so uploads, culling lists and the texture pool change every frame.
    bool change_every_frame = false;
    std::uint32_t sample_every = 50;
};

// Renders the soak and returns the memory samples (frame 0, every sample_every frames, and
// the last). One frame in flight: record, submit, wait, as `brume render` does.
inline std::vector<Sample> run_soak(gpu::Context& ctx, const SoakOptions& o) {
    Scene scene = soak_scene();
    scene.quality = o.quality;
    HostScene host(ctx, scene, o.width, o.height);
    VkDevice device = ctx.device();
    VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pool_info.queueFamilyIndex = ctx.queue_family();
    VkCommandPool pool = VK_NULL_HANDLE;
    gpu::check_vk(vkCreateCommandPool(device, &pool_info, nullptr, &pool), "vkCreateCommandPool");
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = pool;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    gpu::check_vk(vkAllocateCommandBuffers(device, &alloc, &cmd), "vkAllocateCommandBuffers");
    VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence fence = VK_NULL_HANDLE;
    gpu::check_vk(vkCreateFence(device, &fence_info, nullptr, &fence), "vkCreateFence");

    std::vector<Sample> samples;
    std::vector<MediumVolume> volumes = scene.media.volumes;
    for (std::uint32_t f = 0; f < o.frames; ++f) {
        if (o.change_every_frame) {
            volumes.assign(1 + f % 3, scene.media.volumes[0]);
            for (std::size_t v = 0; v < volumes.size(); ++v) {
                volumes[v].center += glm::vec3(float(v) * 3.0f, 0.0f, -0.01f * float(f % 400));
                volumes[v].half_extents = glm::vec3(1.0f + 0.5f * float((f + v) % 4));
                volumes[v].density_texture.texture =
                    density_texture(4u << ((f + v) % 3), f + std::uint32_t(v));
            }
            host.set_fog_volumes(volumes);
        }
        vkResetCommandBuffer(cmd, 0);
        VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
        begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        vkBeginCommandBuffer(cmd, &begin);
        host.record_frame(cmd, f, nullptr);
        gpu::check_vk(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
        VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
        submit.commandBufferCount = 1;
        submit.pCommandBuffers = &cmd;
        gpu::check_vk(vkQueueSubmit(ctx.queue(), 1, &submit, fence), "vkQueueSubmit");
        gpu::check_vk(vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
        vkResetFences(device, 1, &fence);
        if (f % o.sample_every == 0 || f + 1 == o.frames)
            samples.push_back({f, resident_bytes(), brume_bytes(ctx), live_heap_bytes()});
    }
    vkDestroyFence(device, fence, nullptr);
    vkDestroyCommandPool(device, pool, nullptr);
    return samples;
}

}  // namespace brume::soak
