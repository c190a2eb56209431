// The demo host's passes, one file each: G-buffer, shadow cascades, lighting, and the
// geometry voxelised for the barrier field.
// Inputs and outputs of each are listed in docs/pipeline.md.
#pragma once

#include "gpu/recorder.h"
#include "demo/host_state.h"

namespace brume {

// Writes depth, normal, albedo, motion (one view ray per pixel).
void record_gbuffer_pass(gpu::Recorder& rec, HostSceneState& s, gpu::Image& depth);
// Writes the 4 cascade layers of the sun's shadow map (one sun ray per texel).
void record_shadow_cascades_pass(gpu::Recorder& rec, HostSceneState& s);
// Reads the G-buffer and cascades (and under an atmosphere its tables), writes lit HDR
// colour.
void record_lighting_pass(gpu::Recorder& rec, HostSceneState& s, gpu::Image& depth,
                          gpu::Image& color, const AtmosphereTables* atmosphere,
                          const VolumetricShadow& shadow);

// Writes the scene's occupancy around the camera into s.barrier_occupancy (R8, N^3).
void record_barrier_occupancy_pass(gpu::Recorder& rec, HostSceneState& s,
                                   const shd::HostOccupancyParams& params);

}  // namespace brume
