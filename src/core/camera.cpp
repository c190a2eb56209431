#include "brume/camera.h"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "core/view.h"

namespace brume {

glm::mat4 reverse_z_infinite_perspective(float fov_y_rad, float aspect, float near_m) {
    const float f = 1.0f / std::tan(0.5f * fov_y_rad);
    glm::mat4 m(0.0f);  // glm is column-major: m[column][row]
    m[0][0] = f / aspect;
    m[1][1] = -f;      // Vulkan clip space has +Y down
    m[2][3] = -1.0f;   // clip.w = -view_z
    m[3][2] = near_m;  // clip.z = near, so depth = near / -view_z
    return m;
}

CameraState make_camera(glm::vec3 position, glm::vec3 target, float fov_y_deg, float near_m,
                        std::uint32_t width, std::uint32_t height, glm::vec2 jitter_px) {
    CameraState c;
    c.position = position;
    c.forward = glm::normalize(target - position);
    const glm::vec3 world_up =
        std::abs(c.forward.y) > 0.999f ? glm::vec3(0.0f, 0.0f, -1.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
    c.right = glm::normalize(glm::cross(c.forward, world_up));
    c.up = glm::cross(c.right, c.forward);
    c.fov_y_rad = glm::radians(fov_y_deg);
    c.aspect = static_cast<float>(width) / static_cast<float>(height);
    c.near_m = near_m;
    c.jitter_px = jitter_px;
    c.view = glm::lookAt(position, position + c.forward, c.up);
    c.proj = reverse_z_infinite_perspective(c.fov_y_rad, c.aspect, near_m);
    c.view_proj = c.proj * c.view;
    c.view_proj_jittered = core::jittered_projection(c.proj, jitter_px, width, height) * c.view;
    return c;
}

namespace {
float radical_inverse(std::uint32_t index, std::uint32_t base) {
    float result = 0.0f;
    float f = 1.0f / static_cast<float>(base);
    while (index > 0) {
        result += f * static_cast<float>(index % base);
        index /= base;
        f /= static_cast<float>(base);
    }
    return result;
}
}  // namespace

glm::vec2 halton_jitter(std::uint32_t index) {
    const std::uint32_t i = (index % 16u) + 1u;  // skip index 0, which is (0, 0)
    return {radical_inverse(i, 2) - 0.5f, radical_inverse(i, 3) - 0.5f};
}

}  // namespace brume
