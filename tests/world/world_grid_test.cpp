// The world grid: the allocator's books under random spawn / move / material / remove steps
// against a rebuild from scratch, uniform tiles shared, the frame budget nearest first, a full
// atlas, and cells written only once their model tiles are resident.
#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <condition_variable>
#include <mutex>
#include <random>
#include <set>

#include <fmt/format.h>
#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include "brume/fog_world.h"
#include "support/test_files.h"
#include "world/world_fixtures.h"
#include "world/world_state.h"

namespace brume::world {
namespace {

// 16 x 8 x 16 cells of 240 m (16 m voxels, as the talk's), the origin a cell corner.
WorldVolumeSettings test_world(std::uint32_t atlas_tiles = 2048) {
    WorldVolumeSettings s;
    s.cells = {16u, 8u, 16u};
    s.origin_m = {-1920.0f, -240.0f, -1920.0f};
    s.atlas_tiles = atlas_tiles;
    s.tile_updates_per_frame = 32;
    s.max_instances = 256;
    s.model_cache_bytes = 16u << 20;
    s.model_tile_loads_per_frame = 256;
    return s;
}

// Where a model of n^3 tiles (n x 240 m, centred on its origin) lies with its lattice on the
// cells from `corner` on.
glm::vec3 aligned(const WorldVolumeSettings& s, glm::ivec3 corner, glm::uvec3 tiles) {
    return s.origin_m + glm::vec3(corner) * s.cell_size_m + glm::vec3(tiles) * 120.0f;
}

// Updates until no cell is dirty (the loader finishing between frames); the frames it took,
// or -1 after `max_frames`.
int drain(FogWorld& w, glm::vec3 camera, int max_frames = 1000) {
    for (int f = 0; f < max_frames; ++f) {
        w.update(camera);
        if (w.state().grid.dirty_cells() == 0) return f + 1;
        w.state().cache.wait_idle();
    }
    return -1;
}

std::string joined(const std::vector<std::string>& problems) {
    std::string out;
    for (const std::string& p : problems) out += p + "\n";
    return out;
}

FogMaterial material(float albedo, DangerClass danger = DangerClass::none) {
    FogMaterial m;
    m.scattering_albedo = glm::vec3(albedo);
    m.danger = danger;
    return m;
}

// Problems with `world`'s indirection against a world built from scratch with the same
// instances: the same cells empty, and the same cells sharing a slot (slot numbers depend on
// the order of allocation, so the partition is compared: one slot here is one slot there).
std::vector<std::string> compare_with_fresh_world(const FogWorld& world) {
    FogWorld fresh(world.settings());
    const FogInstances& in = world.state().instances;
    for (std::uint32_t s = 0; s < in.slot_count(); ++s)
        if (in.live(s)) fresh.spawn(in.desc(s));
    std::vector<std::string> problems;
    if (drain(fresh, glm::vec3(0.0f)) < 0) return {"the fresh world never drained"};
    const auto a = world.state().grid.indirection(), b = fresh.state().grid.indirection();
    std::vector<int> a_to_b(indirection_address_mask + 1, -1),
        b_to_a(indirection_address_mask + 1, -1);
    for (std::size_t c = 0; c < a.size() && problems.size() < 20; ++c) {
        if ((a[c] == indirection_empty) != (b[c] == indirection_empty)) {
            problems.push_back(
                fmt::format("cell {}: {:#06x} here, {:#06x} from scratch", c, a[c], b[c]));
            continue;
        }
        if (a[c] == indirection_empty) continue;
        if (a_to_b[a[c]] == -1 && b_to_a[b[c]] == -1) {
            a_to_b[a[c]] = b[c];
            b_to_a[b[c]] = a[c];
        } else if (a_to_b[a[c]] != b[c] || b_to_a[b[c]] != a[c]) {
            problems.push_back(fmt::format(
                "cell {}: slot {} here, {} from scratch, shared differently", c, a[c], b[c]));
        }
    }
    if (world.stats().allocated_tiles != fresh.stats().allocated_tiles)
        problems.push_back(fmt::format("{} tiles here, {} from scratch",
                                       world.stats().allocated_tiles,
                                       fresh.stats().allocated_tiles));
    return problems;
}

class WorldGridTest : public test::TempDirTest {
protected:
    void SetUp() override {
        TempDirTest::SetUp();
        shell_ = path("shell.brumefog");
        test::write_layout_model(shell_, test::shell_model(6));
        cube_ = path("cube.brumefog");
        test::write_layout_model(cube_, test::all_of(glm::uvec3(6u), voxel::TileKind::uniform));
        small_ = path("small.brumefog");
        test::write_layout_model(small_, test::all_of(glm::uvec3(2u), voxel::TileKind::compressed));
        sparse_ = path("sparse.brumefog");
        test::write_layout_model(sparse_, test::sparse_model());
        empty_ = path("empty.brumefog");
        test::write_layout_model(empty_, test::all_of({2u, 1u, 2u}, voxel::TileKind::empty));
    }
    FogInstanceDesc desc(const std::string& model, glm::vec3 position, FogMaterial m = {}) const {
        FogInstanceDesc d;
        d.model = model;
        d.position = position;
        d.material = m;
        return d;
    }
    std::string shell_, cube_, small_, sparse_, empty_;
};

TEST_F(WorldGridTest, RandomStepsKeepTheBooksAndMatchARebuild) {
    const WorldVolumeSettings s = test_world();
    FogWorld world(s);
    struct Model {
        std::string path;
        glm::uvec3 tiles;
    };
    const Model models[] = {{shell_, glm::uvec3(6u)},
                            {cube_, glm::uvec3(6u)},
                            {small_, glm::uvec3(2u)},
                            {sparse_, {4u, 1u, 4u}},
                            {empty_, {2u, 1u, 2u}}};
    const FogMaterial materials[] = {material(0.9f), material(0.5f, DangerClass::dangerous),
                                     material(0.9f)};
    std::mt19937 rng(20261215u);
    const auto uniform = [&](float lo, float hi) {
        return std::uniform_real_distribution<float>(lo, hi)(rng);
    };
    // Half of the placements on the cells (where uniform cells appear), half anywhere, turned
    // any way, some reaching outside the world.
    const auto transform = [&](const Model& m, glm::vec3& position, glm::quat& rotation,
                               float& scale) {
        if (rng() % 2 == 0) {
            const glm::ivec3 corner(int(rng() % 14) - 2, int(rng() % 6) - 1, int(rng() % 14) - 2);
            position = aligned(s, corner, m.tiles);
            rotation = glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
            scale = 1.0f;
        } else {
            position = {uniform(-2400.0f, 2400.0f), uniform(-400.0f, 2000.0f),
                        uniform(-2400.0f, 2400.0f)};
            rotation = glm::normalize(
                glm::quat(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)));
            const float scales[] = {0.5f, 1.0f, 1.5f};
            scale = scales[rng() % 3];
        }
    };

