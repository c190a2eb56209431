// `brume inspect MODEL [--out DIR] [--slice Z] [--source INPUT [--grid NAME]]`: the model's
// summary (as `brume bake` prints it) and PNG z-slices of its decoded distance and density.
// With the source it was baked from, each slice has the encoding error beside it (decoded
// minus the down-sampled lattice, as a heatmap), and the errors are measured again.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "voxel/fog_model_file.h"

namespace brume {

struct InspectOptions {
    std::string model, out_dir, source, grid;
    std::optional<std::uint32_t> slice;  // lattice z; default the middle
};

struct InspectReport {
    voxel::FogModelHeader header;
    std::string summary;
    std::vector<std::string> files;
    // With a source: the largest |decoded - lattice| of the whole model.
    std::optional<double> density_max_error, distance_max_error;
};

InspectReport run_inspect(const InspectOptions& options);

}  // namespace brume
