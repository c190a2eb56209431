#include "scene/density_texture.h"

#include <fmt/format.h>

#include "brume/error.h"
#include "io/image_io.h"

namespace brume::scene {

std::shared_ptr<const DensityTexture> load_density_texture(const std::string& path,
                                                           std::uint32_t slices,
                                                           const std::string& where) {
    auto fail = [&](const std::string& why) {
        throw Error(fmt::format("{}: {}: {}", where, path, why));
    };
    io::ImageRGBA8 png;
    try {
        png = io::read_png(path);
    } catch (const Error& e) {
        fail(std::string("cannot read the density texture: ") + e.what());
    }
    const std::uint32_t side = SceneLimits::max_density_texture_side;
    if (slices < 2 || slices > side)
        fail(fmt::format("slices must be in [2, {}] (got {})", side, slices));
    if (png.height % slices != 0)
        fail(fmt::format("is {} x {} texels: the height does not divide into {} slices", png.width,
                         png.height, slices));
    const std::uint32_t h = png.height / slices;
    if (png.width < 2 || png.width > side || h < 2 || h > side)
        fail(fmt::format("slices of {} x {} texels: each side must be in [2, {}]", png.width, h,
                         side));
    auto texture = std::make_shared<DensityTexture>();
    texture->dims = glm::uvec3(png.width, h, slices);
    texture->texels.resize(std::size_t(png.width) * png.height);
    for (std::size_t i = 0; i < texture->texels.size(); ++i) {
        const std::uint8_t* p = &png.pixels[i * 4];
        if (p[0] != p[1] || p[0] != p[2])
            fail(fmt::format(
                "texel {} of row {} is coloured ({}, {}, {}): a density texture is greyscale, one "
                "density per texel",
                i % png.width, i / png.width, p[0], p[1], p[2]));
        if (p[3] != 255)
            fail(fmt::format("texel {} of row {} is transparent: a density texture has no alpha",
                             i % png.width, i / png.width));
        // Row y of the image is slice y / h, row y % h of it: x fastest, then y, then z.
        texture->texels[i] = p[0];
    }
    return texture;
}

}  // namespace brume::scene