    std::vector<FogInstanceId> live;
    std::uint32_t most_reuse = 0, most_own = 0, steps_with_uniform = 0;
    const int steps = 2000;
    for (int step = 0; step < steps; ++step) {
        const std::uint32_t op = rng() % 10;
        if (live.empty() || (op < 4 && live.size() < 24)) {
            const Model& m = models[rng() % 5];
            FogInstanceDesc d = desc(m.path, {});
            transform(m, d.position, d.rotation, d.scale);
            d.material = materials[rng() % 3];
            live.push_back(world.spawn(d));
        } else if (op < 7) {
            const FogInstanceId id = live[rng() % live.size()];
            const std::string& path = world.instance(id).model;
            const Model& m = *std::find_if(std::begin(models), std::end(models),
                                           [&](const Model& x) { return x.path == path; });
            glm::vec3 p;
            glm::quat r;
            float scale = 1.0f;
            transform(m, p, r, scale);
            world.move(id, p, r, scale);
        } else if (op < 8) {
            world.set_material(live[rng() % live.size()], materials[rng() % 3]);
        } else {
            const std::size_t i = rng() % live.size();
            world.remove(live[i]);
            live.erase(live.begin() + std::ptrdiff_t(i));
        }
        const glm::vec3 camera(uniform(-2000, 2000), uniform(0, 1000), uniform(-2000, 2000));
        ASSERT_GT(drain(world, camera), 0) << "step " << step;
        const WorldGrid& grid = world.state().grid;
        const auto books = grid.check_invariants();
        ASSERT_TRUE(books.empty()) << "step " << step << ":\n" << joined(books);
        const auto rebuild =
            grid.compare_with_rebuild(world.state().instances, world.state().cache);
        ASSERT_TRUE(rebuild.empty()) << "step " << step << ":\n" << joined(rebuild);
        if (step % 50 == 49) {
            const auto fresh = compare_with_fresh_world(world);
            ASSERT_TRUE(fresh.empty()) << "step " << step << ":\n" << joined(fresh);
        }
        const FogWorldStats st = world.stats();
        EXPECT_EQ(st.dropped_cells, 0u) << "the atlas is large enough for every cell";
        most_reuse = std::max(most_reuse, st.uniform_reuse);
        most_own = std::max(most_own, st.own_tiles);
        steps_with_uniform += st.uniform_tiles > 0 ? 1u : 0u;
    }
    std::printf(
        "random steps: %d, most uniform reuse %u, most own tiles %u, steps with a "
        "uniform slot %u\n",
        steps, most_reuse, most_own, steps_with_uniform);
    // The run must have exercised what it checks: shared uniform slots and own tiles.
    EXPECT_GT(most_reuse, 10u);
    EXPECT_GT(most_own, 100u);
    EXPECT_GT(steps_with_uniform, std::uint32_t(steps / 4));
    world.clear();
    ASSERT_GT(drain(world, glm::vec3(0.0f)), 0);
    EXPECT_EQ(world.stats().allocated_tiles, 0u) << "no tile leaked";
    EXPECT_EQ(world.stats().models, 0u) << "every model closed with its last instance";
    for (const std::uint16_t t : world.state().grid.indirection()) {
        ASSERT_EQ(t, indirection_empty);
    }
}

TEST_F(WorldGridTest, MemoryIsFlatOverThousandsOfFrames) {
    const WorldVolumeSettings s = test_world();
    FogWorld world(s);
    std::vector<FogInstanceId> ids;
    std::vector<glm::vec3> base;
    for (int i = 0; i < 12; ++i) {
        const glm::vec3 p(-1600.0f + 280.0f * float(i), 300.0f + 40.0f * float(i % 3),
                          -1200.0f + 200.0f * float(i % 5));
        ids.push_back(world.spawn(desc(i % 2 ? small_ : shell_, p)));
        base.push_back(p);
    }
    // 3 instances a frame swing to and fro over 300 m (a period of 628 frames), the camera
    // circles (3142 frames): the structures settle at their largest frame's need (measured:
    // by frame 2000, as the cache's resident tiles reach all those the instances read), then
    // stay there.
    std::uint64_t settled = 0;
    for (int frame = 0; frame < 5000; ++frame) {
        for (int k = 0; k < 3; ++k) {
            const std::size_t i = std::size_t(frame * 3 + k) % ids.size();
            const float t = 0.01f * float(frame);
            world.move(ids[i], base[i] + glm::vec3(150.0f * std::sin(t + float(i)), 0.0f, 0.0f),
                       glm::quat(1, 0, 0, 0), 1.0f);
        }
        const float a = 0.002f * float(frame);
        world.update(glm::vec3(1500.0f * std::cos(a), 400.0f, 1500.0f * std::sin(a)));
        world.state().cache.wait_idle();
        if (frame == 2500) settled = world.stats().cpu_bytes;
    }
    const FogWorldStats st = world.stats();
    std::printf("memory over 5000 frames: %llu bytes at frame 2500, %llu at 5000\n",
                static_cast<unsigned long long>(settled),
                static_cast<unsigned long long>(st.cpu_bytes));
    // Nothing grows once settled: the same bytes (capacities never shrink, and a growth would
    // be a leak of the frame's working space).
    EXPECT_EQ(st.cpu_bytes, settled);
    EXPECT_LE(st.cache_resident_bytes, s.model_cache_bytes);
}

TEST_F(WorldGridTest, IdenticalUniformCellsShareOneSlot) {
    const WorldVolumeSettings s = test_world();
    FogWorld world(s);
    // The shell's 4^3 uniform tiles inside 6^3 on the cells 1..6: a cell reads its own tile and,
    // through the boundary margin, its neighbours, so the cells over tiles 2 and 3 are uniform
    // (2^3 of them); the 8^3 cells its bounds touch less those 8 have tiles of their own.
    const FogInstanceId a = world.spawn(desc(shell_, aligned(s, {1, 1, 1}, glm::uvec3(6u))));
    ASSERT_GT(drain(world, glm::vec3(0.0f)), 0);
    FogWorldStats st = world.stats();
    EXPECT_EQ(st.uniform_cells, 8u);
    EXPECT_EQ(st.uniform_tiles, 1u);
    EXPECT_EQ(st.uniform_reuse, 7u);
    EXPECT_EQ(st.own_tiles, 8u * 8u * 8u - 8u);
    EXPECT_EQ(st.allocated_tiles, st.own_tiles + 1u);
    // The same model and material elsewhere: the same slot.
    const FogInstanceId b = world.spawn(desc(shell_, aligned(s, {9, 1, 9}, glm::uvec3(6u))));
    ASSERT_GT(drain(world, glm::vec3(0.0f)), 0);
    st = world.stats();
    EXPECT_EQ(st.uniform_cells, 16u);
    EXPECT_EQ(st.uniform_tiles, 1u);
    EXPECT_EQ(st.uniform_reuse, 15u);
    // Another material is another value.
    world.set_material(b, material(0.3f));
    ASSERT_GT(drain(world, glm::vec3(0.0f)), 0);
    st = world.stats();
    EXPECT_EQ(st.uniform_tiles, 2u);
    EXPECT_EQ(st.uniform_reuse, 14u);
    world.remove(a);
    ASSERT_GT(drain(world, glm::vec3(0.0f)), 0);
    st = world.stats();
    EXPECT_EQ(st.uniform_cells, 8u);
    EXPECT_EQ(st.uniform_tiles, 1u);
    EXPECT_EQ(st.own_tiles, 8u * 8u * 8u - 8u);
    EXPECT_TRUE(world.state().grid.check_invariants().empty());
    // Turned by 45 degrees each cell reads several tiles; still the rebuild's.
    world.move(b, aligned(s, {9, 1, 9}, glm::uvec3(6u)),
               glm::angleAxis(glm::radians(45.0f), glm::vec3(0, 1, 0)), 1.0f);
    ASSERT_GT(drain(world, glm::vec3(0.0f)), 0);
    EXPECT_GT(world.stats().uniform_cells, 0u);
    EXPECT_TRUE(world.state()
                    .grid.compare_with_rebuild(world.state().instances, world.state().cache)
                    .empty());
}

TEST_F(WorldGridTest, EmptyTilesNeedNoSlot) {
    FogWorld world(test_world());
    world.spawn(desc(empty_, {0.0f, 500.0f, 0.0f}));
    ASSERT_GT(drain(world, glm::vec3(0.0f)), 0);
    EXPECT_EQ(world.stats().allocated_tiles, 0u);
    // The sparse model: only the cells that read its one compressed tile have tiles.
    world.spawn(desc(sparse_, aligned(world.settings(), {4, 2, 4}, {4u, 1u, 4u})));
    ASSERT_GT(drain(world, glm::vec3(0.0f)), 0);
    const FogWorldStats st = world.stats();
    // Tile (1, 0, 2) on cells (5, 2, 6): it and its 26 neighbours read it through the margin.
    EXPECT_EQ(st.own_tiles, 27u);
    EXPECT_EQ(st.uniform_tiles, 0u);
    EXPECT_EQ(st.cache_loads, 1u) << "one compressed tile, loaded once for all 27 writes";
}

TEST_F(WorldGridTest, TheFramesBudgetGoesToTheNearestCellsFirst) {
    WorldVolumeSettings s = test_world();
    s.tile_updates_per_frame = 16;
    FogWorld world(s);
    // Uniform tiles only: no cell waits for a load, so the budget alone decides the order.
    world.spawn(desc(cube_, aligned(s, {1, 1, 1}, glm::uvec3(6u))));
    const glm::vec3 camera = s.origin_m + glm::vec3(300.0f, 400.0f, 2000.0f);
    const WorldGrid& grid = world.state().grid;
    const auto distance = [&](glm::uvec3 c) {
        const glm::vec3 lo = s.origin_m + glm::vec3(c) * s.cell_size_m;
        return glm::length(glm::max(glm::max(lo - camera, camera - lo - s.cell_size_m), 0.0f));
    };
    int frames = 0;
    while (grid.dirty_cells() > 0 && frames < 200) {
        const WorldFrameUpdate& u = world.update(camera);
        ++frames;
        ASSERT_LE(u.writes.size(), 16u);
        if (grid.dirty_cells() > 0) {
            ASSERT_EQ(u.writes.size(), 16u) << "a frame with work left uses its budget";
        }
        float written = 0.0f;
        for (std::size_t i = 0; i < u.writes.size(); ++i) {
            const float d = distance(u.writes[i].cell);
            if (i > 0) {
                EXPECT_GE(d, distance(u.writes[i - 1].cell)) << "in order, nearest first";
            }
            written = std::max(written, d);
        }
        for (std::uint32_t c = 0; c < grid.cell_count(); ++c)
            if (grid.dirty(c)) {
                ASSERT_GE(distance(grid.cell_at(c)), written);
            }
    }
    EXPECT_EQ(grid.dirty_cells(), 0u);
    // 8^3 cells less the 4^3 uniform ones (one slot, one write) at 16 a frame.
    EXPECT_EQ(world.stats().own_tiles, 512u - 64u);
    EXPECT_EQ(frames, int((512 - 64 + 1 + 15) / 16));
}

TEST_F(WorldGridTest, AFullAtlasDropsTheFarthestCellsWarnsOnceAndRecovers) {
    const WorldVolumeSettings s = test_world(64);
    std::vector<std::string> warnings;
    FogWorld world(s, [&](const std::string& w) { warnings.push_back(w); });
    const WorldGrid& grid = world.state().grid;
    const FogInstanceId big = world.spawn(desc(cube_, aligned(s, {1, 1, 1}, glm::uvec3(6u))));
    const auto distance = [&](std::uint32_t c, glm::vec3 camera) {
        const glm::vec3 lo = s.origin_m + glm::vec3(grid.cell_at(c)) * s.cell_size_m;
        return glm::length(glm::max(glm::max(lo - camera, camera - lo - s.cell_size_m), 0.0f));
    };
    // With the atlas full, every cell that holds a tile is at least as near as every cell
    // still waiting for one.
    const auto nearest_hold = [&](glm::vec3 camera) {
        float held = 0.0f, waiting = std::numeric_limits<float>::infinity();
        for (std::uint32_t c = 0; c < grid.cell_count(); ++c) {
            if (grid.holds(c) == WorldGrid::Holds::own) held = std::max(held, distance(c, camera));
            if (grid.dirty(c)) waiting = std::min(waiting, distance(c, camera));
        }
        EXPECT_LE(held, waiting);
    };
    for (const glm::vec3 camera :
         {s.origin_m + glm::vec3(100.0f), s.origin_m + glm::vec3(1900.0f)}) {
        for (int f = 0; f < 40; ++f) {
            world.update(camera);
            const auto books = grid.check_invariants();
            ASSERT_TRUE(books.empty()) << joined(books);
        }
        EXPECT_EQ(world.stats().allocated_tiles, 64u);
        nearest_hold(camera);
        for (std::uint32_t c = 0; c < grid.cell_count(); ++c)
            if (grid.holds(c) == WorldGrid::Holds::nothing) {
                ASSERT_EQ(grid.indirection()[c], indirection_empty)
                    << "a dropped cell reads as empty";
            }
    }
    EXPECT_GT(world.stats().dropped_cells, 0u) << "the second camera took the first's tiles";
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("atlas"), std::string::npos);
    // Room again: the big model goes, a small one fits, and nothing stays dropped.
    world.remove(big);
    world.spawn(desc(small_, aligned(s, {6, 3, 6}, glm::uvec3(2u))));
    ASSERT_GT(drain(world, glm::vec3(0.0f)), 0);
    EXPECT_EQ(world.stats().dropped_cells, 0u);
    EXPECT_EQ(world.stats().own_tiles, 4u * 4u * 4u);
    EXPECT_TRUE(grid.compare_with_rebuild(world.state().instances, world.state().cache).empty());
    EXPECT_EQ(warnings.size(), 1u);
}

