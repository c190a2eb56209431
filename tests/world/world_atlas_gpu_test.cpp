// The world volume's GPU resources (world/world_atlas.h): the fog model atlas's slots, their
// reuse and least-recently-used eviction, the tile tables on the GPU, the indirection's
// upload through the frames-in-flight ring, and bad input to the tile update refused before
// anything is recorded.
#include <algorithm>
#include <cstring>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "brume/error.h"
#include "world_gpu_rig.h"

namespace brume {
namespace {

using namespace world;

class WorldAtlasGpu : public test::GpuTest {
protected:
    // One frame of the atlas alone: plan, then record.
    void atlas_frame(test::WorldRig& rig, const WorldFrameUpdate& update,
                     const std::vector<ModelTileNeed>& needs) {
        test::submit_and_wait([&](VkCommandBuffer cmd) {
            rig.ring.begin_frame(++rig.frame);
            gpu::Recorder rec(ctx(), cmd);
            const ModelAtlasPlan plan = rig.atlas.plan(update, needs);
            rig.atlas.record(rec, update, plan);
        });
    }

    // A frame of the whole tile update that must be refused: the message, or "" if it was not.
    std::string refused(test::WorldRig& rig, const WorldFrameUpdate& update) {
        std::string message;
        test::submit_and_wait([&](VkCommandBuffer cmd) {
            rig.ring.begin_frame(++rig.frame);
            gpu::Recorder rec(ctx(), cmd);
            try {
                rig.pass.record(rec, update);
            } catch (const Error& e) {
                message = e.what();
            }
        });
        return message;
    }

