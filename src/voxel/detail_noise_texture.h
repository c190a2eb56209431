// The detail noise on the GPU: a KTX2 file (src/voxel/ktx2.h) uploaded through a staging
// buffer into a sampled 3D RGBA8 image, with the sampler it tiles with (linear filtering,
// REPEAT on every axis: the noise is periodic, so the wrap is seamless). Loaded once at
// set-up, not per frame. Destroying (or assigning over) one frees its image and sampler at
// once: the owner keeps it alive while any recorded frame may sample it, or retires it
// through its frames-in-flight ring (core/frame_ring.h) when it replaces it.
#pragma once

#include <string>

#include <vulkan/vulkan.h>

#include "brume/gpu.h"
#include "brume/gpu_resources.h"
#include "voxel/ktx2.h"

namespace brume::voxel {

class DetailNoiseTexture {
public:
    // Reads, validates and uploads `path`; throws brume::Error naming the file on bad input.
    static DetailNoiseTexture load(gpu::Context& context, const std::string& path);
    // Uploads a volume already in memory.
    static DetailNoiseTexture create(gpu::Context& context, const Rgba8Volume& volume);

    DetailNoiseTexture() = default;
    ~DetailNoiseTexture();
    DetailNoiseTexture(DetailNoiseTexture&& other) noexcept;
    DetailNoiseTexture& operator=(DetailNoiseTexture&& other) noexcept;
    DetailNoiseTexture(const DetailNoiseTexture&) = delete;
    DetailNoiseTexture& operator=(const DetailNoiseTexture&) = delete;

    gpu::Image& image() { return image_; }
    // Linear, REPEAT on u, v and w, one level.
    VkSampler sampler() const { return sampler_; }

private:
    void release();
    VkDevice device_ = VK_NULL_HANDLE;
    gpu::Image image_;
    VkSampler sampler_ = VK_NULL_HANDLE;
};

}  // namespace brume::voxel