TEST_F(WorldGridTest, DroppedCellsComeBackWhenRoomFreesUp) {
    const WorldVolumeSettings s = test_world(80);
    FogWorld world(s);
    // A near small model (64 cells) and a far one (64 cells): 80 slots hold only one of them
    // whole; the far one's cells wait.
    const FogInstanceId near = world.spawn(desc(small_, aligned(s, {1, 1, 1}, glm::uvec3(2u))));
    world.spawn(desc(small_, aligned(s, {12, 1, 12}, glm::uvec3(2u))));
    const glm::vec3 camera = s.origin_m + glm::vec3(10.0f, 300.0f, 10.0f);
    for (int f = 0; f < 20; ++f) {
        world.update(camera);
        world.state().cache.wait_idle();
    }
    EXPECT_EQ(world.stats().allocated_tiles, 80u);
    EXPECT_EQ(world.stats().dirty_cells, 128u - 80u);
    world.remove(near);
    ASSERT_GT(drain(world, camera), 0) << "the far cells get the freed slots";
    EXPECT_EQ(world.stats().own_tiles, 64u);
    EXPECT_TRUE(world.state()
                    .grid.compare_with_rebuild(world.state().instances, world.state().cache)
                    .empty());
}

TEST_F(WorldGridTest, ACellIsWrittenOnlyWithItsModelTilesResident) {
    const WorldVolumeSettings s = test_world();
    FogWorld world(s);
    ModelTileCache& cache = world.state().cache;
    std::mutex mutex;
    std::condition_variable cv;
    bool open = false;
    cache.set_load_hook([&](std::uint32_t, std::uint64_t) {
        std::unique_lock lock(mutex);
        cv.wait_for(lock, std::chrono::seconds(10), [&] { return open; });
    });
    world.spawn(desc(small_, aligned(s, {6, 2, 6}, glm::uvec3(2u))));
    for (int f = 0; f < 5; ++f) {
        const WorldFrameUpdate& u = world.update(glm::vec3(0.0f));
        EXPECT_TRUE(u.writes.empty());
        EXPECT_TRUE(u.loads.empty());
        EXPECT_FALSE(u.indirection_changed);
    }
    EXPECT_EQ(world.stats().dirty_cells, 64u) << "waiting, with their old (empty) content";
    {
        std::lock_guard lock(mutex);
        open = true;
    }
    cv.notify_all();
    std::set<std::uint64_t> loaded_ever;
    std::vector<std::uint64_t> needed;
    for (int f = 0; f < 50 && world.stats().dirty_cells > 0; ++f) {
        cache.wait_idle();
        const WorldFrameUpdate& u = world.update(glm::vec3(0.0f));
        ASSERT_LE(u.loads.size(), s.model_tile_loads_per_frame);
        std::set<std::uint64_t> loads;
        for (const ModelTileLoad& l : u.loads) {
            ASSERT_NE(l.payload, nullptr);
            loads.insert(ModelTileCache::key(l.model, l.tile));
        }
        for (const TileWrite& w : u.writes) {
            classify_cell(s, w.cell, w.instances, world.state().instances, cache, needed);
            for (const std::uint64_t k : needed)
                EXPECT_EQ(loads.count(k), 1u) << "a write's model tiles are in its frame's loads";
        }
        loaded_ever.insert(loads.begin(), loads.end());
    }
    EXPECT_EQ(world.stats().dirty_cells, 0u);
    EXPECT_EQ(world.stats().own_tiles, 64u);
    EXPECT_EQ(loaded_ever.size(), 8u) << "the model's 8 compressed tiles";
    cache.wait_idle();
    cache.set_load_hook({});  // the hook's mutex goes before the world
}

