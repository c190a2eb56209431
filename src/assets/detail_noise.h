// The detail noise texture (talk: "Detail Noise"): four channels of Alligator or
// Curly-Alligator fBm (shaders/shared/detail_noise.h, the same code a GPU pass evaluates) at
// the texel centres of a size^3 texture, exactly tileable, quantised to RGBA8. Generated on
// all cores (TBB), deterministic for a configuration whatever the thread count.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "assets/bake_progress.h"
#include "assets/noise_config.h"

namespace brume::assets {

// Statistics of one channel's bytes, as fractions of 255.
struct NoiseChannelStats {
    double min = 0.0, max = 0.0, mean = 0.0;
};

struct DetailNoiseVolume {
    std::uint32_t size = 0;
    // RGBA8, x fastest, then y, then z: texel (x, y, z) at 4 * ((z * size + y) * size + x).
    std::vector<std::uint8_t> rgba;
    std::array<NoiseChannelStats, 4> stats{};
};

// The remapped value in [0, 1] of one channel at a texel (x, y, z >= 0; coordinates past the
// size wrap: texel + size gives exactly the same value).
float detail_noise_texel(const NoiseConfig& config, std::uint32_t channel, glm::ivec3 texel);

// The whole texture (the configuration checked first: validate_noise_config). `progress` (may be
// empty) hears the stage "noise" with the fraction of z-slices done.
DetailNoiseVolume generate_detail_noise(const NoiseConfig& config, const ProgressSink& progress);

// Per-channel statistics of an RGBA8 volume.
std::array<NoiseChannelStats, 4> noise_stats(const std::vector<std::uint8_t>& rgba);

}  // namespace brume::assets
