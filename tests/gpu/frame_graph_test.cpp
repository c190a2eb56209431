// The frame graph: declared passes checked, ordered and culled; history pairs that
// ping-pong and forget their history on a resize or an invalidation; sized images that
// follow the output size, the old ones retired to the frames-in-flight ring.
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/frame_graph.h"
#include "io/gpu_readback.h"
#include "support/gpu_fixture.h"
#include "support/test_files.h"

namespace brume {
namespace {

using ::testing::HasSubstr;

class FrameGraphTest : public test::GpuTest {
protected:
    static core::GraphImageDesc desc(const char* name, float scale = 1.0f) {
        core::GraphImageDesc d;
        d.name = name;
        d.format = VK_FORMAT_R32G32B32A32_SFLOAT;
        d.scale = scale;
        return d;
    }
    // Runs one frame of `graph` in its own command buffer.
    void run(core::FrameGraph& graph, core::FrameRing& ring, std::uint64_t frame) {
        ring.begin_frame(frame);
        graph.begin_frame();
        test::submit_and_wait([&](VkCommandBuffer cmd) {
            gpu::Recorder rec(ctx(), cmd);
            graph.execute(rec);
        });
    }
};

TEST_F(FrameGraphTest, PassesRunInOrderAndWhatNobodyReadsIsCulled) {
    core::FrameRing ring(ctx(), 3);
    core::FrameGraph g(ctx(), ring, 8, 4);
    const auto a = g.create_image(desc("a"), core::Lifetime::transient);
    const auto unused = g.create_image(desc("unused"), core::Lifetime::transient);
    const auto out = g.create_image(desc("out"), core::Lifetime::persistent);
    std::string log;
    g.add_pass(
        "make a", [&](core::PassBuilder& b) { b.write(a); },
        [&](gpu::Recorder& rec, core::PassResources& r) {
            rec.clear_image(r.image(a), glm::vec4(2.0f));
            log += "make a;";
        });
    g.add_pass(
        "dead end", [&](core::PassBuilder& b) { b.write(unused); },
        [&](gpu::Recorder&, core::PassResources&) { log += "dead end;"; });
    g.add_pass(
        "side effect", [](core::PassBuilder&) {},
        [&](gpu::Recorder&, core::PassResources&) { log += "side effect;"; });
    g.add_pass(
        "a to out",
        [&](core::PassBuilder& b) {
            b.read(a);
            b.write(out);
        },
        [&](gpu::Recorder& rec, core::PassResources& r) {
            rec.clear_image(r.image(out), glm::vec4(3.0f));
            log += "a to out;";
        });
    g.compile();
    EXPECT_EQ(g.pass_order(), (std::vector<std::string>{"make a", "side effect", "a to out"}));
    EXPECT_EQ(g.describe(),
              "make a: reads -; writes a\nside effect: reads -; writes -\na to out: reads a; "
              "writes out\n");
    run(g, ring, 0);
    EXPECT_EQ(log, "make a;side effect;a to out;");
    EXPECT_EQ(io::read_image_rgba(ctx(), g.image(out)).at(7, 3)[0], 3.0f);
}

TEST_F(FrameGraphTest, AReadOfWhatNoEarlierPassWritesIsRefusedNamingBoth) {
    core::FrameRing ring(ctx(), 3);
    core::FrameGraph g(ctx(), ring, 8, 4);
    const auto t = g.create_image(desc("froxel scatter"), core::Lifetime::transient);
    const auto out = g.create_image(desc("out"), core::Lifetime::persistent);
    g.add_pass(
        "integrate",
        [&](core::PassBuilder& b) {
            b.read(t);
            b.write(out);
        },
        [](gpu::Recorder&, core::PassResources&) {});
    g.add_pass(
        "in-scatter", [&](core::PassBuilder& b) { b.write(t); },
        [](gpu::Recorder&, core::PassResources&) {});
    const std::string m = test::error_message_of([&] { g.compile(); });
    EXPECT_THAT(m,
                HasSubstr("pass 'integrate' reads 'froxel scatter', which no earlier pass writes"));
    // Last frame's image of something without history is refused too.
    core::FrameGraph h(ctx(), ring, 8, 4);
    const auto plain = h.create_image(desc("plain"), core::Lifetime::persistent);
    h.add_pass(
        "p",
        [&](core::PassBuilder& b) {
            b.read_history(plain);
            b.write(plain);
        },
        [](gpu::Recorder&, core::PassResources&) {});
    EXPECT_THAT(test::error_message_of([&] { h.compile(); }),
                HasSubstr("reads last frame's 'plain', which has no history"));
    // An import the frame does not bind.
    core::FrameGraph i(ctx(), ring, 8, 4);
    const auto engine = i.import_image("engine colour");
    i.add_pass(
        "apply", [&](core::PassBuilder& b) { b.read_write(engine); },
        [](gpu::Recorder&, core::PassResources&) {});
    i.compile();
    i.begin_frame();
    std::string unbound;
    test::submit_and_wait([&](VkCommandBuffer cmd) {
        gpu::Recorder rec(ctx(), cmd);
        unbound = test::error_message_of([&] { i.execute(rec); });
    });
    EXPECT_THAT(unbound,
                HasSubstr("pass 'apply' needs 'engine colour', which is not bound this frame"));
}

TEST_F(FrameGraphTest, HistoryPingPongsAndIsForgottenOnResizeAndInvalidation) {
    core::FrameRing ring(ctx(), 3);
    core::FrameGraph g(ctx(), ring, 8, 4);
    const auto h = g.create_image(desc("accumulated", 0.5f), core::Lifetime::history);
    float value = 0.0f;
    std::vector<bool> valid;
    g.add_pass(
        "accumulate",
        [&](core::PassBuilder& b) {
            b.read_history(h);
            b.write(h);
        },
        [&](gpu::Recorder& rec, core::PassResources& r) {
            valid.push_back(r.history_valid(h));
            rec.clear_image(r.image(h), glm::vec4(value));
        });
    for (std::uint64_t f = 0; f < 3; ++f) {
        value = float(f + 1);
        run(g, ring, f);
    }
    EXPECT_EQ(valid, (std::vector<bool>{false, true, true}));
    EXPECT_EQ(io::read_image_rgba(ctx(), g.image(h)).at(0, 0)[0], 3.0f) << "this frame's";
    EXPECT_EQ(io::read_image_rgba(ctx(), g.history(h)).at(0, 0)[0], 2.0f) << "last frame's";
    EXPECT_EQ(g.image(h).desc().width, 4u) << "half of 8";
    EXPECT_EQ(g.image(h).desc().height, 2u);

    g.invalidate_history();
    run(g, ring, 3);
    EXPECT_FALSE(valid.back()) << "after an invalidation (a camera cut)";
    run(g, ring, 4);
    EXPECT_TRUE(valid.back());

    // A new size: the pair is made anew at half of 15 x 9 (rounded up), the old images are
    // retired (a frame in flight may read them) and the history is gone.
    const std::size_t retired = ring.retired();
    g.resize(15, 9);
    EXPECT_EQ(ring.retired(), retired + 2);
    run(g, ring, 5);
    EXPECT_FALSE(valid.back()) << "after a resize";
    EXPECT_EQ(g.image(h).desc().width, 8u);
    EXPECT_EQ(g.image(h).desc().height, 5u);
    // Three frames later the retired pair is freed.
    for (std::uint64_t f = 6; f < 9; ++f) run(g, ring, f);
    EXPECT_EQ(ring.retired(), 0u);
}

}  // namespace
}  // namespace brume
