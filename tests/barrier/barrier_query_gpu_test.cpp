// Gameplay's queries (world/barrier_query.h): answers equal the field sampled on the CPU,
// arrive exactly frames-in-flight frames after the request without any wait, points outside
// the box say so; memory stays flat over many frames of requests, taken or not.
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "barrier/barrier_field_sampler.h"
#include "barrier/barrier_gpu.h"
#include "world/barrier_cpu.h"

namespace brume {
namespace {

class BarrierQueryGpu : public test::GpuTest {
protected:
    static constexpr std::uint32_t n = 32;
    world::BarrierSettings settings() const {
        world::BarrierSettings s;
        s.resolution = n;
        return s;
    }
    // A dangerous sphere with a deadly core, in a box whose voxel 0 is at (-10, 2, -20).
    std::vector<std::uint8_t> classes() const {
        return test::pattern_classes(
            [](glm::ivec3 v) -> std::uint32_t {
                const float r = glm::length(glm::vec3(v) - glm::vec3(14.0f, 15.0f, 17.0f));
                if (r < 4.0f) return test::deadly_fog;
                return r < 9.0f ? shd::BARRIER_DANGEROUS : 0u;
            },
            n);
    }
    const glm::ivec3 origin{-10, 2, -20};
};

TEST_F(BarrierQueryGpu, AnswersArriveAfterFramesInFlightAndMatchTheField) {
    for (std::uint32_t frames_in_flight : {2u, 3u}) {
        SCOPED_TRACE(frames_in_flight);
        const auto cls = classes();
        test::PatternSources sources(ctx(), cls, n, origin, 1.0f);
        test::BarrierRunner runner(ctx(), settings(), frames_in_flight);
        const glm::vec3 camera = test::camera_for_box(origin, n, 1.0f);
        const glm::vec3 lo = glm::vec3(origin), hi = lo + float(n);
        // Voxel centres, points between them, the box's outer half voxels and its faces, the
        // fog's centre, and points beyond the box on each side.
        std::vector<glm::vec3> points = {lo + glm::vec3(14.5f, 15.5f, 17.5f),
                                         lo + glm::vec3(3.5f, 4.5f, 5.5f),
                                         lo + glm::vec3(14.25f, 20.8f, 17.1f),
                                         lo + glm::vec3(0.1f, 0.2f, 31.9f),
                                         lo,
                                         hi - glm::vec3(0.001f),
                                         lo + glm::vec3(7.77f, 9.01f, 25.5f),
                                         hi,
                                         lo - glm::vec3(0.01f, 0.0f, 0.0f),
                                         camera + glm::vec3(0.0f, 40.0f, 0.0f),
                                         camera - glm::vec3(0.0f, 0.0f, 1000.0f)};
        const std::size_t within = 7;
        BarrierTicket first, second;
        runner.frame(camera, sources.classification_volume, nullptr, [&] {
            first = runner.field().request_distances(std::span(points).first(4));
            second = runner.field().request_distances(std::span(points).subspan(4));
        });
        // Both requests go to the frame's query pass, the runner's next_frame() - 1.
        EXPECT_EQ(first.batch, second.batch);
        const std::uint64_t requested = runner.next_frame() - 1;
        // Not answered while the frame may still run: pending for frames_in_flight - 1 more
        // frames, each status call returning at once (nothing waits on the GPU).
        EXPECT_EQ(runner.field().query_status(first), BarrierQueryStatus::pending);
        EXPECT_FALSE(runner.field().take_distances(first).has_value());
        std::optional<std::vector<BarrierDistance>> a, b;
        while (!a) {
            runner.frame(camera, sources.classification_volume, nullptr, [&] {
                a = runner.field().take_distances(first);
                b = runner.field().take_distances(second);
                if (!a) {
                    EXPECT_EQ(runner.field().query_status(second), BarrierQueryStatus::pending);
                }
            });
            ASSERT_LE(runner.next_frame(), requested + frames_in_flight + 1);
        }
        // Answered in the frame frames_in_flight after the request's, not before.
        EXPECT_EQ(runner.next_frame() - 1, requested + frames_in_flight);
        ASSERT_TRUE(b.has_value());
        EXPECT_EQ(runner.field().query_status(first), BarrierQueryStatus::gone);

        // The answers are the field sampled by the same body on the CPU: float rounding of
        // the decode and seven lerps of values below the 16 m range, ~2e-5 m; bound 5e-5 m.
        const auto texels = runner.field_texels();
        shd::FieldSampler sampler;
        sampler.query = world::barrier_query_params(runner.field().box());
        sampler.texels = &texels;
        std::vector<BarrierDistance> answers = *a;
        answers.insert(answers.end(), b->begin(), b->end());
        ASSERT_EQ(answers.size(), points.size());
        for (std::size_t i = 0; i < points.size(); ++i) {
            SCOPED_TRACE(i);
            if (i < within) {
                ASSERT_EQ(answers[i].reach, BarrierReach::within);
                const glm::vec2 expected = sampler.barrier_distance_at(sampler.query, points[i]);
                EXPECT_NEAR(answers[i].dangerous_m, expected.x, 5e-5f);
                EXPECT_NEAR(answers[i].deadly_m, expected.y, 5e-5f);
            } else {
                EXPECT_EQ(answers[i].reach, BarrierReach::beyond);
                EXPECT_EQ(answers[i].dangerous_m, 0.0f);
            }
        }
        // The fog's centre is deep inside both fogs (spheres of radius 9 and 4 voxels: the
        // field's -8.5 and -3.5 m there, less the digitised sphere's unevenness), a point
        // well outside them positive.
        EXPECT_LT(answers[0].dangerous_m, -7.0f);
        EXPECT_LT(answers[0].deadly_m, -3.0f);
        EXPECT_GT(answers[1].dangerous_m, 5.0f);
    }
}

// Requests every frame, answers taken only every third frame: GPU memory is the same after
// 60 frames as after 10, and forgotten answers are dropped (barrier_answer_keep_frames).
TEST_F(BarrierQueryGpu, MemoryFlatOverManyFrames) {
    const auto cls = classes();
    test::PatternSources sources(ctx(), cls, n, origin, 1.0f);
    test::BarrierRunner runner(ctx(), settings(), 2);
    auto total = [&] {
        std::uint64_t bytes = 0;
        for (const auto& r : ctx().memory_report()) bytes += r.bytes;
        return bytes;
    };
    std::vector<BarrierTicket> tickets;
    std::uint64_t after_warmup = 0;
    const std::vector<glm::vec3> points(64, glm::vec3(origin) + 9.5f);
    for (int f = 0; f < 60; ++f) {
        const glm::vec3 camera =
            test::camera_for_box(origin, n, 1.0f) + glm::vec3(0.3f * float(f % 7), 0.0f, 0.0f);
        runner.frame(camera, sources.classification_volume, nullptr, [&] {
            tickets.push_back(runner.field().request_distances(points));
            if (f % 3 == 0)
                for (const auto& t : tickets) (void)runner.field().take_distances(t);
        });
        if (f == 10) after_warmup = total();
    }
    EXPECT_EQ(total(), after_warmup);
    EXPECT_EQ(runner.ring().retired(), 0u);
    // An answer not taken within barrier_answer_keep_frames of its arrival is gone.
    EXPECT_EQ(runner.field().query_status(tickets[40]), BarrierQueryStatus::gone);
}

}  // namespace
}  // namespace brume
