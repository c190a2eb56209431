// The atmosphere's shared body on the CPU, reading tables read back from the GPU the way
// the GPU's samplers do (bilinear / trilinear between texel centres, clamped at the edges):
// the same code on the same inputs, for the sky tests.
#pragma once

#include <algorithm>
#include <vector>

#include "atmosphere/atmosphere_luts.h"
#include "io/gpu_readback.h"
#include "io/image.h"
#include "shared/atmosphere.h"
#include "shared/shadow_volume.h"
#include "shared/sky_pass.h"

namespace brume::shd {

// The shared body on the CPU, reading a transmittance table like the GPU's sampler does
// (bilinear between texel centres, clamped at the edges).
struct AtmosphereCpu {
    const io::ImageRGBA32F* transmittance_table = nullptr;
    const io::ImageRGBA32F* multiple_scattering_table = nullptr;
    // The three 3D tables, decoded, with their size.
    const std::vector<float>* rayleigh_table = nullptr;
    const std::vector<float>* mie_table = nullptr;
    const std::vector<float>* multiple_table = nullptr;
    glm::uvec3 table_size{0};

    static vec3 bilinear(const io::ImageRGBA32F& img, vec2 uv) {
        const float w = float(img.width), h = float(img.height);
        const float x = clamp(uv.x * w - 0.5f, 0.0f, w - 1.0f);
        const float y = clamp(uv.y * h - 0.5f, 0.0f, h - 1.0f);
        const auto x0 = std::uint32_t(x), y0 = std::uint32_t(y);
        const std::uint32_t x1 = std::min(x0 + 1, img.width - 1),
                            y1 = std::min(y0 + 1, img.height - 1);
        const float fx = x - float(x0), fy = y - float(y0);
        auto at = [&](std::uint32_t i, std::uint32_t j) {
            const float* p = img.at(i, j);
            return vec3(p[0], p[1], p[2]);
        };
        return mix(mix(at(x0, y0), at(x1, y0), fx), mix(at(x0, y1), at(x1, y1), fx), fy);
    }
    vec3 trilinear(const std::vector<float>& t, vec3 uvw) const {
        const vec3 size = vec3(table_size);
        const vec3 p = clamp(uvw * size - vec3(0.5f), vec3(0.0f), size - vec3(1.0f));
        const uvec3 p0 = uvec3(p);
        const uvec3 p1 = min(p0 + uvec3(1), table_size - uvec3(1));
        const vec3 f = p - vec3(p0);
        auto at = [&](uint x, uint y, uint z) {
            const std::size_t i = ((std::size_t(z) * table_size.y + y) * table_size.x + x) * 4;
            return vec3(t[i], t[i + 1], t[i + 2]);
        };
        const vec3 c00 = mix(at(p0.x, p0.y, p0.z), at(p1.x, p0.y, p0.z), f.x);
        const vec3 c10 = mix(at(p0.x, p1.y, p0.z), at(p1.x, p1.y, p0.z), f.x);
        const vec3 c01 = mix(at(p0.x, p0.y, p1.z), at(p1.x, p0.y, p1.z), f.x);
        const vec3 c11 = mix(at(p0.x, p1.y, p1.z), at(p1.x, p1.y, p1.z), f.x);
        return mix(mix(c00, c10, f.y), mix(c01, c11, f.y), f.z);
    }
    const io::ImageRGBA32F* sky_irradiance_table = nullptr;
    // The sky pass's inputs from the host: its constants and its sun cascades (layer-major).
    SkyConstants sky{};
    const std::vector<float>* cascade_texels = nullptr;
    bool shadows = true;  // false: aerial perspective as if nothing shadowed the air
    float br_cascade_texel(ivec3 t) const {
        const auto res = std::size_t(sky.cascade_params.x);
        return (
            *cascade_texels)[(std::size_t(t.z) * res + std::size_t(t.y)) * res + std::size_t(t.x)];
    }
    vec3 br_multiple_scattering_lut(vec2 uv) const {
        return bilinear(*multiple_scattering_table, uv);
    }
    vec3 br_sky_irradiance_lut(vec2 uv) const { return bilinear(*sky_irradiance_table, uv); }
    void br_scattering_lut(vec3 uvw, vec3& rayleigh, vec3& mie, vec3& multiple) const {
        rayleigh = trilinear(*rayleigh_table, uvw);
        mie = trilinear(*mie_table, uvw);
        multiple = trilinear(*multiple_table, uvw);
    }

