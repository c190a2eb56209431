// The one light definition every feature shares: a point light in the GPU's layout
// (shared/host_scene.h's GpuPointLight), the same for the demo host's surfaces and the fog.
#pragma once

#include "brume/scene.h"
#include "shared/host_scene.h"

namespace brume::core {

inline shd::GpuPointLight gpu_point_light(const PointLight& l) {
    shd::GpuPointLight g{};
    g.position_range = glm::vec4(l.position, l.range_m);
    g.intensity = glm::vec4(l.color * l.intensity_cd, l.shadows ? 1.0f : 0.0f);
    return g;
}

}  // namespace brume::core
