// The world volume through the demo host, as the host-level tests use it: a soft fog sphere
// baked to a model file, and frames recorded until the context's world is written (the model
// tiles load on a thread of their own, so the first frames may find them missing).
#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "assets/fog_model_writer.h"
#include "brume/host_scene.h"
#include "demo/host_state.h"
#include "support/gpu_fixture.h"
#include "world/world_gpu_rig.h"

namespace brume::test {

// A soft sphere of `radius_m` (density 0.9, a 6 m falloff) baked at `voxel_m`, written to
// `name`.brumefog in a folder of the system's temporary directory; returns its path.
inline std::string write_sphere_model(const std::string& name, double radius_m, double voxel_m) {
    const std::filesystem::path folder = std::filesystem::temp_directory_path() / ("brume-" + name);
    std::filesystem::create_directories(folder);
    const std::string path = (folder / (name + ".brumefog")).string();
    assets::write_fog_model(path, bake_recipe_text(soft_sphere_recipe(radius_m), voxel_m).model);
    return path;
}

// Frames from 0 until the host's world volume holds every tile and none is waiting; returns
// the number of frames recorded less one, or `limit` when it never was.
inline std::uint32_t frames_until_world_written(HostScene& host, std::uint32_t limit = 200) {
    VolumetricsContext& vc = *host.state().volumetrics;
    for (std::uint32_t frame = 0; frame < limit; ++frame) {
        submit_and_wait([&](VkCommandBuffer cmd) { host.record_frame(cmd, frame, nullptr); });
        const FogWorldStats st = vc.fog_world().stats();
        if (st.dirty_cells == 0 && st.own_tiles + st.uniform_cells > 0) return frame;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return limit;
}

}  // namespace brume::test
