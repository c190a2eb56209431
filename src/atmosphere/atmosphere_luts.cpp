#include "atmosphere/atmosphere_luts.h"

#include <algorithm>

#include "atmosphere/atmosphere_params.h"

namespace brume::atmosphere {

namespace {

gpu::Image make_lut(gpu::Context& ctx, const char* name, VkFormat format, gpu::ImageKind kind,
                    std::uint32_t w, std::uint32_t h, std::uint32_t d = 1) {
    gpu::ImageDesc desc;
    desc.name = name;
    desc.format = format;
    desc.kind = kind;
    desc.width = w;
    desc.height = h;
    desc.depth = d;
    return gpu::Image::create(ctx, desc);
}

LutSet make_set(gpu::Context& ctx, int index) {
    const char* names[2][6] = {
        {"atmosphere transmittance A", "atmosphere multiple scattering A", "atmosphere rayleigh A",
         "atmosphere mie A", "atmosphere orders 2+ A", "atmosphere sky irradiance A"},
        {"atmosphere transmittance B", "atmosphere multiple scattering B", "atmosphere rayleigh B",
         "atmosphere mie B", "atmosphere orders 2+ B", "atmosphere sky irradiance B"}};
    LutSet s;
    s.transmittance =
        make_lut(ctx, names[index][0], VK_FORMAT_R32G32B32A32_SFLOAT, gpu::ImageKind::image2d,
                 shd::BR_TRANSMITTANCE_LUT_WIDTH, shd::BR_TRANSMITTANCE_LUT_HEIGHT);
    s.multiple_scattering =
        make_lut(ctx, names[index][1], VK_FORMAT_R32G32B32A32_SFLOAT, gpu::ImageKind::image2d,
                 shd::BR_MULTIPLE_SCATTERING_LUT_SIZE, shd::BR_MULTIPLE_SCATTERING_LUT_SIZE);
    gpu::Image* tables[3] = {&s.rayleigh, &s.mie, &s.multiple};
    for (int k = 0; k < 3; ++k)
        *tables[k] = make_lut(ctx, names[index][2 + k], VK_FORMAT_R16G16B16A16_SFLOAT,
                              gpu::ImageKind::image3d, shd::BR_SCATTERING_LUT_MU_S_SIZE,
                              shd::BR_SCATTERING_LUT_MU_SIZE, shd::BR_SCATTERING_LUT_R_SIZE);
    s.sky_irradiance =
        make_lut(ctx, names[index][5], VK_FORMAT_R32G32B32A32_SFLOAT, gpu::ImageKind::image2d,
                 shd::BR_SKY_IRRADIANCE_LUT_WIDTH, shd::BR_SKY_IRRADIANCE_LUT_HEIGHT);
    return s;
}

}  // namespace

AtmosphereLuts::AtmosphereLuts(gpu::Context& context, const AtmosphereDesc& atmosphere,
                               const SunDesc& sun, const MoonDesc& moon, const LutQuality& quality)
    : context_(context), quality_(quality) {
    params_buffer_ =
        gpu::Buffer::create(context, "atmosphere parameters", sizeof(shd::AtmosphereParams),
                            VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    sets_[0] = make_set(context, 0);
    sets_[1] = make_set(context, 1);
    invalidate(atmosphere, sun, moon);
}

void AtmosphereLuts::invalidate(const AtmosphereDesc& atmosphere, const SunDesc& sun,
                                const MoonDesc& moon) {
    params_ = make_atmosphere_params(atmosphere, sun, moon);
    params_dirty_ = true;
    stage_ = Stage::transmittance;
    next_slice_ = 0;
}

bool AtmosphereLuts::record_update_slice(gpu::Recorder& rec, std::uint32_t max_r_slices) {
    if (stage_ == Stage::done) return true;
    // The back set is built while the front one stays readable; on the very first update
    // there is no front set yet, so build in place.
    LutSet& back = sets_[1 - front_];
    if (params_dirty_) {
        rec.update_buffer(params_buffer_, &params_, sizeof(params_));
        params_dirty_ = false;
    }
    if (stage_ == Stage::transmittance) {
        {
            gpu::ScopedPass pass(rec, "atmosphere transmittance");
            auto& p = context_.pipeline("atmosphere/transmittance");
            rec.dispatch_over(
                p, {{"atmosphere", &params_buffer_}, {"out_transmittance", &back.transmittance}},
                quality_.transmittance_steps,
                {shd::BR_TRANSMITTANCE_LUT_WIDTH, shd::BR_TRANSMITTANCE_LUT_HEIGHT, 1});
        }
        {
            gpu::ScopedPass pass(rec, "atmosphere multiple scattering");
            auto& p = context_.pipeline("atmosphere/multiple_scattering");
            const std::uint32_t push[3] = {quality_.multiple_scattering_zenith,
                                           quality_.multiple_scattering_azimuth,
                                           quality_.multiple_scattering_steps};
            rec.dispatch(p,
                         {{"atmosphere", &params_buffer_},
                          {"transmittance_lut", &back.transmittance},
                          {"out_multiple_scattering", &back.multiple_scattering}},
                         push, sizeof(push),
                         p.groups_for({shd::BR_MULTIPLE_SCATTERING_LUT_SIZE,
                                       shd::BR_MULTIPLE_SCATTERING_LUT_SIZE, 1}));
        }
        stage_ = Stage::scattering;
        next_slice_ = 0;
    }
    if (stage_ == Stage::scattering) {
        auto& p = context_.pipeline("atmosphere/single_scattering");
        const std::uint32_t slab = p.reflection().local_size.z;
        const std::uint32_t total = shd::BR_SCATTERING_LUT_R_SIZE;
        std::uint32_t count = std::min(total - next_slice_, std::max(max_r_slices, slab));
        count = (count + slab - 1) / slab * slab;  // whole workgroups of r-slices
        gpu::ScopedPass pass(rec, "atmosphere single scattering");
        const std::uint32_t push[3] = {next_slice_, quality_.single_scattering_steps,
                                       quality_.single_scattering_azimuths};
        glm::uvec3 groups =
            p.groups_for({shd::BR_SCATTERING_LUT_MU_S_SIZE, shd::BR_SCATTERING_LUT_MU_SIZE, count});
        rec.dispatch(p,
                     {{"atmosphere", &params_buffer_},
                      {"transmittance_lut", &back.transmittance},
                      {"out_rayleigh", &back.rayleigh},
                      {"out_mie", &back.mie},
                      {"multiple_scattering_lut", &back.multiple_scattering},
                      {"out_multiple", &back.multiple}},
                     push, sizeof(push), groups);
        next_slice_ = std::min(total, next_slice_ + count);
    }
    if (stage_ == Stage::scattering && next_slice_ >= shd::BR_SCATTERING_LUT_R_SIZE) {
        // The irradiance integrates the finished 3D tables, then the set is complete.
        gpu::ScopedPass pass(rec, "atmosphere sky irradiance");
        auto& p = context_.pipeline("atmosphere/sky_irradiance");
        // (The shader's transmittance_lut is unused by the irradiance, so the SPIR-V does
        // not declare it and it is not bound.)
        rec.dispatch_over(p,
                          {{"atmosphere", &params_buffer_},
                           {"rayleigh_lut", &back.rayleigh},
                           {"mie_lut", &back.mie},
                           {"multiple_lut", &back.multiple},
                           {"out_irradiance", &back.sky_irradiance}},
                          quality_.sky_irradiance_azimuths,
                          {shd::BR_SKY_IRRADIANCE_LUT_WIDTH, shd::BR_SKY_IRRADIANCE_LUT_HEIGHT, 1});
        front_ = 1 - front_;
        stage_ = Stage::done;
    }
    return stage_ == Stage::done;
}

}  // namespace brume::atmosphere
