// CPU reference of the demo host's passes: the very functions the shaders run (the shared
// body headers), evaluated in C++ over every pixel / texel. Tests feed each pass the same
// inputs on both sides and compare; nothing here is an approximation of the GPU code.
#pragma once

#include <vector>

#include "demo/host_state.h"
#include "shared/host_scene.h"
#include "shared/shadow_volume.h"

namespace brume::shd {

// The shared bodies, included into a class so that their resource accessors are members.
struct HostCpuEvaluator {
    HostFrameConstants frame{};
    const HostSceneData* data = nullptr;
    const std::vector<float>* cascade_texels = nullptr;  // layer-major, res * res per layer
    // The volumetric shadow volume: its constants (by default none: origin.w = 0 and no
    // height fog, so the light is unshadowed by media) and its texels, x fastest.
    ShadowVolumeConstants shadow_volume{};
    const std::vector<float>* shadow_texels = nullptr;

    float br_terrain_texel(ivec2 t) const {
        return data->terrain.heights_m[std::size_t(t.y) * data->terrain.width + std::size_t(t.x)];
    }
    GpuPrimitive br_primitive(uint i) const { return data->primitives[i]; }
    GpuPointLight br_point_light(uint i) const { return data->lights[i]; }
    float br_cascade_texel(ivec3 t) const {
        const auto res = std::size_t(frame.cascade_params.x);
        return (
            *cascade_texels)[(std::size_t(t.z) * res + std::size_t(t.y)) * res + std::size_t(t.x)];
    }

    // Trilinear between voxel centres, clamped at the edges (the sampler's behaviour).
    float br_shadow_volume_fetch(vec3 uvw) const;
    float br_volumetric_shadow(vec3 p) { return shadow_volume_transmittance(shadow_volume, p); }

#include "shared/shadow_volume_sample_body.h"
#include "shared/scene_sdf_body.h"
#include "shared/host_camera_body.h"
#include "shared/host_lighting_body.h"
};

}  // namespace brume::shd

namespace brume {

struct CpuGBuffer {
    std::uint32_t width = 0, height = 0;
    std::vector<float> depth;
    std::vector<glm::vec4> normal, albedo;
    std::vector<glm::vec2> motion;
};

CpuGBuffer reference_gbuffer(const HostSceneData& data, const shd::HostFrameConstants& frame);
std::vector<float> reference_shadow_cascades(const HostSceneData& data,
                                             const shd::HostFrameConstants& frame);
// Lights a G-buffer (given as inputs, e.g. read back from the GPU) with given cascades.
std::vector<glm::vec4> reference_lighting(const HostSceneData& data,
                                          const shd::HostFrameConstants& frame,
                                          const std::vector<float>& depth,
                                          const std::vector<glm::vec4>& normal,
                                          const std::vector<glm::vec4>& albedo,
                                          const std::vector<float>& cascades,
                                          const shd::ShadowVolumeConstants& shadow_volume = {},
                                          const std::vector<float>* shadow_texels = nullptr);

}  // namespace brume