TEST_F(WorldGridTest, InstancesOutsideTheWorldAreClippedWithOneWarning) {
    const WorldVolumeSettings s = test_world();
    std::vector<std::string> warnings;
    FogWorld world(s, [&](const std::string& w) { warnings.push_back(w); });
    // Half outside the -x face.
    const FogInstanceId id =
        world.spawn(desc(small_, s.origin_m + glm::vec3(0.0f, 600.0f, 900.0f)));
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("clipped"), std::string::npos) << warnings[0];
    EXPECT_NE(warnings[0].find("small.brumefog"), std::string::npos) << warnings[0];
    world.move(id, s.origin_m + glm::vec3(-10.0f, 600.0f, 900.0f), glm::quat(1, 0, 0, 0), 1.0f);
    EXPECT_EQ(warnings.size(), 1u) << "once per instance";
    ASSERT_GT(drain(world, glm::vec3(0.0f)), 0);
    EXPECT_GT(world.stats().own_tiles, 0u);
    EXPECT_TRUE(world.state()
                    .grid.compare_with_rebuild(world.state().instances, world.state().cache)
                    .empty());
    // Wholly outside: no cell, one more warning (another instance).
    world.spawn(desc(small_, glm::vec3(1.0e5f, 0.0f, 0.0f)));
    EXPECT_EQ(warnings.size(), 2u);
    EXPECT_EQ(world.stats().dirty_cells, 0u);
}

}  // namespace
}  // namespace brume::world
