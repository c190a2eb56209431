// Terrain heightfields: a procedural fractal valley or a 16-bit greyscale PNG, sampled on
// a regular grid centred on the world origin. The CPU reference, the GPU upload and the
// tests all read the same Heightfield, so a height means the same thing everywhere.
//
// Layout: texel (i, j) (column i, row j; PNG column -> +x, PNG row -> +z, first row at
// the most negative z) has its centre at world xz = origin_xz + (i, j) * metres_per_texel,
// and heights_m[j * width + i] is its height. Between texel centres the surface is
// bilinear; outside the grid it is clamped to the edge texels.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "brume/scene.h"
#include "brume/scene_keys.h"  // k_max_terrain_octaves

namespace brume::scene {

struct Heightfield {
    std::uint32_t width = 0, height = 0;
    float metres_per_texel = 1.0f;
    glm::vec2 origin_xz{0.0f};     // world xz of texel (0,0) centre; terrain centred on the origin
    std::vector<float> heights_m;  // row-major, width * height
    // Max |gradient| over the bilinear surface (a Lipschitz bound of height over xz), for
    // conservative sphere tracing: a point at height y above the ground h(xz) is at least
    // (y - h) / sqrt(1 + max_slope^2) from the surface.
    float max_slope = 0.0f;
    float min_height_m = 0.0f, max_height_m = 0.0f;  // of heights_m
};

// Builds the heightfield a TerrainDesc describes. Procedural terrain is deterministic
// for a given desc (same seed, same heights) and spans exactly [height_min_m,
// height_max_m]. A heightmap is read from resolve_scene_path(base_dir, desc.heightmap)
// and must be a 16-bit greyscale PNG of 2..SceneLimits::max_terrain_resolution texels a
// side; 0..65535 maps linearly to [height_min_m, height_max_m]. Throws brume::Error
// naming `source_for_errors` (the scene file), the key and, for PNGs, the image file.
Heightfield build_heightfield(const TerrainDesc& desc, const std::string& base_dir,
                              const std::string& source_for_errors);

// Height of the bilinear surface at world xz, clamped to the edge outside the grid.
float sample_height_bilinear(const Heightfield& hf, glm::vec2 xz);

// Writes a heightfield as a 16-bit greyscale PNG, [min_height_m, max_height_m] mapped to
// 0..65535 (all zeros when the field is flat), creating missing parent folders. Loading
// it back with that height range reproduces the heights to within (max - min) / 131070.
void write_heightmap_png(const std::string& path, const Heightfield& hf);

// A path from a scene file, resolved against the scene's folder (absolute paths and an
// empty base_dir leave it as it is).
std::string resolve_scene_path(const std::string& base_dir, const std::string& path);

}  // namespace brume::scene