    std::vector<glm::uvec4> read_table(test::WorldRig& rig) {
        const auto bytes = gpu::readback_buffer(ctx(), rig.atlas.model_tile_table());
        std::vector<glm::uvec4> t(bytes.size() / 16);
        std::memcpy(t.data(), bytes.data(), t.size() * 16);
        return t;
    }
};

std::vector<std::uint64_t> compressed_tiles(const test::TestModel& m) {
    std::vector<std::uint64_t> t;
    for (std::size_t i = 0; i < m.file->tiles().size(); ++i)
        if (m.file->tiles()[i].kind == voxel::TileKind::compressed) t.push_back(i);
    return t;
}

TEST_F(WorldAtlasGpu, SlotsAreReusedLeastRecentlyUsedFirstAndNeverWhileAWriteReadsThem) {
    test::WorldRig rig(ctx(), test::test_world_settings(), 4);
    test::TestModel sphere = test::bake_test_model(test::soft_sphere_recipe(30.0), 4.0, "sphere");
    const auto records = test::model_records({&sphere});
    const auto tiles = compressed_tiles(sphere);
    ASSERT_GE(tiles.size(), 7u);  // the test needs seven distinct compressed tiles
    auto load = [&](std::size_t k) {
        return ModelTileLoad{0, tiles[k], &sphere.payloads[tiles[k]]};
    };
    WorldFrameUpdate u;
    u.models = records;
    // Frame 1: four loads fill the four slots in order.
    u.loads = {load(0), load(1), load(2), load(3)};
    atlas_frame(rig, u, {});
    for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(rig.atlas.model_slot(0, tiles[k]), k);
    // Frame 2: a load of a resident tile is a hit, and makes it recently used.
    u.loads = {load(0)};
    atlas_frame(rig, u, {});
    EXPECT_EQ(rig.atlas.stats().hits, 1u);
    EXPECT_EQ(rig.atlas.stats().loads, 4u);
    // Frame 3: a new tile takes the least recently used slot: tile 1's (tiles 1, 2, 3 were
    // last used in frame 1; the lowest slot goes first), not tile 0's.
    u.loads = {load(4)};
    atlas_frame(rig, u, {});
    EXPECT_EQ(rig.atlas.model_slot(0, tiles[4]), 1u);
    EXPECT_FALSE(rig.atlas.model_slot(0, tiles[1]).has_value());
    EXPECT_EQ(rig.atlas.stats().evictions, 1u);
    // Frame 4: tile 2 (least recently used) is read by a write this frame, so the two new
    // tiles take tile 3's slot (frame 1) and tile 0's (frame 2), not tile 2's.
    u.writes = {TileWrite{glm::uvec3(0), 0, {}}};
    u.loads = {load(5), load(6)};
    atlas_frame(rig, u, {ModelTileNeed{0, tiles[2], 0, 0}});
    EXPECT_EQ(rig.atlas.model_slot(0, tiles[2]), 2u);
    EXPECT_EQ(rig.atlas.model_slot(0, tiles[5]), 3u);
    EXPECT_EQ(rig.atlas.model_slot(0, tiles[6]), 0u);
    EXPECT_EQ(rig.atlas.stats().evictions, 3u);
    EXPECT_EQ(rig.atlas.stats().resident, 4u);

    // The table on the GPU: resident tiles name their slot, evicted ones are absent, empty
    // and uniform tiles carry their value.
    const auto table = read_table(rig);
    ASSERT_GE(table.size(), sphere.file->tiles().size());
    for (std::size_t t = 0; t < sphere.file->tiles().size(); ++t) {
        const auto slot = rig.atlas.model_slot(0, t);
        const voxel::TileEntry& e = sphere.file->tiles()[t];
        if (slot) {
            EXPECT_EQ(table[t].x, shd::WORLD_MODEL_TILE_RESIDENT) << "tile " << t;
            EXPECT_EQ(table[t].y, *slot) << "tile " << t;
        } else if (e.kind == voxel::TileKind::compressed) {
            EXPECT_EQ(table[t].x, shd::WORLD_MODEL_TILE_ABSENT) << "tile " << t;
        } else {
            EXPECT_EQ(table[t].x, e.kind == voxel::TileKind::uniform ? shd::WORLD_MODEL_TILE_UNIFORM
                                                                     : shd::WORLD_MODEL_TILE_EMPTY);
            EXPECT_EQ(table[t].z, glm::floatBitsToUint(e.density));
            EXPECT_EQ(table[t].w, glm::floatBitsToUint(e.distance));
        }
    }
    // The model atlas's texels: each resident tile's blocks are its payload's, byte for byte.
    const auto distance = rig.read_blocks(rig.atlas.model_distance(), 8);
    const auto density = rig.read_blocks(rig.atlas.model_density(), 8);
    const glm::uvec3 per_axis = rig.atlas.model_atlas_tiles();
    const std::uint32_t bw = per_axis.x * 4, bh = per_axis.y * 4;
    for (std::size_t k : {2u, 4u, 5u, 6u}) {
        const glm::uvec3 at = shd::world_atlas_tile(*rig.atlas.model_slot(0, tiles[k]), per_axis);
        const voxel::TilePayload& p = sphere.payloads[tiles[k]];
        std::size_t differ = 0;
        for (std::uint32_t z = 0; z < 16; ++z)
            for (std::uint32_t b = 0; b < 16; ++b) {
                const std::size_t img =
                    (std::size_t(at.z * 16 + z) * bh + at.y * 4 + b / 4) * bw + at.x * 4 + b % 4;
                differ +=
                    std::memcmp(distance.data() + img * 8, p.distance[z * 16 + b].data(), 8) != 0;
                differ +=
                    std::memcmp(density.data() + img * 8, p.density[z * 16 + b].data(), 8) != 0;
            }
        EXPECT_EQ(differ, 0u) << "tile " << tiles[k];
    }

    // Frame 5: every slot is read by this frame's writes: a fifth tile cannot load.
    std::vector<ModelTileNeed> all;
    for (std::size_t k : {2u, 4u, 5u, 6u}) all.push_back({0, tiles[k], 0, 0});
    u.loads = {load(0)};
    try {
        atlas_frame(rig, u, all);
        ADD_FAILURE() << "a load into a full atlas was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("slots are all read by this frame's writes"),
                  std::string::npos)
            << e.what();
    }
}

TEST_F(WorldAtlasGpu, TheIndirectionIsUploadedWhenItChanges) {
    test::WorldRig rig(ctx(), test::test_world_settings());
    const WorldVolumeSettings& s = rig.atlas.settings();
    const std::size_t cells = std::size_t(s.cells.x) * s.cells.y * s.cells.z;
    auto read = [&]() {
        const auto bytes = gpu::readback_image(ctx(), rig.atlas.indirection());
        std::vector<std::uint16_t> v(cells);
        std::memcpy(v.data(), bytes.data(), cells * 2);
        return v;
    };
    // Before any update every cell is empty.
    EXPECT_EQ(read(), std::vector<std::uint16_t>(cells, indirection_empty));
    // Several frames through a ring of two: each changed indirection lands whole.
    for (std::uint16_t round = 0; round < 4; ++round) {
        std::vector<std::uint16_t> ind(cells);
        for (std::size_t i = 0; i < cells; ++i)
            ind[i] = (i + round) % 3 == 0 ? indirection_empty
                                          : std::uint16_t((i * 7 + round) % s.atlas_tiles);
        WorldFrameUpdate u;
        u.indirection = ind;
        u.indirection_changed = true;
        rig.record(u);
        EXPECT_EQ(read(), ind) << "round " << round;
        // Unchanged: the next frame's (different) texels are not uploaded.
        std::vector<std::uint16_t> other(cells, 0);
        u.indirection = other;
        u.indirection_changed = false;
        rig.record(u);
        EXPECT_EQ(read(), ind) << "round " << round;
    }
}

TEST_F(WorldAtlasGpu, BadInputIsRefusedNamingItAndNothingIsRecorded) {
    test::WorldRig rig(ctx(), test::test_world_settings(), 8);
    test::TestModel sphere = test::bake_test_model(test::soft_sphere_recipe(30.0), 4.0, "sphere");
    const auto records = test::model_records({&sphere});
    std::vector<InstanceRecord> instances{test::place(0, {-30.0f, 0.0f, 0.0f},
                                                      glm::quat(1, 0, 0, 0), 1.0f,
                                                      test::material(glm::vec3(0.9f), 0.05f, 1))};
    const std::size_t cells = 4 * 2 * 3;
    std::vector<std::uint16_t> indirection(cells, indirection_empty);
    indirection[5] = 3;
    auto base = [&]() {
        WorldFrameUpdate u;
        u.models = records;
        u.instances = instances;
        u.indirection = indirection;
        u.indirection_changed = true;
        u.writes = {TileWrite{glm::uvec3(1, 1, 0), 3, {0}}};
        return u;
    };
    auto expect_refused = [&](const WorldFrameUpdate& u, const std::string& part) {
        const std::string message = refused(rig, u);
        EXPECT_NE(message.find(part), std::string::npos) << "message: '" << message << "'";
        // Nothing changed: no tile loaded, no write recorded, the indirection still empty.
        EXPECT_EQ(rig.atlas.stats().loads, 0u);
        EXPECT_EQ(rig.pass.last_staging(), nullptr);
        const auto bytes = gpu::readback_image(ctx(), rig.atlas.indirection());
        std::vector<std::uint16_t> v(cells);
        std::memcpy(v.data(), bytes.data(), cells * 2);
        EXPECT_EQ(v, std::vector<std::uint16_t>(cells, indirection_empty));
    };
    // A write that reads model tiles nobody loaded.
    expect_refused(base(), "write 0 (cell (1, 1, 0)): instance 0 needs tile");
    expect_refused(base(), "neither resident in the fog model atlas nor loaded this frame");
    // An atlas slot beyond the atlas of 24.
    {
        WorldFrameUpdate u = base();
        u.writes[0].atlas_tile = 30;
        expect_refused(u, "write 0 (cell (1, 1, 0)): atlas tile 30 is beyond the atlas of 24");
    }
    // More writes than the budget (24 a frame).
    {
        WorldFrameUpdate u = base();
        for (std::uint16_t i = 0; i < 24; ++i) u.writes.push_back({glm::uvec3(0), i, {}});
        expect_refused(u, "25 tile writes: more than the budget of 24");
    }
    // The same slot written twice.
    {
        WorldFrameUpdate u = base();
        u.writes.push_back({glm::uvec3(2, 0, 0), 3, {}});
        expect_refused(u, "write 1 (cell (2, 0, 0)): atlas tile 3 is written twice");
    }
    // A cell outside the grid.
    {
        WorldFrameUpdate u = base();
        u.writes[0].cell = glm::uvec3(4, 0, 0);
        expect_refused(u, "write 0 (cell (4, 0, 0)): the cell is outside the grid");
    }
    // An indirection pointing past the atlas, and one of the wrong size.
    {
        WorldFrameUpdate u = base();
        std::vector<std::uint16_t> bad = indirection;
        bad[7] = 24;
        u.indirection = bad;
        u.loads = test::load_all({&sphere});
        expect_refused(u, "indirection of cell (3, 1, 0): tile address 24 is beyond the atlas");
        std::vector<std::uint16_t> short_one(cells - 1, indirection_empty);
        u.indirection = short_one;
        expect_refused(u, "indirection of 23 texels for a grid of 4 x 2 x 3 = 24 cells");
    }
    // Instances the composite cannot use.
    auto with_instance = [&](InstanceRecord r) {
        WorldFrameUpdate u = base();
        instances[0] = r;
        u.instances = instances;
        u.loads = test::load_all({&sphere});
        return u;
    };
    const InstanceRecord good = instances[0];
    {
        InstanceRecord r = good;
        r.world_to_model[3][0] = std::numeric_limits<float>::quiet_NaN();
        expect_refused(with_instance(r),
                       "write 0 (cell (1, 1, 0)): instance 0.world_to_model: not finite");
        r = good;
        r.scale = 0.0f;
        expect_refused(with_instance(r), "instance 0.scale: 0: must be finite and > 0");
        r = good;
        r.material.extinction_per_m = 10.0f;
        expect_refused(with_instance(r), "instance 0.material.extinction_per_m: 10");
        r = good;
        r.material.noise_type = 4;
        expect_refused(with_instance(r), "instance 0.material.noise_type: 4");
        r = good;
        r.material.danger = DangerClass(3);
        expect_refused(with_instance(r), "instance 0.material.danger: 3: not a danger class");
        r = good;
        r.model = 3;
        expect_refused(with_instance(r), "instance 0.model: model index 3 is not listed");
    }
    instances[0] = good;
    // A load of a tile that is not compressed.
    {
        WorldFrameUpdate u = base();
        std::uint64_t plain = 0;
        while (plain < sphere.file->tiles().size() &&
               sphere.file->tiles()[plain].kind == voxel::TileKind::compressed)
            ++plain;
        if (plain < sphere.file->tiles().size()) {
            u.loads = {ModelTileLoad{0, plain, &sphere.payloads[0]}};
            expect_refused(u, "only compressed tiles load");
        }
        u.loads = {ModelTileLoad{0, 1u << 20, &sphere.payloads[0]}};
        expect_refused(u, "load 0: model 0 has");
    }
    // And the same update, well formed, is accepted and recorded.
    WorldFrameUpdate ok = base();
    ok.loads = test::load_all({&sphere});
    rig.record(ok);
    EXPECT_GT(rig.atlas.stats().loads, 0u);
    EXPECT_NE(rig.pass.last_staging(), nullptr);
}

TEST_F(WorldAtlasGpu, AModelReplacedUnderItsIndexKeepsNoneOfTheOldTiles) {
    // The CPU side may reuse a model index for another model once no instance uses the old
    // one: its slots are freed, and the tables are the new model's. Threshold: exact.
    test::WorldRig rig(ctx(), test::test_world_settings(), 8);
    test::TestModel sphere = test::bake_test_model(test::soft_sphere_recipe(30.0), 4.0, "sphere");
    test::TestModel box = test::bake_test_model(test::carved_box_recipe(), 4.0, "box");
    WorldFrameUpdate u;
    auto records = test::model_records({&sphere});
    u.models = records;
    u.loads = test::load_all({&sphere});
    const std::size_t sphere_loads = std::min<std::size_t>(u.loads.size(), 8);
    u.loads.resize(sphere_loads);
    atlas_frame(rig, u, {});
    EXPECT_EQ(rig.atlas.stats().resident, sphere_loads);
    // Index 0 is now the box; nothing of the sphere may be read as the box's.
    auto box_records = test::model_records({&box});
    u.models = box_records;
    u.loads.clear();
    atlas_frame(rig, u, {});
    EXPECT_EQ(rig.atlas.stats().resident, 0u);
    const auto table = read_table(rig);
    ASSERT_GE(table.size(), box.file->tiles().size());
    for (std::size_t t = 0; t < box.file->tiles().size(); ++t) {
        const voxel::TileEntry& e = box.file->tiles()[t];
        const std::uint32_t expected =
            e.kind == voxel::TileKind::compressed ? shd::WORLD_MODEL_TILE_ABSENT
            : e.kind == voxel::TileKind::uniform  ? shd::WORLD_MODEL_TILE_UNIFORM
                                                  : shd::WORLD_MODEL_TILE_EMPTY;
        EXPECT_EQ(table[t].x, expected) << "tile " << t;
    }
    // And the box's tiles load into the freed slots.
    u.loads = test::load_all({&box});
    atlas_frame(rig, u, {});
    EXPECT_EQ(rig.atlas.stats().resident, u.loads.size());
    EXPECT_EQ(rig.atlas.stats().evictions, 0u);
}

TEST_F(WorldAtlasGpu, MemoryStaysFlatOverManyFrames) {
    // 160 frames of changing work through a ring of two: 1 to 6 writes, model tiles loaded
    // and evicted from an atlas of 6 slots, the indirection changed every frame. Threshold:
    // exact; every buffer settles at its largest frame's need (growth retires the old one
    // through the ring), so after the first frames that saw the largest need the total of
    // Context::memory_report() never moves.
    test::WorldRig rig(ctx(), test::test_world_settings(), 6);
    test::TestModel sphere = test::bake_test_model(test::soft_sphere_recipe(30.0), 4.0, "sphere");
    const auto records = test::model_records({&sphere});
    const auto tiles = compressed_tiles(sphere);
    std::vector<InstanceRecord> instances{test::place(0, {-30.0f, 0.0f, 0.0f},
                                                      glm::quat(1, 0, 0, 0), 1.0f,
                                                      test::material(glm::vec3(0.9f), 0.05f, 1))};
    const std::size_t cells = 4 * 2 * 3;
    auto total = [&]() {
        std::uint64_t t = 0;
        for (const auto& r : ctx().memory_report()) t += r.bytes;
        return t;
    };
    std::uint64_t settled = 0;
    std::vector<std::uint16_t> ind(cells, indirection_empty);
    for (std::uint32_t f = 0; f < 160; ++f) {
        WorldFrameUpdate u;
        u.models = records;
        u.instances = instances;
        // the cells of x = 0 (those the sphere at -30 m cannot reach need no tile): no model
        // tile is needed, so any loads are free to rotate through the slots
        const std::uint32_t n = 1 + f % 6;
        for (std::uint32_t w = 0; w < n; ++w) {
            const glm::uvec3 cell(3, w % 2, (w / 2) % 3);
            u.writes.push_back({cell, std::uint16_t((f + w) % 24), {}});
        }
        for (std::uint32_t k = 0; k < 1 + f % 3; ++k) {
            const std::uint64_t t = tiles[(f * 3 + k) % tiles.size()];
            u.loads.push_back({0, t, &sphere.payloads[t]});
        }
        ind[f % cells] = std::uint16_t(f % 24);
        u.indirection = ind;
        u.indirection_changed = true;
        rig.record(u);
        if (f == 29) settled = total();
        if (f > 29) {
            ASSERT_EQ(total(), settled) << "frame " << f;
        }
    }
    EXPECT_GT(rig.atlas.stats().evictions, 50u);  // the slots did rotate
}

}  // namespace
}  // namespace brume
