// Scene -> GPU layout, and the per-frame constants (camera, cascades).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "brume/error.h"
#include "core/lights.h"
#include "io/image_io.h"
#include "demo/host_state.h"
#include "scene/camera_path.h"

namespace brume {

HostSettings host_settings(Quality quality) {
    // Shadow resolution and ray steps scale together: a ray that stops early leaves holes
    // at grazing angles no matter how fine the shadow map is.
    switch (quality) {
        case Quality::low:
            return {256, 96, 64, 150.0f, 2000.0f};  // cascades: 4 x 256^2
        case Quality::medium:
            return {384, 128, 96, 250.0f, 3000.0f};
        case Quality::high:
            return {512, 192, 128, 400.0f, 4000.0f};
        case Quality::ultra:
            return {1024, 256, 160, 600.0f, 6000.0f};
    }
    return {};
}

HostSceneData make_host_scene_data(const Scene& scene) {
    HostSceneData d;
    const auto& geo = scene.geometry;
    d.terrain_enabled = geo.terrain.enabled;
    if (d.terrain_enabled) {
        d.terrain = scene::build_heightfield(geo.terrain, scene.base_dir, scene.source);
        d.terrain_albedo = geo.terrain.albedo;
        const glm::vec2 extent = glm::vec2(static_cast<float>(d.terrain.width - 1),
                                           static_cast<float>(d.terrain.height - 1)) *
                                 d.terrain.metres_per_texel;
        d.bounds_min =
            glm::vec3(d.terrain.origin_xz.x, d.terrain.min_height_m, d.terrain.origin_xz.y);
        d.bounds_max = glm::vec3(d.terrain.origin_xz.x + extent.x, d.terrain.max_height_m,
                                 d.terrain.origin_xz.y + extent.y);
    } else {
        d.terrain.width = d.terrain.height = 1;
        d.terrain.heights_m = {0.0f};
        d.bounds_min = glm::vec3(1e30f);
        d.bounds_max = glm::vec3(-1e30f);
    }
    for (const auto& p : geo.primitives) {
        shd::GpuPrimitive g{};
        g.kind =
            glm::uvec4(static_cast<std::uint32_t>(p.shape), static_cast<std::uint32_t>(p.op), 0, 0);
        g.albedo = glm::vec4(p.albedo, 0.0f);
        glm::vec3 lo, hi;
        switch (p.shape) {
            case SdfShape::box: {
                g.center_radius = glm::vec4(p.center, p.radius_m);
                g.half_extents = glm::vec4(p.half_extents, 0.0f);
                g.seg_a = glm::vec4(std::cos(glm::radians(p.rotation_y_deg)),
                                    std::sin(glm::radians(p.rotation_y_deg)), 0.0f, 0.0f);
                const float r =
                    glm::length(glm::vec2(p.half_extents.x, p.half_extents.z));  // any +Y rotation
                lo = p.center - glm::vec3(r, p.half_extents.y, r);
                hi = p.center + glm::vec3(r, p.half_extents.y, r);
                break;
            }
            case SdfShape::sphere:
                g.center_radius = glm::vec4(p.center, p.radius_m);
                lo = p.center - glm::vec3(p.radius_m);
                hi = p.center + glm::vec3(p.radius_m);
                break;
            case SdfShape::capsule:
                g.center_radius = glm::vec4(0.5f * (p.a + p.b), p.radius_m);
                g.seg_a = glm::vec4(p.a, 0.0f);
                g.seg_b = glm::vec4(p.b, 0.0f);
                lo = glm::min(p.a, p.b) - glm::vec3(p.radius_m);
                hi = glm::max(p.a, p.b) + glm::vec3(p.radius_m);
                break;
        }
        g.bound = glm::vec4(0.5f * (lo + hi), 0.5f * glm::length(hi - lo));
        if (p.op == SdfOp::union_) {
            d.bounds_min = glm::min(d.bounds_min, lo);
            d.bounds_max = glm::max(d.bounds_max, hi);
        }
        d.primitives.push_back(g);
    }
    if (d.bounds_min.x > d.bounds_max.x) {  // nothing solid: any small box will do
        d.bounds_min = glm::vec3(-1.0f);
        d.bounds_max = glm::vec3(1.0f);
    }
    for (const auto& l : scene.lights) d.lights.push_back(core::gpu_point_light(l));
    return d;
}

CameraState camera_for_frame(const Scene& scene, std::uint32_t index, std::uint32_t width,
                             std::uint32_t height) {
    const auto& cam = scene.camera;
    const double time = static_cast<double>(index) / static_cast<double>(cam.fps);
    const scene::CameraPose pose = scene::camera_pose_at(cam, time);
    const glm::vec2 jitter = cam.jitter ? halton_jitter(index) : glm::vec2(0.0f);
    return make_camera(pose.position, pose.target, pose.fov_y_deg, cam.near_m, width, height,
                       jitter);
}

namespace {

// Practical split scheme: a blend of logarithmic and uniform splits.
float cascade_split(float near_m, float far_m, std::uint32_t i) {
    constexpr float lambda = 0.8f;
    const float s = static_cast<float>(i) / static_cast<float>(shd::BR_CASCADE_COUNT);
    const float log_split = near_m * std::pow(far_m / near_m, s);
    const float uniform_split = near_m + (far_m - near_m) * s;
    return lambda * log_split + (1.0f - lambda) * uniform_split;
}

}  // namespace

shd::HostFrameConstants make_frame_constants(const Scene& scene, const HostSceneData& data,
                                             const HostSettings& settings,
                                             const CameraState& camera, const CameraState& previous,
                                             std::uint32_t width, std::uint32_t height) {
    shd::HostFrameConstants c{};
    c.view_proj = camera.view_proj_jittered;
    c.inv_view_proj = glm::inverse(camera.view_proj_jittered);
    c.view_proj_unjittered = camera.view_proj;
    c.prev_view_proj_unjittered = previous.view_proj;
    c.camera_position = glm::vec4(camera.position, camera.near_m);
    c.camera_forward = glm::vec4(camera.forward, 0.0f);
    c.resolution = glm::vec4(static_cast<float>(width), static_cast<float>(height),
                             1.0f / static_cast<float>(width), 1.0f / static_cast<float>(height));
    const glm::vec3 sun = glm::normalize(scene.sun.direction);
    c.sun_direction = glm::vec4(sun, 0.0f);
    c.sun_illuminance = glm::vec4(scene.sun.color * scene.sun.illuminance_lux, 0.0f);
    const glm::vec3 moon = glm::normalize(scene.moon.direction);
    c.moon_direction = glm::vec4(moon, 0.0f);
    c.moon_illuminance = glm::vec4(
        scene.moon.enabled ? scene.moon.color * scene.moon.illuminance_lux : glm::vec3(0.0f), 0.0f);
    // The cascades follow the light that casts the night's or the day's shadows: the sun
    // while it is above the horizon, else a moon that is (the sun below the horizon lights
    // no surface; the moon by day is ~1e-6 of the sun and left unshadowed, like the sky).
    const bool moon_key = scene.moon.enabled && sun.y < 0.0f && moon.y > 0.0f;
    c.cascade_light = glm::vec4(moon_key ? moon : sun, moon_key ? 1.0f : 0.0f);
    c.sky_luminance = glm::vec4(scene.sky_luminance, 0.0f);
    c.ground_luminance = glm::vec4(scene.ground_luminance, 0.0f);
    const float slope = data.terrain.max_slope;
    c.terrain = glm::vec4(data.terrain.metres_per_texel, 1.0f / std::sqrt(1.0f + slope * slope),
                          data.terrain.origin_xz.x, data.terrain.origin_xz.y);
    c.terrain_extent =
        glm::vec4(static_cast<float>(data.terrain.width), static_cast<float>(data.terrain.height),
                  data.terrain_enabled ? 1.0f : 0.0f, 0.0f);
    c.terrain_albedo = glm::vec4(data.terrain_albedo, 0.0f);
    c.counts = glm::uvec4(static_cast<std::uint32_t>(data.primitives.size()),
                          static_cast<std::uint32_t>(data.lights.size()), settings.view_steps,
                          settings.shadow_steps);
    // Hits within 0.05% of the distance (about a pixel's footprint at 60 degrees and
    // 1920 pixels is 0.06%) or 2 mm.
    c.trace = glm::vec4(settings.max_distance_m, 5e-4f, 2e-3f,
                        io::exposure_scale_from_ev100(scene.camera.exposure_ev100));

    // Cascades: a rotation-invariant bounding sphere per frustum slice (the radius depends
    // only on fov and split depths, so it does not breathe as the camera turns), with the
    // centre snapped to whole texels in the light's basis so edges do not crawl.
    glm::vec3 l = glm::vec3(c.cascade_light);
    glm::vec3 ref = std::abs(l.y) > 0.99f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    glm::vec3 right = glm::normalize(glm::cross(ref, l));
    glm::vec3 up = glm::cross(l, right);
    const float tan_y = std::tan(0.5f * camera.fov_y_rad);
    const float tan_x = tan_y * camera.aspect;
    const float k2 = tan_x * tan_x + tan_y * tan_y;
    const float near_split = std::max(camera.near_m, 0.5f);
    const float res = static_cast<float>(settings.shadow_resolution);
    for (std::uint32_t i = 0; i < shd::BR_CASCADE_COUNT; ++i) {
        const float d0 =
            i == 0 ? camera.near_m : cascade_split(near_split, settings.shadow_distance_m, i);
        const float d1 = cascade_split(near_split, settings.shadow_distance_m, i + 1);
        float z = std::min(0.5f * (1.0f + k2) * (d0 + d1), d1);
        const float r = std::sqrt(
            std::max((z - d0) * (z - d0) + k2 * d0 * d0, (d1 - z) * (d1 - z) + k2 * d1 * d1));
        const glm::vec3 centre = camera.position + camera.forward * z;
        const float texel = 2.0f * r / res;
        const float u = std::floor(glm::dot(centre, right) / texel) * texel;
        const float v = std::floor(glm::dot(centre, up) / texel) * texel;
        const glm::vec3 snapped = right * u + up * v + l * glm::dot(centre, l);
        c.cascade_center[i] = glm::vec4(snapped, r);
        c.cascade_far[i] = d1;
    }
    // The highest point of the scene along the light: shadow rays start there.
    float top = -1e30f;
    for (int corner = 0; corner < 8; ++corner) {
        const glm::vec3 p((corner & 1) ? data.bounds_max.x : data.bounds_min.x,
                          (corner & 2) ? data.bounds_max.y : data.bounds_min.y,
                          (corner & 4) ? data.bounds_max.z : data.bounds_min.z);
        top = std::max(top, glm::dot(p, l));
    }
    c.cascade_params = glm::vec4(res, top + 1.0f, 0.0f, 0.0f);
    // A metre of margin keeps surfaces on the bounds' faces inside the ray clip.
    c.scene_min = glm::vec4(data.bounds_min - glm::vec3(1.0f), 0.0f);
    c.scene_max = glm::vec4(data.bounds_max + glm::vec3(1.0f), 0.0f);
    return c;
}

}  // namespace brume
