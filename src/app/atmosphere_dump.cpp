#include "app/atmosphere_dump.h"

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "atmosphere/atmosphere_luts.h"
#include "brume/error.h"
#include "gpu/context_state.h"
#include "io/gpu_readback.h"
#include "io/image_io.h"

namespace brume {

namespace {

// A PNG that shows a table's structure whatever its range: scaled so its 99th percentile
// maps to 0.8 before the sRGB curve (no tonemapping curve: the values are not radiance).
io::ImageRGBA8 preview(const io::ImageRGBA32F& img) {
    std::vector<float> values;
    for (std::size_t i = 0; i < img.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c) values.push_back(img.pixels[i * 4 + c]);
    std::sort(values.begin(), values.end());
    const float p99 = values.empty() ? 1.0f : values[values.size() * 99 / 100];
    io::ImageRGBA32F opaque = img;
    for (std::size_t i = 0; i < opaque.pixel_count(); ++i) opaque.pixels[i * 4 + 3] = 1.0f;
    const float scale = p99 > 0.0f ? 0.8f / p99 : 1.0f;
    return io::tonemap_to_srgb8(opaque, scale, io::Tonemap::clamp).image;
}

io::ImageRGBA32F slice(const std::vector<float>& texels, glm::uvec3 size, std::uint32_t z) {
    io::ImageRGBA32F out = io::ImageRGBA32F::make(size.x, size.y);
    const std::size_t offset = std::size_t(z) * size.x * size.y * 4;
    std::copy(texels.begin() + offset, texels.begin() + offset + std::size_t(size.x) * size.y * 4,
              out.pixels.begin());
    return out;
}

// All r-slices side by side, 8 to a row.
io::ImageRGBA32F mosaic(const std::vector<float>& texels, glm::uvec3 size) {
    const std::uint32_t cols = 8, rows = (size.z + cols - 1) / cols;
    io::ImageRGBA32F out = io::ImageRGBA32F::make(size.x * cols, size.y * rows);
    for (std::uint32_t z = 0; z < size.z; ++z) {
        const io::ImageRGBA32F s = slice(texels, size, z);
        for (std::uint32_t y = 0; y < size.y; ++y)
            std::copy_n(s.at(0, y), size.x * 4,
                        out.at((z % cols) * size.x, (z / cols) * size.y + y));
    }
    return out;
}

}  // namespace

std::vector<std::string> dump_atmosphere_luts(gpu::Context& context, const Scene& scene,
                                              const std::string& out_dir) {
    if (!scene.atmosphere.enabled)
        throw Error(
            fmt::format("{}: /atmosphere: the scene has no atmosphere to dump (add "
                        "\"atmosphere\": \"earth\")",
                        scene.source));
    atmosphere::AtmosphereLuts luts(context, scene.atmosphere, scene.sun, scene.moon);
    context.state().immediate([&](VkCommandBuffer cmd) {
        gpu::Recorder rec(context, cmd);
        luts.record_update(rec);
    });
    std::filesystem::create_directories(out_dir);
    const std::filesystem::path dir(out_dir);
    std::vector<std::string> files;
    auto write_2d = [&](const char* name, gpu::Image& image) {
        const io::ImageRGBA32F img = io::read_image_rgba(context, image);
        const auto exr = (dir / fmt::format("{}.exr", name)).string();
        const auto png = (dir / fmt::format("{}.png", name)).string();
        io::write_exr(exr, img, io::ExrChannels::rgb, io::ExrPixelType::float32);
        io::write_png(png, preview(img));
        files.push_back(exr);
        files.push_back(png);
    };
    write_2d("transmittance", luts.current().transmittance);
    write_2d("multiple_scattering", luts.current().multiple_scattering);
    write_2d("sky_irradiance", luts.current().sky_irradiance);
    const glm::uvec3 size(shd::BR_SCATTERING_LUT_MU_S_SIZE, shd::BR_SCATTERING_LUT_MU_SIZE,
                          shd::BR_SCATTERING_LUT_R_SIZE);
    for (auto [name, image] :
         {std::pair<const char*, gpu::Image*>{"rayleigh", &luts.current().rayleigh},
          {"mie", &luts.current().mie},
          {"multiple", &luts.current().multiple}}) {
        const auto bytes = gpu::readback_image(context, *image);
        const auto texels =
            io::decode_texels(image->desc().format, bytes, std::size_t(size.x) * size.y * size.z);
        const auto exr = (dir / fmt::format("{}.exr", name)).string();
        io::write_exr(exr, mosaic(texels, size), io::ExrChannels::rgb, io::ExrPixelType::float32);
        files.push_back(exr);
        // Slices near the ground, at mid height and near the top, like the talk's.
        for (std::uint32_t z : {0u, size.z / 4, size.z / 2, size.z - 1}) {
            const auto png = (dir / fmt::format("{}_r{:02}.png", name, z)).string();
            io::write_png(png, preview(slice(texels, size, z)));
            files.push_back(png);
        }
    }
    return files;
}

}  // namespace brume
