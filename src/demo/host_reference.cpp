#include "demo/host_reference.h"

#include <tbb/parallel_for.h>

namespace brume {

namespace {
template <class Fn>
void for_each_row(std::uint32_t rows, Fn&& fn) {
    tbb::parallel_for(std::uint32_t(0), rows, [&](std::uint32_t y) { fn(y); });
}
}  // namespace

namespace shd {
float HostCpuEvaluator::br_shadow_volume_fetch(vec3 uvw) const {
    if (!shadow_texels) return 0.0f;
    const ivec3 n(int(shadow_volume.size.x), int(shadow_volume.size.y), int(shadow_volume.size.z));
    const vec3 p = clamp(uvw * vec3(n) - vec3(0.5f), vec3(0.0f), vec3(n - ivec3(1)));
    const ivec3 p0 = ivec3(p);
    const ivec3 p1 = min(p0 + ivec3(1), n - ivec3(1));
    const vec3 f = p - vec3(p0);
    auto at = [&](int x, int y, int z) {
        return (*shadow_texels)[(std::size_t(z) * std::size_t(n.y) + std::size_t(y)) *
                                    std::size_t(n.x) +
                                std::size_t(x)];
    };
    auto row = [&](int y, int z) { return mix(at(p0.x, y, z), at(p1.x, y, z), f.x); };
    return mix(mix(row(p0.y, p0.z), row(p1.y, p0.z), f.y),
               mix(row(p0.y, p1.z), row(p1.y, p1.z), f.y), f.z);
}
}  // namespace shd

CpuGBuffer reference_gbuffer(const HostSceneData& data, const shd::HostFrameConstants& frame) {
    CpuGBuffer g;
    g.width = static_cast<std::uint32_t>(frame.resolution.x);
    g.height = static_cast<std::uint32_t>(frame.resolution.y);
    const std::size_t n = std::size_t(g.width) * g.height;
    g.depth.resize(n);
    g.normal.resize(n);
    g.albedo.resize(n);
    g.motion.resize(n);
    for_each_row(g.height, [&](std::uint32_t y) {
        shd::HostCpuEvaluator e;
        e.frame = frame;
        e.data = &data;
        for (std::uint32_t x = 0; x < g.width; ++x) {
            glm::vec3 origin, dir;
            e.camera_ray(glm::vec2(x, y), origin, dir);
            const shd::GBufferSample s = e.gbuffer_sample(origin, dir);
            const glm::vec4 world =
                s.t < 0.0f ? glm::vec4(dir, 0.0f) : glm::vec4(origin + dir * s.t, 1.0f);
            const std::size_t i = std::size_t(y) * g.width + x;
            g.depth[i] = e.device_depth_from_t(s.t, dir);
            g.normal[i] = glm::vec4(s.normal, 0.0f);
            g.albedo[i] = glm::vec4(s.albedo, 1.0f);
            g.motion[i] = e.motion_vector(world);
        }
    });
    return g;
}

std::vector<float> reference_shadow_cascades(const HostSceneData& data,
                                             const shd::HostFrameConstants& frame) {
    const auto res = static_cast<std::uint32_t>(frame.cascade_params.x);
    std::vector<float> out(std::size_t(res) * res * shd::BR_CASCADE_COUNT);
    for_each_row(res * shd::BR_CASCADE_COUNT, [&](std::uint32_t row) {
        shd::HostCpuEvaluator e;
        e.frame = frame;
        e.data = &data;
        const std::uint32_t layer = row / res, y = row % res;
        for (std::uint32_t x = 0; x < res; ++x)
            out[std::size_t(row) * res + x] =
                e.cascade_texel_height(layer, glm::ivec2(int(x), int(y)));
    });
    return out;
}

std::vector<glm::vec4> reference_lighting(
    const HostSceneData& data, const shd::HostFrameConstants& frame,
    const std::vector<float>& depth, const std::vector<glm::vec4>& normal,
    const std::vector<glm::vec4>& albedo, const std::vector<float>& cascades,
    const shd::ShadowVolumeConstants& shadow_volume, const std::vector<float>* shadow_texels) {
    const auto w = static_cast<std::uint32_t>(frame.resolution.x);
    const auto h = static_cast<std::uint32_t>(frame.resolution.y);
    std::vector<glm::vec4> out(std::size_t(w) * h);
    for_each_row(h, [&](std::uint32_t y) {
        shd::HostCpuEvaluator e;
        e.frame = frame;
        e.data = &data;
        e.cascade_texels = &cascades;
        e.shadow_volume = shadow_volume;
        e.shadow_texels = shadow_texels;
        for (std::uint32_t x = 0; x < w; ++x) {
            const std::size_t i = std::size_t(y) * w + x;
            glm::vec3 origin, dir;
            e.camera_ray(glm::vec2(x, y), origin, dir);
            glm::vec3 color = e.background_radiance(dir);
            if (depth[i] > 0.0f) {
                const float view_depth = frame.camera_position.w / depth[i];
                const glm::vec3 p =
                    origin + dir * (view_depth / glm::dot(dir, glm::vec3(frame.camera_forward)));
                color = e.shade_surface(p, glm::vec3(normal[i]), glm::vec3(albedo[i]), view_depth);
            }
            out[i] = glm::vec4(color, 1.0f);
        }
    });
    return out;
}

}  // namespace brume
