// brume::FogWorld as a game drives it: stable ids, every refusal naming the instance and the
// field with the world left as it was, the instance limit, settings it cannot use, and the
// frame's update and report.
#include <cmath>
#include <fstream>
#include <limits>

#include <glm/gtc/quaternion.hpp>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "brume/error.h"
#include "brume/fog_world.h"
#include "support/test_files.h"
#include "world/world_fixtures.h"
#include "world/world_state.h"

namespace brume {
namespace {

using test::error_message_of;
using ::testing::HasSubstr;

constexpr float k_nan = std::numeric_limits<float>::quiet_NaN();
constexpr float k_inf = std::numeric_limits<float>::infinity();

WorldVolumeSettings small_world() {
    WorldVolumeSettings s;
    s.cells = {8u, 4u, 8u};
    s.origin_m = {-960.0f, -240.0f, -960.0f};
    s.atlas_tiles = 512;
    s.tile_updates_per_frame = 64;  // one frame writes a small model's cells
    s.max_instances = 4;
    s.model_cache_bytes = 4u << 20;
    s.model_tile_loads_per_frame = 64;
    return s;
}

class FogWorldTest : public test::TempDirTest {
protected:
    void SetUp() override {
        TempDirTest::SetUp();
        model_ = path("small.brumefog");
        test::write_layout_model(model_, test::all_of(glm::uvec3(2u), voxel::TileKind::compressed));
    }
    FogInstanceDesc desc() const {
        FogInstanceDesc d;
        d.model = model_;
        d.position = {0.0f, 200.0f, 0.0f};
        return d;
    }
    // What a refused call must leave as it was.
    struct Snapshot {
        FogWorldStats stats;
        std::vector<std::uint16_t> indirection;
    };
    static Snapshot snapshot(const FogWorld& w) {
        const auto t = w.state().grid.indirection();
        return {w.stats(), {t.begin(), t.end()}};
    }
    static void expect_same(const Snapshot& a, const Snapshot& b) {
        EXPECT_EQ(a.stats.instances, b.stats.instances);
        EXPECT_EQ(a.stats.models, b.stats.models);
        EXPECT_EQ(a.stats.dirty_cells, b.stats.dirty_cells);
        EXPECT_EQ(a.stats.allocated_tiles, b.stats.allocated_tiles);
        EXPECT_EQ(a.indirection, b.indirection);
    }
    std::string model_;
};

TEST_F(FogWorldTest, IdsAreStableAndNeverReused) {
    FogWorld world(small_world());
    const FogInstanceId a = world.spawn(desc());
    const FogInstanceId b = world.spawn(desc());
    EXPECT_NE(a, b);
    EXPECT_NE(a.value, 0u);
    world.remove(a);
    EXPECT_FALSE(world.contains(a));
    const FogInstanceId c = world.spawn(desc());  // takes a's slot, with a new generation
    EXPECT_NE(c, a);
    EXPECT_TRUE(world.contains(b));
    EXPECT_TRUE(world.contains(c));
    EXPECT_THAT(error_message_of([&] {
                    world.move(a, {}, {1, 0, 0, 0}, 1.0f);
                }),
                HasSubstr("no such instance"));
    EXPECT_EQ(world.stats().models, 1u) << "one file for every instance of it";
}

// The harmful instances (the barrier's "is there fog to find") are counted as spawns,
// material changes and removals make them, and a refused change leaves the count.
TEST_F(FogWorldTest, HarmfulInstancesAreCounted) {
    FogWorld world(small_world());
    FogInstanceDesc dangerous = desc();
    dangerous.material.danger = DangerClass::dangerous;
    const FogInstanceId a = world.spawn(desc());
    const FogInstanceId b = world.spawn(dangerous);
    EXPECT_EQ(world.stats().harmful_instances, 1u);
    FogMaterial deadly;
    deadly.danger = DangerClass::deadly;
    world.set_material(a, deadly);
    EXPECT_EQ(world.stats().harmful_instances, 2u);
    world.set_material(b, desc().material);
    EXPECT_EQ(world.stats().harmful_instances, 1u);
    FogMaterial bad = deadly;
    bad.extinction_per_m = -1.0f;
    EXPECT_THROW(world.set_material(b, bad), Error);
    EXPECT_EQ(world.stats().harmful_instances, 1u);
    world.remove(a);
    EXPECT_EQ(world.stats().harmful_instances, 0u);
    world.clear();
    EXPECT_EQ(world.stats().harmful_instances, 0u);
}

TEST_F(FogWorldTest, RefusedSpawnsNameTheFieldAndChangeNothing) {
    FogWorld world(small_world());
    world.spawn(desc());
    world.update(glm::vec3(0.0f));
    const Snapshot before = snapshot(world);
    const auto refused = [&](const std::string& what, auto change, const std::string& expected) {
        FogInstanceDesc d = desc();
        change(d);
        const std::string message = error_message_of([&] { world.spawn(d, "fog_instances[7]"); });
        EXPECT_THAT(message, HasSubstr("fog_instances[7]")) << what;
        EXPECT_THAT(message, HasSubstr(expected)) << what;
        expect_same(before, snapshot(world));
    };
    refused(
        "no model", [](FogInstanceDesc& d) { d.model.clear(); }, "model");
    refused(
        "missing file", [&](FogInstanceDesc& d) { d.model = path("nowhere.brumefog"); },
        "model: " + path("nowhere.brumefog") + ": cannot open");
    const std::string corrupt = path("corrupt.brumefog");
    std::ofstream(corrupt, std::ios::binary) << std::string(300, 'x');
    refused(
        "corrupt file", [&](FogInstanceDesc& d) { d.model = corrupt; }, "not a Brume fog model");
    refused(
        "position", [](FogInstanceDesc& d) { d.position.y = k_nan; }, "position: not finite");
    refused(
        "rotation", [](FogInstanceDesc& d) { d.rotation.x = k_inf; }, "rotation: not finite");
    refused(
        "non-unit rotation",
        [](FogInstanceDesc& d) {
            d.rotation = {1.0f, 0.1f, 0.0f, 0.0f};
        },
        "rotation: the quaternion");
    refused(
        "zero scale", [](FogInstanceDesc& d) { d.scale = 0.0f; }, "scale: 0 is outside");
    refused(
        "negative scale", [](FogInstanceDesc& d) { d.scale = -2.0f; }, "scale: -2 is outside");
    refused(
        "infinite scale", [](FogInstanceDesc& d) { d.scale = k_inf; }, "scale: not finite");
    refused(
        "albedo", [](FogInstanceDesc& d) { d.material.scattering_albedo.g = 1.5f; },
        "material.albedo[1]: 1.5 is outside [0, 1]");
    refused(
        "extinction", [](FogInstanceDesc& d) { d.material.extinction_per_m = -0.1f; },
        "material.extinction: -0.1 is outside");
    refused(
        "noise strength", [](FogInstanceDesc& d) { d.material.noise_strength = 2.0f; },
        "material.noise_strength: 2 is outside [0, 1]");
    refused(
        "noise type", [](FogInstanceDesc& d) { d.material.noise_type = 4; },
        "material.noise_type: 4 is outside [0, 3]");
    refused(
        "noise scale", [](FogInstanceDesc& d) { d.material.noise_scale_m = 0.0f; },
        "material.noise_scale: 0 is outside");
    refused(
        "danger", [](FogInstanceDesc& d) { d.material.danger = DangerClass(7); },
        "material.danger: unknown danger class 7");
    // Without a name the spawn is named by its model.
    FogInstanceDesc d = desc();
    d.scale = 0.0f;
    EXPECT_THAT(error_message_of([&] { world.spawn(d); }),
                HasSubstr("fog instance spawn (model " + model_ + "): scale"));
}

TEST_F(FogWorldTest, RefusedChangesNameTheInstanceAndKeepItsState) {
    FogWorld world(small_world());
    const FogInstanceId id = world.spawn(desc());
    world.update(glm::vec3(0.0f));
    world.state().cache.wait_idle();
    world.update(glm::vec3(0.0f));
    const Snapshot before = snapshot(world);
    const FogInstanceDesc kept = world.instance(id);
    const std::string name = "fog instance 0 (id " + std::to_string(id.value) + ")";
    EXPECT_THAT(error_message_of([&] {
                    world.move(id, {0, k_inf, 0}, {1, 0, 0, 0}, 1.0f);
                }),
                HasSubstr(name + ": position: not finite"));
    EXPECT_THAT(error_message_of([&] {
                    world.move(id, {}, {0.5f, 0.5f, 0, 0}, 1.0f);
                }),
                HasSubstr(name + ": rotation: the quaternion"));
    EXPECT_THAT(error_message_of([&] {
                    world.move(id, {}, {1, 0, 0, 0}, 0.0f);
                }),
                HasSubstr(name + ": scale"));
    FogMaterial bad;
    bad.scattering_albedo.r = -0.5f;
    EXPECT_THAT(error_message_of([&] { world.set_material(id, bad); }),
                HasSubstr(name + ": material.albedo[0]"));
    const FogInstanceDesc& now = world.instance(id);
    EXPECT_EQ(now.position, kept.position);
    EXPECT_EQ(now.rotation, kept.rotation);
    EXPECT_EQ(now.scale, kept.scale);
    EXPECT_EQ(now.material.scattering_albedo, kept.material.scattering_albedo);
    expect_same(before, snapshot(world));
    EXPECT_TRUE(world.update(glm::vec3(0.0f)).writes.empty()) << "nothing was made dirty";
    EXPECT_THAT(error_message_of([&] {
                    world.update({k_nan, 0, 0});
                }),
                HasSubstr("camera_position: not finite"));
}

TEST_F(FogWorldTest, ASceneSpawnsWholeOrNotAtAll) {
    FogWorld world(small_world());
    std::vector<FogInstanceDesc> scene(3, desc());
    scene[2].material.noise_strength = -1.0f;
    EXPECT_THAT(error_message_of([&] { world.spawn_all(scene); }),
                HasSubstr("media.fog_instances[2].material.noise_strength"));
    EXPECT_EQ(world.stats().instances, 0u) << "the two before it were removed";
    EXPECT_EQ(world.stats().models, 0u);
    EXPECT_EQ(world.stats().dirty_cells, 48u) << "their cells were made dirty, to empty";
    scene[2].material.noise_strength = 0.5f;
    EXPECT_EQ(world.spawn_all(scene).size(), 3u);
    EXPECT_EQ(world.stats().instances, 3u);
}

TEST_F(FogWorldTest, MoreInstancesThanTheLimitAreRefused) {
    FogWorld world(small_world());
    for (int i = 0; i < 4; ++i) world.spawn(desc());
    EXPECT_THAT(error_message_of([&] { world.spawn(desc(), "scene instance 4"); }),
                HasSubstr("scene instance 4: the world holds 4 instances, its max_instances"));
    EXPECT_EQ(world.stats().instances, 4u);
}

TEST_F(FogWorldTest, SettingsItCannotUseAreRefused) {
    const auto refused = [](auto change, const std::string& expected) {
        WorldVolumeSettings s = small_world();
        change(s);
        EXPECT_THAT(error_message_of([&] { FogWorld w(s); }), HasSubstr(expected));
    };
    refused([](WorldVolumeSettings& s) { s.cells.y = 0; }, "world.cells");
    refused([](WorldVolumeSettings& s) { s.cells = glm::uvec3(1024u); },
            "world.cells: 1024 x 1024 x 1024 = 1073741824 cells: at most 4194304");
    refused([](WorldVolumeSettings& s) { s.atlas_tiles = 40000; }, "world.atlas_tiles");
    refused([](WorldVolumeSettings& s) { s.cell_size_m = k_nan; }, "world.cell_size_m");
    refused([](WorldVolumeSettings& s) { s.model_tile_loads_per_frame = 0; },
            "world.model_tile_loads_per_frame");
    refused([](WorldVolumeSettings& s) { s.model_cache_bytes = 4096; }, "world.model_cache_bytes");
}

TEST_F(FogWorldTest, TheFrameUpdateAndItsReport) {
    FogWorld world(small_world());
    const FogInstanceId id = world.spawn(desc());
    const world::WorldFrameUpdate& first = world.update(glm::vec3(0.0f));
    EXPECT_TRUE(first.writes.empty()) << "the model tiles are still on their way";
    world.state().cache.wait_idle();
    const world::WorldFrameUpdate& u = world.update(glm::vec3(0.0f));
    // 2^3 tiles centred on the origin: 4 x 4 x 4 cells with the boundary margin, clipped to y.
    ASSERT_FALSE(u.writes.empty());
    EXPECT_TRUE(u.indirection_changed);
    EXPECT_EQ(u.indirection.size(), 8u * 4u * 8u);
    ASSERT_EQ(u.models.size(), 1u);
    EXPECT_NE(u.models[0].header, nullptr);
    for (const world::TileWrite& w : u.writes) {
        EXPECT_EQ(u.indirection[(w.cell.z * 4u + w.cell.y) * 8u + w.cell.x], w.atlas_tile);
        ASSERT_EQ(w.instances.size(), 1u);
        EXPECT_EQ(u.instances[w.instances[0]].model, 0u);
    }
    EXPECT_EQ(u.loads.size(), 8u);
    const FogWorldStats st = world.stats();
    EXPECT_EQ(st.instances, 1u);
    EXPECT_EQ(st.own_tiles, std::uint32_t(u.writes.size()));
    EXPECT_EQ(st.cache_loads, 8u);
    EXPECT_EQ(st.cache_resident_bytes, 8u * voxel::FOG_TILE_PAYLOAD_BYTES);
    EXPECT_EQ(st.indirection_bytes, 8u * 4u * 8u * 2u);
    EXPECT_GT(st.cpu_bytes, st.indirection_bytes);
    // The instance's record follows a move.
    world.move(id, {100.0f, 200.0f, 0.0f}, {1, 0, 0, 0}, 2.0f);
    EXPECT_EQ(world.state().instances.records()[0].scale, 2.0f);
    EXPECT_FLOAT_EQ(world.state().instances.records()[0].world_to_model[3][0], -50.0f);
    world.clear();
    EXPECT_EQ(world.stats().instances, 0u);
    EXPECT_EQ(world.stats().models, 0u);
}

TEST_F(FogWorldTest, WarningsWithoutASinkAreKept) {
    FogWorld world(small_world());
    FogInstanceDesc d = desc();
    d.position.x = 2000.0f;  // half outside +x
    world.spawn(d);
    const auto warnings = world.take_warnings();
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_THAT(warnings[0], HasSubstr("fog instance 0"));
    EXPECT_TRUE(world.take_warnings().empty());
}

}  // namespace
}  // namespace brume
