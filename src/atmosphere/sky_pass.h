// The sky pass: the sky layer the composite applies over the engine's colour. Every pixel
// its depth marks as sky (0) gets the atmosphere's radiance for the sun and the moon, their
// disks included, from the tables of AtmosphereLuts; opaque pixels get aerial perspective,
// the sun's in-scatter shadowed by the host's sun cascades.
#pragma once

#include "atmosphere/atmosphere_luts.h"
#include "brume/camera.h"
#include "brume/gpu_resources.h"
#include "brume/volumetrics.h"
#include "gpu/recorder.h"
#include "shared/sky_pass.h"

namespace brume::atmosphere {

class SkyPass {
public:
    explicit SkyPass(gpu::Context& context);

    // Aerial-perspective march steps per pixel.
    static constexpr std::uint32_t k_aerial_steps = 32;

    // Constants of one frame: the camera (Brume's view of the engine's), the engine's
    // shadow cascades (shared/sky_pass.h's cascade_matrix), the sun and the moon.
    // sky_steps > 0: sky pixels march the air with that many steps per light
    // (quadratically spaced along rays of up to ~900 km, the exact sun-view azimuth at
    // every point); 0: they read the 3D tables, which hold the mean over azimuths (Elek
    // 2009): three texture reads instead of the march, but wrong towards and away from a
    // low sun (docs/pipeline.md). start_depth_m: the view-axis depth where the pass starts
    // (the froxel volume's far end when it holds the air in front; nearer surfaces then get
    // nothing), else 0.
    static shd::SkyConstants constants(const CameraState& camera, std::uint32_t width,
                                       std::uint32_t height, const ShadowCascades& cascades,
                                       const SunDesc& sun, const MoonDesc& moon,
                                       std::uint32_t sky_steps, float start_depth_m = 0.0f,
                                       float exposure = 1.0f);

    // depth: Brume's R32_SFLOAT reverse-Z (0 = sky); the layer, both R16G16B16A16_SFLOAT and
    // written whole: sky_in_scatter the light added in front of each pixel (pre-exposed; the
    // sky where no surface is), sky_transmittance the transmittance through that air (0 over
    // the sky); cascades: the host's (a 2D array image, sampled); the volumetric shadow
    // volume (shared/shadow_volume.h's constants and its R16F optical depth): the media's
    // shadow on the cascades' light in the air.
    void record(gpu::Recorder& rec, AtmosphereLuts& luts, const shd::SkyConstants& constants,
                gpu::Image& depth, gpu::Image& sky_in_scatter, gpu::Image& sky_transmittance,
                gpu::Image& cascades, gpu::Buffer& shadow_volume, gpu::Image& shadow_optical_depth);

private:
    gpu::Context& context_;
    gpu::Buffer constants_;
};

}  // namespace brume::atmosphere
