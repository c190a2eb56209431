// Density textures of fog volumes from scene files: a greyscale PNG whose z-slices are
// stacked top to bottom (the usual flipbook layout of VFX tools).
#pragma once

#include <memory>
#include <string>

#include "brume/scene.h"

namespace brume::scene {

// Reads `path` as `slices` slices. Throws brume::Error naming `where` (file: JSON pointer),
// the file and the reason: not a PNG, colour or transparent pixels (one density per
// texel), a height that does not divide into the slices, a side outside
// [2, SceneLimits::max_density_texture_side].
std::shared_ptr<const DensityTexture> load_density_texture(const std::string& path,
                                                           std::uint32_t slices,
                                                           const std::string& where);

}  // namespace brume::scene
