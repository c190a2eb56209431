// The one view definition every feature shares: an engine's camera matrices checked and
// turned into Brume's CameraState (its reverse-Z infinite projection of the same frustum,
// the jitter applied one way), and the engine's depth convention turned into the affine map
// to Brume's own depth (shared/depth_convention.h).
#pragma once

#include <cstdint>
#include <string>

#include "brume/camera.h"
#include "brume/volumetrics.h"
#include "shared/depth_convention.h"

namespace brume::core {

// The perspective terms of a projection, normalised so that clip.w = -view_z:
// clip.z = a view_z + b.
struct PerspectiveDepth {
    float a = 0.0f, b = 0.0f;
    float near_m = 0.0f;
};

// Checks that `projection` is a finite perspective projection in Vulkan's clip space in the
// convention `convention`; throws brume::Error naming `field` and what is wrong otherwise
// (singular, orthographic, y up, or a depth mapping of another convention).
PerspectiveDepth check_projection(const glm::mat4& projection, DepthConvention convention,
                                  const std::string& field);

// The projection with its sub-pixel jitter: the point at unjittered pixel x is drawn at
// x + jitter_px.x (an NDC offset of 2 jitter / size, times clip.w = -view_z).
glm::mat4 jittered_projection(const glm::mat4& projection, glm::vec2 jitter_px, std::uint32_t width,
                              std::uint32_t height);

// An engine camera as Brume's CameraState: the same view and frustum (x, y rows of the
// projection kept, off-centre ones too) with Brume's reverse-Z infinite depth. Throws
// brume::Error naming `field` for a view that is not finite and rigid, or a projection
// check_projection refuses.
// `depth`, when given, receives the projection's checked depth terms.
CameraState camera_from_matrices(const CameraMatrices& camera, DepthConvention convention,
                                 std::uint32_t width, std::uint32_t height,
                                 const std::string& field, PerspectiveDepth* depth = nullptr);

// The map from the engine's device depth to Brume's (shared/depth_convention.h).
shd::DepthConversion depth_conversion(const PerspectiveDepth& depth, DepthConvention convention,
                                      std::uint32_t width, std::uint32_t height);

const char* to_string(DepthConvention convention);

}  // namespace brume::core
