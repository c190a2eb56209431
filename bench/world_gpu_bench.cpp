// The world volume's GPU side: GPU time of the tile composite and of its runtime block
// compression (the three layers) per frame, for 1, 4, 16 and the default budget of 32 tile
// writes of three overlapping instances each, and the memory of the layers per voxel (the
// talk's 2.5 B: BC1 0.5 + BC5 1 + BC3 1) and of the indirection, at the talk's settings
// (43 x 13 x 43 cells of 240 m, 4096 atlas tiles). Reported, never asserted.
//
//   brume_world_gpu_bench [--frames N]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "assets/bake_fixtures.h"
#include "brume/error.h"
#include "brume/gpu_timer.h"
#include "core/frame_ring.h"
#include "gpu/context_state.h"
#include "gpu/recorder.h"
#include "world/tile_update_pass.h"
#include "world/world_atlas.h"

namespace {

using namespace brume;

struct Model {
    std::unique_ptr<voxel::FogModelFile> file;
    std::vector<voxel::TilePayload> payloads;
};

// A soft sphere of 300 m at the talk's 16 m voxels (4 x 4 x 4 tiles).
Model bake_model() {
    const std::string recipe =
        "{\"version\": 1, \"sample_spacing\": 8, \"density\": 1, \"falloff\": 60, \"shapes\": "
        "[{\"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": 300}]}";
    const assets::BakeResult b = test::bake_recipe_text(recipe, 16.0);
    Model m;
    m.file = std::make_unique<voxel::FogModelFile>(
        voxel::FogModelFile::from_bytes("sphere", assets::fog_model_bytes(b.model)));
    m.payloads.resize(m.file->tiles().size());
    for (std::size_t i = 0; i < m.payloads.size(); ++i)
        if (m.file->tiles()[i].kind == voxel::TileKind::compressed)
            m.payloads[i] = m.file->read_payload(i);
    return m;
}

world::InstanceRecord instance(glm::vec3 position, float angle, float scale, float extinction,
                               std::uint32_t noise, DangerClass danger) {
    world::InstanceRecord r;
    const glm::mat4 world_from_model =
        glm::translate(glm::mat4(1.0f), position) *
        glm::mat4_cast(glm::angleAxis(angle, glm::normalize(glm::vec3(1, 2, 0)))) *
        glm::scale(glm::mat4(1.0f), glm::vec3(scale));
    r.world_to_model = glm::inverse(world_from_model);
    r.scale = scale;
    r.material.scattering_albedo = glm::vec3(0.8f, 0.85f, 0.9f);
    r.material.extinction_per_m = extinction;
    r.material.noise_type = noise;
    r.material.danger = danger;
    return r;
}

}  // namespace

