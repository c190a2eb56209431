// Shared set-up of the world volume's GPU tests: small fog models baked in memory, instances
// placed by hand, WorldFrameUpdates built without the CPU side's allocator, and the atlas's
// layers read back and decoded.
#pragma once

#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "assets/bake_fixtures.h"
#include "core/frame_ring.h"
#include "gpu/recorder.h"
#include "support/gpu_fixture.h"
#include "voxel/fog_model_field.h"
#include "world/tile_composite_cpu.h"
#include "world/tile_update_pass.h"
#include "world/world_atlas.h"
#include "world/world_readback.h"
#include "world/world_volume_field.h"

namespace brume::test {

using world::InstanceRecord;
using world::ModelRecord;
using world::ModelTileLoad;
using world::WorldFrameUpdate;

// A baked model: its file (header, table, payloads) and its field.
struct TestModel {
    std::unique_ptr<voxel::FogModelFile> file;
    std::unique_ptr<voxel::FogModelField> field;
    std::vector<voxel::TilePayload> payloads;  // by tile index (compressed tiles only)
};

inline TestModel bake_test_model(const std::string& recipe, double voxel_size,
                                 const std::string& name) {
    const assets::BakeResult b = bake_recipe_text(recipe, voxel_size);
    TestModel m;
    m.file = std::make_unique<voxel::FogModelFile>(
        voxel::FogModelFile::from_bytes(name, assets::fog_model_bytes(b.model)));
    m.field = std::make_unique<voxel::FogModelField>(*m.file);
    m.payloads.resize(m.file->tiles().size());
    for (std::size_t i = 0; i < m.payloads.size(); ++i)
        if (m.file->tiles()[i].kind == voxel::TileKind::compressed)
            m.payloads[i] = m.file->read_payload(i);
    return m;
}

// A soft sphere (a falloff, so the density varies inside the tiles) and a rounded box
// carved by a sphere: two models whose tiles are compressed, uniform and empty.
inline std::string soft_sphere_recipe(double radius) {
    return "{\"version\": 1, \"sample_spacing\": 1, \"density\": 0.9, \"falloff\": 6, "
           "\"shapes\": [{\"type\": \"sphere\", \"center\": [0, 0, 0], \"radius\": " +
           std::to_string(radius) + "}]}";
}
inline std::string carved_box_recipe() {
    return "{\"version\": 1, \"sample_spacing\": 1, \"density\": 0.6, \"falloff\": 3, "
           "\"shapes\": [{\"type\": \"box\", \"center\": [0, 0, 0], \"half_size\": [40, 14, 22], "
           "\"rounding\": 4}, {\"type\": \"sphere\", \"center\": [20, 8, 0], \"radius\": 12, "
           "\"op\": \"subtract\", \"blend\": 3}]}";
}

// A box larger than two tiles (its middle tile is uniform) and two spheres far apart (the
// tile between them is empty): the tile kinds the composite reads without the atlas.
inline std::string big_box_recipe() {
    return "{\"version\": 1, \"sample_spacing\": 2, \"density\": 0.7, \"falloff\": 3, "
           "\"shapes\": [{\"type\": \"box\", \"center\": [0, 0, 0], \"half_size\": [75, 75, 75]}]}";
}
inline std::string twin_spheres_recipe() {
    return "{\"version\": 1, \"sample_spacing\": 1, \"density\": 0.8, \"falloff\": 4, "
           "\"shapes\": [{\"type\": \"sphere\", \"center\": [-100, 0, 0], \"radius\": 25}, "
           "{\"type\": \"sphere\", \"center\": [100, 0, 0], \"radius\": 25}]}";
}

inline InstanceRecord place(std::uint32_t model, glm::vec3 position, glm::quat rotation,
                            float scale, FogMaterial material) {
    InstanceRecord r;
    r.model = model;
    const glm::mat4 world_from_model = glm::translate(glm::mat4(1.0f), position) *
                                       glm::mat4_cast(rotation) *
                                       glm::scale(glm::mat4(1.0f), glm::vec3(scale));
    r.world_to_model = glm::inverse(world_from_model);
    r.scale = scale;
    r.material = material;
    return r;
}

inline FogMaterial material(glm::vec3 albedo, float extinction, std::uint32_t noise,
                            DangerClass danger = DangerClass::none) {
    FogMaterial m;
    m.scattering_albedo = albedo;
    m.extinction_per_m = extinction;
    m.noise_type = noise;
    m.danger = danger;
    return m;
}

// The test world: 4 x 2 x 3 cells of 60 m (4 m voxels), an atlas of 24 tiles.
inline WorldVolumeSettings test_world_settings() {
    WorldVolumeSettings s;
    s.cells = glm::uvec3(4, 2, 3);
    s.cell_size_m = 60.0f;
    s.origin_m = glm::vec3(-120.0f, -60.0f, -90.0f);
    s.atlas_tiles = 24;
    s.tile_updates_per_frame = 24;
    return s;
}

// The atlas, its pass and a frames-in-flight ring, run one frame per record().
struct WorldRig {
    gpu::Context& ctx;
    core::FrameRing ring;
    world::WorldAtlas atlas;
    world::TileUpdatePass pass;
    std::uint64_t frame = 0;

