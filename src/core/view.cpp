#include "core/view.h"

#include <cmath>

#include <fmt/format.h>

#include "brume/error.h"

namespace brume::core {

namespace {

bool finite(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

// What a perspective depth mapping is, from its normalised terms.
DepthConvention classify(float a, float b) {
    // Reverse-Z infinite has a = 0 exactly in theory; 1e-6 allows a far plane past 1e6 near
    // distances, which no float depth can tell from infinity.
    if (std::abs(a) <= 1e-6f && b > 0.0f) return DepthConvention::reverse_z_infinite;
    return a > 0.0f ? DepthConvention::reverse_z_finite : DepthConvention::forward_z;
}

}  // namespace

const char* to_string(DepthConvention convention) {
    switch (convention) {
        case DepthConvention::reverse_z_infinite:
            return "reverse_z_infinite";
        case DepthConvention::reverse_z_finite:
            return "reverse_z_finite";
        case DepthConvention::forward_z:
            return "forward_z";
    }
    return "unknown";
}

PerspectiveDepth check_projection(const glm::mat4& p, DepthConvention convention,
                                  const std::string& field) {
    auto fail = [&](const std::string& why) {
        throw Error(fmt::format("{}.projection: {}", field, why));
    };
    if (!finite(p)) fail("not finite");
    // glm is column-major: p[column][row]; clip.w = p[2][3] view_z + p[3][3].
    if (p[3][3] != 0.0f || p[0][3] != 0.0f || p[1][3] != 0.0f || !(p[2][3] < 0.0f))
        fail("not a perspective projection of a view looking down -Z (clip.w must be -view_z)");
    const float k = -p[2][3];
    if (!(std::abs(p[0][0]) > 0.0f) || !(std::abs(p[1][1]) > 0.0f))
        fail("singular (a zero field of view scale)");
    if (p[1][1] / k > 0.0f)
        fail("y points up in clip space; Brume expects Vulkan's y-down clip space (negate row 1)");
    PerspectiveDepth d;
    d.a = p[2][2] / k;
    d.b = p[3][2] / k;
    if (!(d.b != 0.0f)) fail("singular (depth does not depend on distance)");
    const DepthConvention actual = classify(d.a, d.b);
    if (actual != convention)
        fail(
            fmt::format("the context's depth convention is {}, but the projection maps depth as {} "
                        "(near plane to depth {})",
                        to_string(convention), to_string(actual),
                        actual == DepthConvention::forward_z ? 0 : 1));
    // view_depth = b / (d + a) at device depth d; the near plane is d = 1 (reverse), 0 (forward).
    d.near_m = convention == DepthConvention::forward_z ? d.b / d.a : d.b / (1.0f + d.a);
    if (!(d.near_m > 0.0f) || !std::isfinite(d.near_m))
        fail("the near plane is not in front of the camera");
    if (convention == DepthConvention::reverse_z_finite ||
        convention == DepthConvention::forward_z) {
        // The far plane: d = 0 (reverse), 1 (forward).
        const float far_m =
            convention == DepthConvention::forward_z ? d.b / (1.0f + d.a) : d.b / d.a;
        if (convention == DepthConvention::forward_z && d.a == -1.0f)
            return d;  // infinite forward-Z
        if (!(far_m > d.near_m)) fail("the far plane is not beyond the near plane");
    }
    return d;
}

glm::mat4 jittered_projection(const glm::mat4& projection, glm::vec2 jitter_px, std::uint32_t width,
                              std::uint32_t height) {
    // clip.x gains (2 jitter / width) clip.w, and clip.w = -view_z: the third column takes -offset.
    glm::mat4 j = projection;
    j[2][0] -= 2.0f * jitter_px.x / float(width);
    j[2][1] -= 2.0f * jitter_px.y / float(height);
    return j;
}

CameraState camera_from_matrices(const CameraMatrices& m, DepthConvention convention,
                                 std::uint32_t width, std::uint32_t height,
                                 const std::string& field, PerspectiveDepth* depth_out) {
    if (!finite(m.view)) throw Error(fmt::format("{}.view: not finite", field));
    if (!std::isfinite(m.jitter_px.x) || !std::isfinite(m.jitter_px.y) ||
        std::abs(m.jitter_px.x) > 1.0f || std::abs(m.jitter_px.y) > 1.0f)
        throw Error(fmt::format("{}.jitter_px: must be finite and within a pixel", field));
    const glm::mat3 r(m.view);
    const glm::mat3 rtr = glm::transpose(r) * r;
    for (int c = 0; c < 3; ++c)
        for (int i = 0; i < 3; ++i)
            if (std::abs(rtr[c][i] - (c == i ? 1.0f : 0.0f)) > 1e-3f)
                throw Error(fmt::format(
                    "{}.view: not a rigid transform (rotation and translation only)", field));
    if (m.view[0][3] != 0.0f || m.view[1][3] != 0.0f || m.view[2][3] != 0.0f ||
        m.view[3][3] != 1.0f)
        throw Error(fmt::format("{}.view: the last row must be (0, 0, 0, 1)", field));
    const PerspectiveDepth depth = check_projection(m.projection, convention, field);
    const float k = -m.projection[2][3];

    CameraState c;
    const glm::mat4 world = glm::inverse(m.view);
    c.position = glm::vec3(world[3]);
    c.forward = -glm::normalize(glm::vec3(world[2]));
    c.right = glm::normalize(glm::vec3(world[0]));
    c.up = glm::normalize(glm::vec3(world[1]));
    c.near_m = depth.near_m;
    c.jitter_px = m.jitter_px;
    c.view = m.view;
    // Brume's own projection of the same frustum: the x and y rows as given (normalised so
    // that clip.w = -view_z), reverse-Z infinite depth.
    glm::mat4 p(0.0f);
    p[0][0] = m.projection[0][0] / k;
    p[1][0] = m.projection[1][0] / k;
    p[2][0] = m.projection[2][0] / k;
    p[0][1] = m.projection[0][1] / k;
    p[1][1] = m.projection[1][1] / k;
    p[2][1] = m.projection[2][1] / k;
    p[2][3] = -1.0f;
    p[3][2] = depth.near_m;
    c.proj = p;
    c.fov_y_rad = 2.0f * std::atan(1.0f / std::abs(p[1][1]));
    c.aspect = std::abs(p[1][1] / p[0][0]);
    c.view_proj = c.proj * c.view;
    c.view_proj_jittered = jittered_projection(c.proj, m.jitter_px, width, height) * c.view;
    if (depth_out) *depth_out = depth;
    return c;
}

shd::DepthConversion depth_conversion(const PerspectiveDepth& depth, DepthConvention convention,
                                      std::uint32_t width, std::uint32_t height) {
    shd::DepthConversion c{};
    // d_brume = near (d + a) / b; for reverse-Z infinite a = 0 and b = near exactly, so the
    // scale is exactly 1 and the depth passes through unchanged.
    const float scale = depth.near_m / depth.b;
    c.params = glm::vec4(scale, depth.a * scale,
                         convention == DepthConvention::forward_z ? 1.0f : 0.0f, 0.0f);
    c.size = glm::uvec4(width, height, 0u, 0u);
    return c;
}

}  // namespace brume::core
