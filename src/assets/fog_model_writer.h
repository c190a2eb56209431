// Writes a baked model as a .brumefog file (docs/fog_model_format.md) to a temporary name
// beside the target and renames it into place, so a failed or interrupted write never leaves
// a half-written model under the target's name.
#pragma once

#include <string>

#include "assets/fog_tiler.h"

namespace brume::assets {

// Throws brume::Error "<path>: <reason>" when the file cannot be written.
void write_fog_model(const std::string& path, const BakedModel& model);

// The file's bytes, as write_fog_model writes them (for tests and the fuzz seed).
std::string fog_model_bytes(const BakedModel& model);

}  // namespace brume::assets
