// Baking a fog model: a source (an OpenVDB grid or a recipe) down-sampled to the model's
// lattice (fog_downsample.h), cut into sparse tiles and block-compressed (fog_tiler.h).
// Writing it is fog_model_writer.h.
#pragma once

#include <optional>
#include <string>

#include "assets/bake_progress.h"
#include "assets/fine_volume.h"
#include "assets/fog_downsample.h"
#include "assets/fog_tiler.h"

namespace brume::assets {

// The talk's world voxel: "down sampled to 16 meter voxels".
inline constexpr double default_model_voxel_size = 16.0;

struct FogSource {
    FineVolume volume;
    double voxel_size = default_model_voxel_size;  // the model's: asked for, the recipe's, or 16 m
};

// Opens INPUT by its extension: .vdb (grid `grid`, empty for the first float grid) or .json
// (a recipe; `grid` must be empty). `voxel_size`, when given, is the model's voxel size.
FogSource open_fog_source(const std::string& path, const std::string& grid,
                          std::optional<double> voxel_size);

struct BakeResult {
    BakedModel model;
    FogDownsample downsample;  // the lattice before encoding, for errors and tests
};

// Throws brume::Error prefixed with `where` (the input's name) on a source that holds no fog
// or a model over DownsampleLimits.
BakeResult bake_fog_model(const FineVolume& source, double voxel_size, Progress* progress,
                          const std::string& where);

}  // namespace brume::assets