    vec3 br_transmittance_lut(vec2 uv) const {
        const float w = float(transmittance_table->width), h = float(transmittance_table->height);
        const float x = clamp(uv.x * w - 0.5f, 0.0f, w - 1.0f);
        const float y = clamp(uv.y * h - 0.5f, 0.0f, h - 1.0f);
        const auto x0 = std::uint32_t(x), y0 = std::uint32_t(y);
        const std::uint32_t x1 = std::min(x0 + 1, transmittance_table->width - 1);
        const std::uint32_t y1 = std::min(y0 + 1, transmittance_table->height - 1);
        const float fx = x - float(x0), fy = y - float(y0);
        auto at = [&](std::uint32_t i, std::uint32_t j) {
            const float* p = transmittance_table->at(i, j);
            return vec3(p[0], p[1], p[2]);
        };
        return mix(mix(at(x0, y0), at(x1, y0), fx), mix(at(x0, y1), at(x1, y1), fx), fy);
    }

#include "shared/sky_pass_body.h"
    // The volumetric shadow volume as sky.comp reads it: by default none (origin.w = 0) and
    // no height fog, which leaves the light unshadowed by media.
    ShadowVolumeConstants shadow_volume{};
    float br_shadow_volume_fetch(vec3) const {
        return 0.0f;
    }
#include "shared/shadow_volume_sample_body.h"
    float br_light_visibility(vec3 p) {
        if (!shadows) return 1.0f;
        const float v = sky_cascade_visibility(p);
        return v > 0.0f ? v * shadow_volume_transmittance(shadow_volume, p) : 0.0f;
    }
#define BR_ATMOSPHERE_MULTIPLE_SCATTERING_LUT
#define BR_ATMOSPHERE_SCATTERING_LUT
#define BR_ATMOSPHERE_AERIAL_PERSPECTIVE
#include "shared/atmosphere_lut_body.h"
#undef BR_ATMOSPHERE_MULTIPLE_SCATTERING_LUT
#undef BR_ATMOSPHERE_SCATTERING_LUT
#undef BR_ATMOSPHERE_AERIAL_PERSPECTIVE
};

// The tables of a GPU LutSet read back once, and handed to an AtmosphereCpu.
struct GpuAtmosphereTables {
    io::ImageRGBA32F transmittance, multiple_scattering, sky_irradiance;
    std::vector<float> rayleigh, mie, multiple;  // the 3D tables, 4 floats per texel

    GpuAtmosphereTables(gpu::Context& ctx, atmosphere::LutSet& set) {
        transmittance = io::read_image_rgba(ctx, set.transmittance);
        multiple_scattering = io::read_image_rgba(ctx, set.multiple_scattering);
        sky_irradiance = io::read_image_rgba(ctx, set.sky_irradiance);
        const std::size_t n = std::size_t(BR_SCATTERING_LUT_MU_S_SIZE) * BR_SCATTERING_LUT_MU_SIZE *
                              BR_SCATTERING_LUT_R_SIZE;
        auto decode3d = [&](gpu::Image& image) {
            return io::decode_texels(VK_FORMAT_R16G16B16A16_SFLOAT, gpu::readback_image(ctx, image),
                                     n);
        };
        rayleigh = decode3d(set.rayleigh);
        mie = decode3d(set.mie);
        multiple = decode3d(set.multiple);
    }
    void attach(AtmosphereCpu& cpu) const {
        cpu.transmittance_table = &transmittance;
        cpu.multiple_scattering_table = &multiple_scattering;
        cpu.sky_irradiance_table = &sky_irradiance;
        cpu.rayleigh_table = &rayleigh;
        cpu.mie_table = &mie;
        cpu.multiple_table = &multiple;
        cpu.table_size =
            uvec3(BR_SCATTERING_LUT_MU_S_SIZE, BR_SCATTERING_LUT_MU_SIZE, BR_SCATTERING_LUT_R_SIZE);
    }
};

}  // namespace brume::shd
