#include "voxel/detail_noise_texture.h"

#include <utility>

#include <fmt/format.h>

#include "brume/error.h"

namespace brume::voxel {

DetailNoiseTexture DetailNoiseTexture::load(gpu::Context& context, const std::string& path) {
    return create(context, read_ktx2(path));
}

DetailNoiseTexture DetailNoiseTexture::create(gpu::Context& context, const Rgba8Volume& volume) {
    if (volume.texels.size() != std::size_t{volume.width} * volume.height * volume.depth * 4)
        throw Error(fmt::format("detail noise: {} bytes for {}x{}x{} RGBA8 texels",
                                volume.texels.size(), volume.width, volume.height, volume.depth));
    DetailNoiseTexture t;
    gpu::ImageDesc desc;
    desc.name = "detail noise";
    desc.format = VK_FORMAT_R8G8B8A8_UNORM;
    desc.kind = gpu::ImageKind::image3d;
    desc.width = volume.width;
    desc.height = volume.height;
    desc.depth = volume.depth;
    desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                 VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    t.image_ = gpu::Image::create(context, desc);
    gpu::upload_image(context, t.image_, std::as_bytes(std::span(volume.texels)));

    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.magFilter = info.minFilter = VK_FILTER_LINEAR;
    info.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    info.addressModeU = info.addressModeV = info.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    info.maxLod = 0.0f;
    if (vkCreateSampler(context.device(), &info, nullptr, &t.sampler_) != VK_SUCCESS)
        throw Error("detail noise: vkCreateSampler failed");
    t.device_ = context.device();
    return t;
}

DetailNoiseTexture::~DetailNoiseTexture() {
    release();
}

DetailNoiseTexture::DetailNoiseTexture(DetailNoiseTexture&& other) noexcept
    : device_(std::exchange(other.device_, VK_NULL_HANDLE)),
      image_(std::move(other.image_)),
      sampler_(std::exchange(other.sampler_, VK_NULL_HANDLE)) {}

DetailNoiseTexture& DetailNoiseTexture::operator=(DetailNoiseTexture&& other) noexcept {
    if (this != &other) {
        release();
        device_ = std::exchange(other.device_, VK_NULL_HANDLE);
        image_ = std::move(other.image_);
        sampler_ = std::exchange(other.sampler_, VK_NULL_HANDLE);
    }
    return *this;
}

void DetailNoiseTexture::release() {
    if (sampler_ != VK_NULL_HANDLE) vkDestroySampler(device_, sampler_, nullptr);
    sampler_ = VK_NULL_HANDLE;
    image_ = gpu::Image();
}

}  // namespace brume::voxel
