// The engine stand-in's world as plain data: the ground and boxes it draws, its camera path,
// its sun and the media it hands Brume each frame. Kept apart from main.cpp so that one
// definition serves both the engine and the test that renders the same world through the
// demo host (tests/embed/embed_vs_host_test.cpp).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>

#include <glm/glm.hpp>

#include "brume/scene.h"
#include "brume/volumetrics.h"

namespace engine {

constexpr std::uint32_t k_width = 160, k_height = 90;
constexpr float k_near_m = 0.1f, k_far_m = 1000.0f;         // the camera's forward-Z range
constexpr float k_fov_y = 1.0471976f;                       // 60 degrees
constexpr float k_pre_exposure = 1.0f / (1.2f * 16384.0f);  // EV100 14, a sunny day

// The ground: a gentle heightfield, +/- 2 m over tens of metres, drawn as a grid of
// k_ground_cells^2 quads over [-k_ground_half_m, k_ground_half_m]^2.
constexpr float k_ground_half_m = 256.0f;
constexpr std::uint32_t k_ground_cells = 96;
constexpr glm::vec3 k_ground_albedo{0.25f, 0.22f, 0.18f};

inline float ground_height(float x, float z) {
    return 1.2f * std::sin(0.045f * x) * std::cos(0.06f * z) +
           0.6f * std::sin(0.11f * x + 0.07f * z);
}

inline glm::vec3 ground_normal(float x, float z) {
    const float dx = 1.2f * 0.045f * std::cos(0.045f * x) * std::cos(0.06f * z) +
                     0.6f * 0.11f * std::cos(0.11f * x + 0.07f * z);
    const float dz = -1.2f * 0.06f * std::sin(0.045f * x) * std::sin(0.06f * z) +
                     0.6f * 0.07f * std::cos(0.11f * x + 0.07f * z);
    return glm::normalize(glm::vec3(-dx, 1.0f, -dz));
}

// The height of the drawn ground mesh (two triangles a quad, split along the diagonal
// from (i + 1, j) to (i, j + 1)), which lies up to a few centimetres off ground_height
// between its vertices. Outside the grid: NaN.
inline float ground_mesh_height(float x, float z) {
    const float cell = 2.0f * k_ground_half_m / float(k_ground_cells);
    const float gx = (x + k_ground_half_m) / cell, gz = (z + k_ground_half_m) / cell;
    if (!(gx >= 0.0f && gz >= 0.0f && gx <= float(k_ground_cells) && gz <= float(k_ground_cells)))
        return NAN;
    const float i = std::min(std::floor(gx), float(k_ground_cells - 1)),
                j = std::min(std::floor(gz), float(k_ground_cells - 1));
    const float u = gx - i, v = gz - j;
    const auto h = [&](float di, float dj) {
        return ground_height(-k_ground_half_m + (i + di) * cell,
                             -k_ground_half_m + (j + dj) * cell);
    };
    if (u + v <= 1.0f) return h(0, 0) + u * (h(1, 0) - h(0, 0)) + v * (h(0, 1) - h(0, 0));
    return h(1, 1) + (1.0f - u) * (h(0, 1) - h(1, 1)) + (1.0f - v) * (h(1, 0) - h(1, 1));
}

// Axis-aligned boxes standing on the ground (sunk half a metre so no gap shows).
struct Box {
    glm::vec2 center_xz;
    glm::vec3 half;
    glm::vec3 albedo;
    glm::vec3 center() const {
        return {center_xz.x, ground_height(center_xz.x, center_xz.y) + half.y - 0.5f, center_xz.y};
    }
};
inline const std::array<Box, 4> k_boxes{{
    {{0.0f, 0.0f}, {4.0f, 5.0f, 4.0f}, {0.6f, 0.6f, 0.6f}},
    {{18.0f, -12.0f}, {3.0f, 8.0f, 3.0f}, {0.7f, 0.5f, 0.4f}},
    {{-20.0f, -25.0f}, {6.0f, 3.0f, 5.0f}, {0.4f, 0.5f, 0.7f}},
    {{30.0f, 10.0f}, {2.0f, 2.0f, 2.0f}, {0.8f, 0.8f, 0.7f}},
}};

// A camera gliding past the boxes, a few metres above the ground, looking slightly up so
// that the upper part of the picture is sky.
inline glm::vec3 camera_position(std::uint32_t frame) {
    const float x = -45.0f + 3.0f * float(frame), z = 48.0f - 1.5f * float(frame);
    return {x, ground_height(x, z) + 4.0f, z};
}
constexpr glm::vec3 k_camera_target{5.0f, 8.0f, -5.0f};

inline brume::SunDesc sun() {
    brume::SunDesc s;
    s.direction = glm::normalize(glm::vec3(0.35f, 0.85f, 0.25f));  // noon-ish, 58 degrees up
    s.illuminance_lux = 100000.0f;
    return s;
}

// The showcase's media: a thin valley fog, a denser fog box around the tall box, and the
// Earth's atmosphere (the sky, and the air in front of everything). `volume` is the one
// fog volume (media.fog_volumes points at it).
inline void showcase_media(brume::FrameMedia& media, brume::MediumVolume& volume) {
    media.sky_luminance = {3000.0f, 4000.0f, 6000.0f};
    media.ground_luminance = {600.0f, 550.0f, 500.0f};
    media.height_fog.enabled = true;
    media.height_fog.density_per_m = 0.004f;
    media.height_fog.falloff_per_m = 0.2f;
    media.atmosphere.enabled = true;
    volume.center = {18.0f, 5.0f, -12.0f};
    volume.half_extents = {10.0f, 5.0f, 10.0f};
    volume.sigma_s = glm::vec3(0.03f);
    volume.sigma_a = glm::vec3(0.003f);
    volume.falloff_m = 2.0f;
    media.fog_volumes = std::span<const brume::MediumVolume>(&volume, 1);
}

// `brume_embed_example --dump FILE [--sunless]` writes one more frame after its own: the
// showcase's first (a cut: no history; with the sun off if asked) for the comparison with
// the demo host: the magic below, width and height as uint32, then
// per pixel (row-major, top row first) 7 float32: the engine's forward-Z device depth, the
// fog layer's in-scatter in cd/m^2 (rgb) and its transmittance (rgb). Native byte order:
// the file never leaves the machine that wrote it.
constexpr char k_dump_magic[8] = {'B', 'R', 'U', 'M', 'E', 'E', 'M', 'B'};
constexpr std::uint32_t k_dump_floats_per_pixel = 7;

}  // namespace engine