    WorldRig(gpu::Context& context, const WorldVolumeSettings& settings,
             std::uint32_t model_slots = world::default_model_atlas_tiles)
        : ctx(context),
          ring(context, 2),
          atlas(context, ring, settings, model_slots),
          pass(context, ring, atlas) {}

    void record(const WorldFrameUpdate& update) {
        submit_and_wait([&](VkCommandBuffer cmd) {
            ring.begin_frame(++frame);
            gpu::Recorder rec(ctx, cmd);
            pass.record(rec, update);
        });
    }

    // The blocks of a BC image, read back whole.
    std::vector<std::uint8_t> read_blocks(gpu::Image& image, std::uint32_t block_bytes) {
        return test::read_blocks(ctx, image, block_bytes);
    }

    world::WorldLayers read_layers() {
        return world::decode_world_layers(
            atlas.atlas_tiles(), read_blocks(atlas.distance_layer(), 8),
            read_blocks(atlas.density_layer(), 16), read_blocks(atlas.material_layer(), 16));
    }
};

// The models of `models` as the update lists them (index = position).
inline std::vector<ModelRecord> model_records(const std::vector<const TestModel*>& models) {
    std::vector<ModelRecord> r;
    for (std::size_t i = 0; i < models.size(); ++i)
        r.push_back({std::uint32_t(i), &models[i]->file->header(), &models[i]->file->tiles()});
    return r;
}

// Loads of every compressed tile of every model.
inline std::vector<ModelTileLoad> load_all(const std::vector<const TestModel*>& models) {
    std::vector<ModelTileLoad> loads;
    for (std::size_t m = 0; m < models.size(); ++m)
        for (std::size_t t = 0; t < models[m]->payloads.size(); ++t)
            if (models[m]->file->tiles()[t].kind == voxel::TileKind::compressed)
                loads.push_back({std::uint32_t(m), t, &models[m]->payloads[t]});
    return loads;
}

// Five instances of four models (their tiles compressed, uniform and empty), overlapping,
// rotated and scaled, with different materials (noise types and danger classes: material
// ids 0, 6, 11, 1 and 4), in every cell of the test world.
struct CompositeScene {
    TestModel sphere = bake_test_model(soft_sphere_recipe(30.0), 4.0, "sphere");
    TestModel box = bake_test_model(carved_box_recipe(), 4.0, "box");
    TestModel big_box = bake_test_model(big_box_recipe(), 4.0, "big box");
    TestModel twins = bake_test_model(twin_spheres_recipe(), 4.0, "twin spheres");
    std::vector<const TestModel*> models{&sphere, &box, &big_box, &twins};
    std::vector<ModelRecord> records = model_records(models);
    std::vector<InstanceRecord> instances{
        place(0, {-30.0f, 0.0f, 0.0f}, glm::quat(1, 0, 0, 0), 1.0f,
              material({0.9f, 0.8f, 0.7f}, 0.05f, 0)),
        place(1, {20.0f, 5.0f, -10.0f},
              glm::angleAxis(0.52f, glm::vec3(0, 1, 0)) * glm::angleAxis(0.26f, glm::vec3(1, 0, 0)),
              1.5f, material({0.3f, 0.5f, 0.9f}, 0.5f, 2, DangerClass::dangerous)),
        place(0, {40.0f, -20.0f, 30.0f}, glm::angleAxis(1.1f, glm::normalize(glm::vec3(1, 1, 0))),
              0.7f, material({1.0f, 1.0f, 1.0f}, 0.002f, 3, DangerClass::deadly)),
        place(2, {70.0f, 10.0f, 40.0f}, glm::angleAxis(0.4f, glm::vec3(0, 0, 1)), 0.6f,
              material({0.6f, 0.6f, 0.4f}, 0.01f, 1)),
        place(3, {-20.0f, 20.0f, -40.0f}, glm::angleAxis(0.8f, glm::vec3(0, 1, 0)), 0.5f,
              material({0.95f, 0.9f, 0.95f}, 0.1f, 0, DangerClass::dangerous)),
    };
    std::vector<std::uint16_t> indirection;
    WorldFrameUpdate update;

    // Every cell written into the slot of its index, with every instance listed.
    explicit CompositeScene(const WorldVolumeSettings& s) {
        const std::uint32_t cells = s.cells.x * s.cells.y * s.cells.z;
        for (std::uint32_t i = 0; i < cells; ++i) {
            const glm::uvec3 c(i % s.cells.x, (i / s.cells.x) % s.cells.y,
                               i / (s.cells.x * s.cells.y));
            update.writes.push_back({c, std::uint16_t(i), {0, 1, 2, 3, 4}});
            indirection.push_back(std::uint16_t(i));
        }
        update.models = records;
        update.instances = instances;
        update.loads = load_all(models);
        update.indirection = indirection;
        update.indirection_changed = true;
    }

    world::CompositeTile cpu(const shd::GpuWorldVolume& w, glm::uvec3 cell) const {
        std::vector<const InstanceRecord*> inst;
        std::vector<const voxel::FogModelField*> fields;
        for (const InstanceRecord& r : instances) {
            inst.push_back(&r);
            fields.push_back(models[r.model]->field.get());
        }
        return world::composite_tile_cpu(w, cell, inst, fields);
    }
};

}  // namespace brume::test