int main(int argc, char** argv) {
    if (!std::getenv("XDG_RUNTIME_DIR")) {
        const auto dir = std::filesystem::temp_directory_path() / "brume-xdg";
        std::filesystem::create_directories(dir);
        setenv("XDG_RUNTIME_DIR", dir.c_str(), 0);
    }
    std::uint32_t frames = 5;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) {
            frames = std::uint32_t(std::clamp(std::atoi(argv[++i]), 1, 1000));
        } else {
            std::printf("brume_world_gpu_bench [--frames N (5)]\n");
            return std::strcmp(argv[i], "--help") == 0 ? 0 : 2;
        }
    }
    try {
        auto context = gpu::Context::create({});
        gpu::Context& ctx = *context;
        const WorldVolumeSettings settings;  // the talk's
        core::FrameRing ring(ctx, 2);
        world::WorldAtlas atlas(ctx, ring, settings);
        world::TileUpdatePass pass(ctx, ring, atlas);
        const Model model = bake_model();
        const std::vector<world::ModelRecord> models{
            {0, &model.file->header(), &model.file->tiles()}};
        // Three overlapping instances around the world's centre, rotated and scaled, one of
        // each danger class.
        const std::vector<world::InstanceRecord> instances{
            instance({0.0f, 200.0f, 0.0f}, 0.0f, 1.0f, 0.02f, 0, DangerClass::none),
            instance({250.0f, 300.0f, 100.0f}, 0.7f, 1.4f, 0.2f, 1, DangerClass::dangerous),
            instance({-200.0f, 250.0f, -150.0f}, 1.9f, 0.8f, 0.005f, 2, DangerClass::deadly)};
        world::WorldFrameUpdate update;
        update.models = models;
        update.instances = instances;
        for (std::size_t t = 0; t < model.payloads.size(); ++t)
            if (model.file->tiles()[t].kind == voxel::TileKind::compressed)
                update.loads.push_back({0, t, &model.payloads[t]});
        std::uint64_t frame = 0;
        auto run = [&](gpu::GpuTimer* timer) {
            if (timer) timer->reset();
            ctx.state().immediate([&](VkCommandBuffer cmd) {
                ring.begin_frame(++frame);
                gpu::Recorder rec(ctx, cmd, timer);
                pass.record(rec, update);
            });
        };
        run(nullptr);  // the model tiles load once; pipelines compile
        update.loads.clear();
        ctx.warm_pipelines("world/");
        ctx.warm_pipelines("voxel/");

        std::printf(
            "world volume GPU update on %s (times are this device's; lavapipe is a CPU "
            "driver), %u frames each, medians\n",
            ctx.info().name.c_str(), frames);
        std::printf("%8s %14s %14s %14s %14s\n", "writes", "composite ms", "compress ms",
                    "per tile ms", "frame ms");
        gpu::GpuTimer timer(ctx);
        for (std::uint32_t writes : {1u, 4u, 16u, settings.tile_updates_per_frame}) {
            update.writes.clear();
            // The cells around the centre (21, 1..3, 21), each with the three instances.
            for (std::uint32_t w = 0; w < writes; ++w) {
                const glm::uvec3 cell(20 + w % 4, 1 + (w / 4) % 2, 20 + (w / 8) % 4);
                update.writes.push_back({cell, std::uint16_t(w), {0, 1, 2}});
            }
            run(&timer);  // this staging size's first frame
            std::vector<double> composite, compress;
            for (std::uint32_t f = 0; f < frames; ++f) {
                run(&timer);
                double c = 0.0, b = 0.0;
                for (const auto& t : timer.results()) {
                    if (t.name == "world tile composite") c += t.gpu_ms;
                    if (t.name == "block compress") b += t.gpu_ms;
                }
                composite.push_back(c);
                compress.push_back(b);
            }
            std::sort(composite.begin(), composite.end());
            std::sort(compress.begin(), compress.end());
            const double c = composite[composite.size() / 2], b = compress[compress.size() / 2];
            std::printf("%8u %14.3f %14.3f %14.3f %14.3f\n", writes, c, b, (c + b) / writes, c + b);
        }

        const glm::uvec3 texels = atlas.atlas_tiles() * shd::FOG_TILE_TEXELS;
        const double voxels = double(texels.x) * texels.y * texels.z;
        const double effective = double(settings.atlas_tiles) * 15.0 * 15.0 * 15.0;
        std::printf(
            "\nlayers: %.1f MiB for %u tiles of 16^3 texels: %.3f B per texel "
            "(BC1 %.3f + BC5 %.3f + BC3 %.3f), %.3f B per effective voxel (15^3 a tile)\n",
            double(atlas.layer_bytes()) / (1 << 20), settings.atlas_tiles,
            double(atlas.layer_bytes()) / voxels, double(atlas.distance_layer().bytes()) / voxels,
            double(atlas.density_layer().bytes()) / voxels,
            double(atlas.material_layer().bytes()) / voxels,
            double(atlas.layer_bytes()) / effective);
        const double cells = double(settings.cells.x) * settings.cells.y * settings.cells.z;
        std::printf(
            "indirection: %.0f cells x 2 B = %.1f KiB of texels (%.2e B per voxel of the "
            "%.0f m grid); its allocation %.1f KiB\n",
            cells, cells * 2.0 / 1024.0, 2.0 / 3375.0, settings.cell_size_m,
            double(atlas.indirection_bytes()) / 1024.0);
        std::uint64_t model_atlas = atlas.model_distance().bytes() + atlas.model_density().bytes();
        std::printf("fog model atlas: %.1f MiB for %u slots (BC1 + BC4: 1 B per texel)\n",
                    double(model_atlas) / (1 << 20), atlas.model_atlas_capacity());
        std::printf("\nmemory report (world):\n");
        for (const auto& r : ctx.memory_report())
            if (r.name.find("world") != std::string::npos ||
                r.name.find("fog model") != std::string::npos)
                std::printf("  %-48s %10.1f KiB\n", r.name.c_str(), double(r.bytes) / 1024.0);
    } catch (const Error& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
    return 0;
}
