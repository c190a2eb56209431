// What stands behind brume::FogWorld: the settings, the model tile cache, the instances, the
// grid and the frame's update, and the warnings. The GPU side's tests and the context reach
// the parts through it (FogWorld::state()).
#pragma once

#include <string>
#include <vector>

#include "brume/fog_world.h"
#include "world/fog_instances.h"
#include "world/model_tile_cache.h"
#include "world/world_grid.h"
#include "world/world_update.h"

namespace brume::world {

class WorldState {
public:
    WorldState(const WorldVolumeSettings& settings, FogWorld::WarningSink sink);

    const WorldVolumeSettings settings;
    ModelTileCache cache;
    FogInstances instances;
    WorldGrid grid;
    WorldFrameUpdate frame;  // the last update, its vectors reused

    void warn(const std::string& message);
    std::vector<std::string> take_warnings();

private:
    FogWorld::WarningSink sink_;
    std::vector<std::string> kept_;
};

}  // namespace brume::world
