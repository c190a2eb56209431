// Voxel fog in the world (talk: "Voxel Fog - Models and Instances", "World Volume"): fog
// model instances a game places freely, each referencing one baked model (.brumefog) and a
// media material, composited on the GPU into the world volume, a sparse grid of 16^3 tiles
// (15^3 voxels each) addressed through a CPU-managed R16_UINT indirection texture.
#pragma once

#include <cstdint>
#include <string>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace brume {

// Which barrier distance a fog counts towards (talk: "Barrier": the distance to the
// dangerous and to the deadly fog interface).
enum class DangerClass : std::uint32_t { none = 0, dangerous = 1, deadly = 2 };

// What an instance's fog is made of. The model stores a density (its baked value times its
// scale, dimensionless); the material turns it into coefficients.
struct FogMaterial {
    glm::vec3 scattering_albedo{0.9f};  // sigma_s / sigma_t per channel, in [0, 1]
    float extinction_per_m = 0.05f;     // sigma_t (1/m) at model density 1
    std::uint32_t noise_type = 0;       // the detail noise channel that erodes it
    float noise_scale_m = 32.0f;        // world metres one noise tile spans
    float noise_strength = 0.0f;        // [0, 1]: 0 no erosion
    DangerClass danger = DangerClass::none;
};

// One placed model. The scale is uniform so that the model's signed distance stays a
// distance (metres x scale) under the transform.
struct FogInstanceDesc {
    std::string model;  // path of the baked .brumefog file
    glm::vec3 position{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // world from model
    float scale = 1.0f;
    FogMaterial material;
};

// The world volume's grid (talk: 43 x 13 x 43 cells of 240 m, one tile per cell).
struct WorldVolumeSettings {
    glm::uvec3 cells{43u, 13u, 43u};
    float cell_size_m = 240.0f;  // one tile spans it: voxels of cell_size_m / 15
    glm::vec3 origin_m{-5160.0f, -240.0f, -5160.0f};  // world position of cell (0, 0, 0)'s corner
    std::uint32_t atlas_tiles = 4096;                 // tile slots (the 15-bit address: <= 32767)
    std::uint32_t tile_updates_per_frame = 32;        // GPU tile writes per frame, nearest first
    std::uint32_t max_instances = 65536;
};

}  // namespace brume
