// Internal state of a HostScene: the scene's data as the GPU sees it (uploaded once), the
// frame's images, and the constants of the current and previous frame.
#pragma once

#include <span>
#include <vector>

#include <memory>

#include "brume/host_scene.h"
#include "brume/volumetrics.h"
#include "gpu/recorder.h"
#include "scene/terrain.h"
#include "shared/host_scene.h"

namespace brume {

// The scene in GPU layout; also what the CPU reference evaluates.
struct HostSceneData {
    scene::Heightfield terrain;  // 1x1 flat field when the scene has no terrain
    std::vector<shd::GpuPrimitive> primitives;
    std::vector<shd::GpuPointLight> lights;
    glm::vec3 terrain_albedo{0.0f};
    bool terrain_enabled = false;
    // Axis-aligned bounds of all geometry, for fitting the shadow cascades.
    glm::vec3 bounds_min{0.0f}, bounds_max{0.0f};
};

HostSceneData make_host_scene_data(const Scene& scene);

// Constants of one frame: camera, sun, sky, terrain, counts, cascades.
shd::HostFrameConstants make_frame_constants(const Scene& scene, const HostSceneData& data,
                                             const HostSettings& settings,
                                             const CameraState& camera, const CameraState& previous,
                                             std::uint32_t width, std::uint32_t height);

// The camera of frame `index`: path pose at index / fps, Halton jitter when enabled.
CameraState camera_for_frame(const Scene& scene, std::uint32_t index, std::uint32_t width,
                             std::uint32_t height);

// The scene's lights and media into a volumetrics frame, as the demo host hands them over
// (`volumes`: the fog volumes of this frame); the images, camera and clock are the caller's.
void fill_scene_frame(const Scene& scene, std::span<const MediumVolume> volumes,
                      VolumetricsFrame& f);

struct HostSceneState {
    gpu::Context* context = nullptr;
    Scene scene;
    HostSettings settings;
    HostSceneData data;
    std::uint32_t width = 0, height = 0;

    gpu::Image terrain_heights;  // r32f
    gpu::Buffer primitive_buffer;
    gpu::Buffer light_buffer;
    gpu::Buffer frame_buffer;  // HostFrameConstants, written in command order each frame

    gpu::Image depth, normal, albedo, motion, cascades, color;
    gpu::Image sun_visibility;  // AOV of the lighting pass

    // Brume's volumetrics, fed by this host exactly as an engine feeds it.
    std::unique_ptr<VolumetricsContext> volumetrics;
    VolumetricsOptions options;
    std::vector<MediumVolume> fog_volumes;  // the list each frame hands the context
    std::uint64_t frame_number = 0;         // recorded frames (the context's ring)
    // Whether the scene has fog or an atmosphere: a froxel volume to hand fog volumes to.
    bool has_froxel_volume = false;
    // The last frame's cascades as the context was given them.
    ShadowCascades shadow_cascades;
    // The geometry voxelised around the camera for the barrier field (R8, the barrier's box),
    // written again when the box moves; its revision tells the context so.
    gpu::Image barrier_occupancy;
    shd::HostOccupancyParams occupancy_params{};
    std::uint64_t occupancy_revision = 0;

    CameraState camera, previous_camera;
    bool has_previous = false;
    shd::HostFrameConstants constants{};
};

}  // namespace brume
