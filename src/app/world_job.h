// `brume world SCENE --dump DIR`: the scene's world volume built on the CPU as the reference
// renderer builds it (reference/voxel_fog_world.h), written for inspection (issue: "Debug
// output"): a top-down map of the cells (own tile, shared uniform tile, empty, dropped because
// the atlas is full), PNG slices of the decoded layers (horizontal at three heights, one
// vertical: density, extinction on a log scale, signed distance, albedo, danger class) and a
// JSON summary; and the barrier distance field around the scene's camera, built on the CPU as
// the GPU builds it from that world (the classify, seed and transform passes' twins,
// world/barrier_world.h, barrier_cpu.h), as PNG slices through the camera of its two signed
// distances and of the voxels' classes.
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

// The danger-class slices' colours (docs/cli.md has the legend): no fog, then fog of each
// shd::WORLD_DANGER_* class.
inline constexpr std::uint8_t world_danger_colours[4][3] = {
    {0, 0, 0},       // no fog
    {70, 170, 90},   // fog of no danger
    {240, 170, 30},  // dangerous
    {210, 20, 30},   // deadly
};
// The barrier's class slices: outside both, in dangerous fog only, in deadly fog, geometry.
inline constexpr std::uint8_t barrier_class_colours[4][3] = {
    {24, 24, 24},
    {240, 170, 30},
    {210, 20, 30},
    {128, 128, 128},
};
// Pixels of the barrier's distance slices on the interface: the inside voxels with an outside
// neighbour in the slice.
inline constexpr std::uint8_t barrier_interface_colour[3] = {0, 0, 0};

struct WorldDumpOptions {
    std::string scene, out_dir;
    // Each step after the world's build (the barrier's passes, the files), for the progress.
    std::function<void(const std::string&)> stage;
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
