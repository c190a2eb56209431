#include "io/gpu_readback.h"

#include <cstring>

#include <Imath/half.h>
#include <fmt/format.h>

#include "brume/error.h"

namespace brume::io {

std::vector<float> decode_texels(VkFormat format, const std::vector<std::byte>& bytes,
                                 std::size_t texel_count) {
    std::vector<float> out(texel_count * 4, 0.0f);
    auto halfs = [&](int channels) {
        for (std::size_t i = 0; i < texel_count; ++i) {
            for (int c = 0; c < channels; ++c) {
                Imath::half h;
                std::uint16_t bits;
                std::memcpy(&bits, bytes.data() + (i * channels + c) * 2, 2);
                h.setBits(bits);
                out[i * 4 + c] = static_cast<float>(h);
            }
            if (channels < 4) out[i * 4 + 3] = 1.0f;
        }
    };
    auto floats = [&](int channels) {
        for (std::size_t i = 0; i < texel_count; ++i) {
            std::memcpy(&out[i * 4], bytes.data() + i * channels * 4, channels * 4);
            if (channels < 4) out[i * 4 + 3] = 1.0f;
        }
    };
    switch (format) {
        case VK_FORMAT_R16G16B16A16_SFLOAT:
            halfs(4);
            break;
        case VK_FORMAT_R16G16_SFLOAT:
            halfs(2);
            break;
        case VK_FORMAT_R16_SFLOAT:
            halfs(1);
            break;
        case VK_FORMAT_R32G32B32A32_SFLOAT:
            floats(4);
            break;
        case VK_FORMAT_R32G32_SFLOAT:
            floats(2);
            break;
        case VK_FORMAT_R32_SFLOAT:
            floats(1);
            break;
        case VK_FORMAT_R8G8B8A8_UNORM:
            for (std::size_t i = 0; i < texel_count * 4; ++i)
                out[i] = static_cast<float>(std::to_integer<std::uint8_t>(bytes[i])) / 255.0f;
            break;
        default:
            throw Error(
                fmt::format("readback: format {} is not decoded", static_cast<int>(format)));
    }
    return out;
}

ImageRGBA32F read_image_rgba(gpu::Context& context, gpu::Image& image) {
    const auto& d = image.desc();
    if (d.kind == gpu::ImageKind::image3d)
        throw Error(fmt::format("readback of '{}': 3D images are read slice by slice", d.name));
    const auto bytes = gpu::readback_image(context, image);
    ImageRGBA32F img;
    img.width = d.width;
    img.height = d.height * d.layers;
    img.pixels = decode_texels(d.format, bytes, img.pixel_count());
    return img;
}

ImageR32F read_image_channel(gpu::Context& context, gpu::Image& image, int channel) {
    const ImageRGBA32F rgba = read_image_rgba(context, image);
    ImageR32F out;
    out.width = rgba.width;
    out.height = rgba.height;
    out.pixels.resize(rgba.pixel_count());
    for (std::size_t i = 0; i < out.pixels.size(); ++i)
        out.pixels[i] = rgba.pixels[i * 4 + channel];
    return out;
}

}  // namespace brume::io
