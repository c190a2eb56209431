// The model tile cache: models opened once and closed with their last user, payloads loaded
// on the loader thread and counted, least recently used eviction under the byte budget, a
// frame that never waits on a load, and a clean shutdown with loads in flight.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include "support/test_files.h"
#include "world/model_tile_cache.h"
#include "world/world_fixtures.h"

namespace brume::world {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

double ms_since(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Asks until the tile is resident, a frame at a time (bounded: a lost load fails the test).
const voxel::TilePayload* fetch(ModelTileCache& cache, std::uint32_t model, std::uint64_t tile) {
    for (int frame = 0; frame < 100; ++frame) {
        if (const voxel::TilePayload* p = cache.request(model, tile)) return p;
        cache.wait_idle();
        cache.begin_frame();
    }
    return nullptr;
}

class ModelTileCacheTest : public test::TempDirTest {
protected:
    void SetUp() override {
        TempDirTest::SetUp();
        // 2 x 2 x 2 compressed tiles, two distinct payloads (even tiles 0, odd tiles 1).
        model_path_ = path("cube.brumefog");
        test::write_layout_model(model_path_,
                                 test::all_of(glm::uvec3(2u), voxel::TileKind::compressed));
        expected_ = assets::fog_model_bytes(
            test::layout_model(test::all_of(glm::uvec3(2u), voxel::TileKind::compressed)));
    }
    std::string model_path_;
    std::string expected_;
};

TEST_F(ModelTileCacheTest, ModelsOpenOnceAndCloseWithTheirLastUser) {
    ModelTileCache cache({1u << 20, 16}, nullptr);
    const std::uint32_t a = cache.acquire_model(model_path_);
    // Another spelling of the same file is the same model.
    const std::uint32_t b = cache.acquire_model(dir_.string() + "/./cube.brumefog");
    EXPECT_EQ(a, b);
    EXPECT_EQ(cache.users(a), 2u);
    EXPECT_EQ(cache.model_count(), 1u);
    const std::uint32_t generation = cache.records()[a].generation;
    ASSERT_NE(fetch(cache, a, 3), nullptr);
    cache.release_model(a);
    EXPECT_EQ(cache.model_count(), 1u);
    EXPECT_TRUE(cache.resident(a, 3));
    cache.release_model(a);
    EXPECT_EQ(cache.model_count(), 0u);
    EXPECT_EQ(cache.records()[a].header, nullptr);
    EXPECT_FALSE(cache.resident(a, 3)) << "a closed model's payloads go with it";
    EXPECT_EQ(cache.counters().resident_bytes, 0u);
    // Opened again: the slot's generation tells a GPU cache its old tiles are stale.
    const std::uint32_t c = cache.acquire_model(model_path_);
    EXPECT_EQ(c, a);
    EXPECT_GT(cache.records()[c].generation, generation);
}

TEST_F(ModelTileCacheTest, PayloadsArriveInALaterFrameAndAreTheFilesBytes) {
    ModelTileCache cache({1u << 20, 16}, nullptr);
    const std::uint32_t m = cache.acquire_model(model_path_);
    EXPECT_EQ(cache.request(m, 5), nullptr) << "the first ask queues a load";
    EXPECT_EQ(cache.request(m, 5), nullptr) << "a second ask waits for the same load";
    CacheCounters c = cache.counters();
    EXPECT_EQ(c.misses, 1u);
    EXPECT_EQ(c.waits, 1u);
    EXPECT_EQ(c.in_flight, 1u);
    cache.wait_idle();
    EXPECT_EQ(cache.request(m, 5), nullptr) << "finished loads are taken at the next frame";
    cache.begin_frame();
    const voxel::TilePayload* p = cache.request(m, 5);
    ASSERT_NE(p, nullptr);
    c = cache.counters();
    EXPECT_EQ(c.hits, 1u);
    EXPECT_EQ(c.loads, 1u);
    EXPECT_EQ(c.resident_tiles, 1u);
    EXPECT_EQ(c.resident_bytes, voxel::FOG_TILE_PAYLOAD_BYTES);
    EXPECT_EQ(c.in_flight, 0u);
    // Tile 5 points at payload 1 (the fixture alternates two).
    const auto bytes = voxel::encode_payload(*p);
    const voxel::TileEntry& e = cache.tiles(m)[5];
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
              expected_.substr(e.offset, voxel::FOG_TILE_PAYLOAD_BYTES));
}

TEST_F(ModelTileCacheTest, EvictsLeastRecentlyUsedUnderTheByteBudget) {
    // Room for 3 payloads.
    ModelTileCache cache({3u * voxel::FOG_TILE_PAYLOAD_BYTES, 16}, nullptr);
    const std::uint32_t m = cache.acquire_model(model_path_);
    for (std::uint64_t t : {0u, 1u, 2u}) ASSERT_NE(fetch(cache, m, t), nullptr);
    // Touch 0: now 1 is the least recently used.
    ASSERT_NE(cache.request(m, 0), nullptr);
    EXPECT_EQ(cache.lru_order(),
              (std::vector<std::uint64_t>{ModelTileCache::key(m, 1), ModelTileCache::key(m, 2),
                                          ModelTileCache::key(m, 0)}));
    ASSERT_NE(fetch(cache, m, 3), nullptr);
    // The begin_frame that made 3 resident dropped 1, the least recently used.
    EXPECT_FALSE(cache.resident(m, 1));
    EXPECT_TRUE(cache.resident(m, 0));
    EXPECT_TRUE(cache.resident(m, 2));
    EXPECT_TRUE(cache.resident(m, 3));
    const CacheCounters c = cache.counters();
    EXPECT_EQ(c.evictions, 1u);
    EXPECT_EQ(c.loads, 4u);
    EXPECT_EQ(c.misses, 4u);
    EXPECT_LE(c.resident_bytes, 3u * voxel::FOG_TILE_PAYLOAD_BYTES);
    // Hits: the touch of 0 and each fetch's final ask.
    EXPECT_EQ(c.hits, 5u);
}

TEST_F(ModelTileCacheTest, AFrameNeverWaitsForALoad) {
    ModelTileCache cache({1u << 20, 16}, nullptr);
    const std::uint32_t m = cache.acquire_model(model_path_);
    // The loader is stuck (a disk that does not answer) until released, at most 10 s.
    std::mutex mutex;
    std::condition_variable cv;
    bool release = false;
    std::atomic<int> entered{0};
    cache.set_load_hook([&](std::uint32_t, std::uint64_t) {
        ++entered;
        std::unique_lock lock(mutex);
        cv.wait_for(lock, 10s, [&] { return release; });
    });
    EXPECT_EQ(cache.request(m, 0), nullptr);
    const auto t_stuck = Clock::now();
    while (entered.load() == 0 && ms_since(t_stuck) < 5000.0) std::this_thread::yield();
    ASSERT_EQ(entered.load(), 1) << "the loader took the first load";
    // Each frame's work, here a few asks and a begin_frame, is microseconds; 100 ms is far
    // above it and far below the stuck load's 10 s, which a frame that waited would take.
    for (int frame = 0; frame < 20; ++frame) {
        const auto t0 = Clock::now();
        cache.begin_frame();
        for (std::uint64_t t = 0; t < 8; ++t) EXPECT_EQ(cache.request(m, t), nullptr);
        EXPECT_LT(ms_since(t0), 100.0) << "frame " << frame;
    }
    EXPECT_EQ(entered.load(), 1) << "one load in hand, seven queued";
    {
        std::lock_guard lock(mutex);
        release = true;
    }
    cv.notify_all();
    cache.wait_idle();
    cache.begin_frame();
    for (std::uint64_t t = 0; t < 8; ++t) EXPECT_NE(cache.request(m, t), nullptr);
    EXPECT_EQ(cache.counters().misses, 8u);
    EXPECT_EQ(cache.counters().loads, 8u);
    cache.set_load_hook({});  // the hook's mutex goes before the cache
}

TEST_F(ModelTileCacheTest, ShutsDownWithLoadsInFlight) {
    auto cache = std::make_unique<ModelTileCache>(ModelTileCacheSettings{1u << 20, 16}, nullptr);
    const std::uint32_t m = cache->acquire_model(model_path_);
    std::atomic<int> started{0};
    cache->set_load_hook([&](std::uint32_t, std::uint64_t) {
        ++started;
        std::this_thread::sleep_for(50ms);
    });
    for (std::uint64_t t = 0; t < 8; ++t) cache->request(m, t);
    while (started.load() == 0) std::this_thread::yield();
    // The read in hand finishes (50 ms), the 7 queued (350 ms more) are dropped: 300 ms
    // leaves room for a loaded machine and still fails a shutdown that drains the queue.
    const auto t0 = Clock::now();
    cache.reset();
    EXPECT_LT(ms_since(t0), 300.0);
    EXPECT_LE(started.load(), 2);
}

TEST_F(ModelTileCacheTest, ATileThatCannotBeReadIsSaidOnceAndNotAskedAgain) {
    // Corrupt the second payload's bytes: tiles pointing at it fail their checksum.
    std::string bytes = expected_;
    const std::uint64_t payload_offset =
        voxel::FogModelFile::from_bytes("x", bytes).header().payload_offset;
    bytes[payload_offset + voxel::FOG_TILE_PAYLOAD_BYTES + 100] ^= 0x5a;
    const std::string bad = path("bad.brumefog");
    std::ofstream(bad, std::ios::binary) << bytes;
    std::vector<std::string> warnings;
    ModelTileCache cache({1u << 20, 16}, [&](const std::string& w) { warnings.push_back(w); });
    const std::uint32_t m = cache.acquire_model(bad);
    for (std::uint64_t t : {1u, 3u}) cache.request(m, t);  // odd tiles: the corrupt payload
    cache.wait_idle();
    cache.begin_frame();
    EXPECT_TRUE(cache.failed(m, 1));
    EXPECT_TRUE(cache.failed(m, 3));
    EXPECT_EQ(cache.request(m, 1), nullptr);
    const CacheCounters c = cache.counters();
    EXPECT_EQ(c.load_failures, 2u);
    EXPECT_EQ(c.misses, 2u) << "a failed tile is not asked for again";
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("bad.brumefog"), std::string::npos) << warnings[0];
    EXPECT_NE(warnings[0].find("checksum"), std::string::npos) << warnings[0];
    EXPECT_NE(fetch(cache, m, 2), nullptr) << "the good payload still loads";
}

}  // namespace
}  // namespace brume::world
