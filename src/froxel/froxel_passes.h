// The froxel volume's passes, one file each, recorded by FroxelVolume::record in order.
#pragma once

#include "atmosphere/atmosphere_luts.h"
#include "gpu/recorder.h"

namespace brume::froxel {

// What the passes bind: the volume's buffers and images of this frame.
struct FroxelPassResources {
    gpu::Buffer& constants;  // FroxelConstants
    gpu::Buffer& sky;        // SkyConstants: directional lights and the host's cascades
    gpu::Buffer& volumes;
    gpu::Buffer& lights;
    gpu::Buffer& bins;         // culling: per bin (offset, count)
    gpu::Buffer& bin_entries;  // volume indices
    gpu::Buffer& density;      // the density textures' texels, 4 per word
    gpu::Image& column_depth;  // 2D: farthest depth per column
    gpu::Image& froxel_depth;  // 2D: dilated
    gpu::Image& media;         // this frame's populate output
    gpu::Image& radiance;
    gpu::Image& prev_media;  // last frame's, the history
    gpu::Image& prev_radiance;
    gpu::Image& prev_phase;
    gpu::Image& phase;
    gpu::Image& scatter;     // in-scatter, then integrated light
    gpu::Image& extinction;  // extinction, then transmittance
    glm::uvec3 grid;
};

void record_froxel_depth_pass(gpu::Recorder& rec, FroxelPassResources& r, gpu::Image& scene_depth);
void record_populate_pass(gpu::Recorder& rec, FroxelPassResources& r, gpu::Image& cascades,
                          gpu::Buffer& shadow_volume, gpu::Image& shadow_optical_depth,
                          gpu::Image& ground_fog_field);
void record_in_scatter_pass(gpu::Recorder& rec, FroxelPassResources& r,
                            atmosphere::AtmosphereLuts* atmosphere);
void record_integrate_pass(gpu::Recorder& rec, FroxelPassResources& r);
void record_apply_pass(gpu::Recorder& rec, FroxelPassResources& r, gpu::Image& scene_depth,
                       gpu::Image& cascades, gpu::Image& fog_in_scatter,
                       gpu::Image& fog_transmittance, std::uint32_t width, std::uint32_t height,
                       atmosphere::AtmosphereLuts* atmosphere);

}  // namespace brume::froxel
