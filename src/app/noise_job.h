// `brume noise CONFIG --out NOISE.ktx2 [--slices DIR]`: generates the detail noise of a
// configuration (src/assets/detail_noise.h), writes it as KTX2 (src/voxel/ktx2.h) and,
// when asked, PNG slices of each channel to look at; reports per-channel statistics and the
// time taken.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "assets/bake_progress.h"
#include "assets/detail_noise.h"
#include "assets/noise_config.h"

namespace brume {

struct NoiseJobOptions {
    std::string config_path;
    std::string out_path;    // the .ktx2 file
    std::string slices_dir;  // empty: no PNG slices
};

struct NoiseJobReport {
    assets::NoiseConfig config;
    std::array<assets::NoiseChannelStats, 4> stats{};
    double seconds = 0.0;  // generation alone
    std::uint64_t ktx2_bytes = 0;
    std::vector<std::string> files;  // the KTX2 first, then the slices
};

// The z-slices written per channel: 0, size/4, size/2, 3 size/4.
std::vector<std::uint32_t> noise_slice_depths(std::uint32_t size);

// Reads the configuration (every error before any work), generates, writes. Throws
// brume::Error naming the file and the reason.
NoiseJobReport run_noise_job(const NoiseJobOptions& options, const assets::ProgressSink& progress);

// The summary table: per channel its kind, frequency, octaves, min / max / mean; the time.
std::string format_noise_summary(const NoiseJobReport& report);

}  // namespace brume
