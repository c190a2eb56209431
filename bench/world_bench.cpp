// The world volume's CPU side per frame (the goal: at most 0.1 ms a frame with 1000
// instances): FogWorld::update() with 1000 static instances, and with 10 of them moving every
// frame (their moves included), on the talk's grid (43 x 13 x 43 cells of 240 m); and the
// memory of the indirection and of the CPU structures, as counters. No GPU: the update is what
// the CPU does before the GPU side records it.
//
// The instances are fog banks of the sparse test model (4 x 1 x 4 tiles, one compressed, at
// a quarter scale: 240 m across), scattered over the world with a fixed seed.
//
//   brume_world_bench [benchmark flags]   e.g. --benchmark_min_time=0.5
#include <filesystem>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>
#include <glm/gtc/quaternion.hpp>

#include "brume/fog_world.h"
#include "world/world_fixtures.h"
#include "world/world_state.h"

namespace {

using namespace brume;

constexpr int k_instances = 1000;
constexpr int k_moving = 10;

struct Bench {
    std::filesystem::path dir;
    std::unique_ptr<FogWorld> world;
    std::vector<FogInstanceId> ids;
    std::vector<glm::vec3> positions;
    std::vector<glm::quat> rotations;
    glm::vec3 camera{0.0f, 100.0f, 0.0f};

    Bench() {
        dir = std::filesystem::temp_directory_path() / "brume_world_bench";
        std::filesystem::create_directories(dir);
        const std::string model = (dir / "sparse.brumefog").string();
        test::write_layout_model(model, test::sparse_model());
        WorldVolumeSettings s;  // the talk's grid
        s.atlas_tiles = 16384;
        world = std::make_unique<FogWorld>(s, [](const std::string&) {});
        std::mt19937 rng(1000u);
        std::uniform_real_distribution<float> x(-5000.0f, 5000.0f), y(0.0f, 2000.0f);
        for (int i = 0; i < k_instances; ++i) {
            FogInstanceDesc d;
            d.model = model;
            d.position = {x(rng), y(rng), x(rng)};
            d.rotation = glm::angleAxis(x(rng), glm::vec3(0.0f, 1.0f, 0.0f));
            d.scale = 0.25f;
            ids.push_back(world->spawn(d));
            positions.push_back(d.position);
            rotations.push_back(d.rotation);
        }
        settle();
    }
    ~Bench() {
        world.reset();
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
    }
    // Every cell written: the static frames after it have nothing to do.
    void settle() {
        for (int f = 0; f < 100000 && world->state().grid.dirty_cells() > 0; ++f) {
            world->update(camera);
            world->state().cache.wait_idle();
        }
    }
};

Bench& bench() {
    static Bench b;
    return b;
}

void report_memory(benchmark::State& state, const FogWorld& world) {
    const FogWorldStats s = world.stats();
    state.counters["indirection_bytes"] = double(s.indirection_bytes);
    state.counters["cpu_bytes"] = double(s.cpu_bytes);
    state.counters["cache_bytes"] = double(s.cache_resident_bytes);
    state.counters["tiles"] = double(s.allocated_tiles);
    state.counters["dirty"] = double(s.dirty_cells);
}

void BM_UpdateStatic(benchmark::State& state) {
    Bench& b = bench();
    b.settle();
    for (auto _ : state) benchmark::DoNotOptimize(&b.world->update(b.camera));
    report_memory(state, *b.world);
}
BENCHMARK(BM_UpdateStatic)->Unit(benchmark::kMicrosecond);

// 10 instances a frame move 4 m, to and fro over 400 m (each crosses a 240 m cell boundary
// every 60 of its moves or so), each move dirtying its cells; the next frame moves the next 10.
void BM_UpdateTenMoving(benchmark::State& state) {
    Bench& b = bench();
    b.settle();
    int frame = 0;
    std::size_t writes = 0;
    for (auto _ : state) {
        for (int k = 0; k < k_moving; ++k) {
            const std::size_t i = std::size_t((frame * k_moving + k) % k_instances);
            const int move = (frame * k_moving + k) / k_instances;  // this instance's moves so far
            b.positions[i].x += (move / 100) % 2 == 0 ? 4.0f : -4.0f;
            b.world->move(b.ids[i], b.positions[i], b.rotations[i], 0.25f);
        }
        const world::WorldFrameUpdate& u = b.world->update(b.camera);
        writes += u.writes.size();
        ++frame;
        // The loader thread keeps up between frames as it would at 60 fps.
        if (b.world->stats().cache_in_flight > 0) {
            state.PauseTiming();
            b.world->state().cache.wait_idle();
            state.ResumeTiming();
        }
    }
    state.counters["writes_per_frame"] = double(writes) / double(std::max(frame, 1));
    report_memory(state, *b.world);
}
BENCHMARK(BM_UpdateTenMoving)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
