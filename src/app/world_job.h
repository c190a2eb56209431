// `brume world SCENE --dump DIR`: the scene's world volume built on the CPU as the reference
// renderer builds it (reference/voxel_fog_world.h), written for inspection (issue: "Debug
// output"): a top-down map of the cells (own tile, shared uniform tile, empty, dropped because
// the atlas is full), PNG slices of the decoded layers (horizontal at three heights, one
// vertical: density, extinction on a log scale, signed distance, albedo) and a JSON summary.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "reference/voxel_fog_world.h"

namespace brume {

// The map's colours, one per reference::WorldCellState (docs/cli.md has the legend).
inline constexpr std::uint8_t world_map_colours[4][3] = {
    {24, 24, 24},    // empty
    {60, 140, 230},  // shared uniform tile
    {235, 110, 40},  // own tile
    {255, 0, 255},   // dropped: the atlas is full
};
// The map's pixels per cell (square), so that the talk's 43 x 43 cells make ~500 pixels.
std::uint32_t world_map_scale(glm::uvec3 cells);
// A column's state on the map: the "most allocated" of its cells (own over shared over
// dropped over empty).
reference::WorldCellState world_column_state(const reference::VoxelFogWorld& world, std::uint32_t x,
                                             std::uint32_t z);

struct WorldDumpOptions {
    std::string scene, out_dir;
};

struct WorldDumpReport {
    std::vector<std::string> files;
    std::string summary;  // what summary.json holds, as text
};

// Throws brume::Error naming the scene for one without fog instances, and whatever the build
// throws (reference::build_voxel_fog_world). progress: tiles written, cells still dirty.
WorldDumpReport run_world_dump(const WorldDumpOptions& options,
                               const std::function<void(std::uint32_t, std::uint32_t)>& progress);

}  // namespace brume
