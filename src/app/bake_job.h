// `brume bake INPUT --out MODEL [--voxel-size M] [--grid NAME]` as a library call: opens an
// OpenVDB file or a recipe, bakes the fog model (src/assets/fog_bake.h), writes it and
// returns the summary `brume inspect` prints too.
#pragma once

#include <optional>
#include <string>

#include "assets/bake_progress.h"
#include "voxel/fog_model_file.h"

namespace brume {

struct BakeOptions {
    std::string input, out, grid;
    std::optional<double> voxel_size;  // default: the recipe's, else 16 m
    assets::ProgressSink progress;     // may be empty
};

struct BakeReport {
    std::string source;  // what was read
    voxel::FogModelHeader header;
    double seconds = 0.0;
};

BakeReport run_bake(const BakeOptions& options);

// Tiles by kind, size and bytes per voxel, mass and encoding errors, distance bounds.
std::string format_fog_model_summary(const voxel::FogModelHeader& header);

}  // namespace brume
