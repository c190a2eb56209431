// Bad input to the barrier field: each refused with a brume::Error naming the field, the
// previous frame's state kept.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "barrier/barrier_gpu.h"
#include "brume/error.h"

namespace brume {
namespace {

class BarrierBadInputGpu : public test::GpuTest {
protected:
    template <class F>
    std::string error_of(F&& f) {
        try {
            f();
        } catch (const Error& e) {
            return e.what();
        }
        return "(accepted)";
    }
};

#define EXPECT_MENTIONS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

TEST_F(BarrierBadInputGpu, SourcesCameraAndQueriesNameTheField) {
    const std::uint32_t n = 16;
    world::BarrierSettings s;
    s.resolution = n;
    const auto classes = test::pattern_classes([](glm::ivec3) { return 0u; }, n);
    test::PatternSources sources(ctx(), classes, n, glm::ivec3(0), 1.0f);
    test::BarrierRunner runner(ctx(), s);
    const glm::vec3 camera(8.5f);
    runner.frame(camera, sources.classification_volume, nullptr);
    const world::BarrierBox kept = runner.field().box();
    world::BarrierField& field = runner.field();

    // A non-finite camera.
    EXPECT_MENTIONS(error_of([&] {
                        field.prepare(glm::vec3(NAN, 0.0f, 0.0f), sources.classification_volume,
                                      nullptr);
                    }),
                    "barrier.camera_position");
    EXPECT_EQ(field.box().origin_voxel, kept.origin_voxel);
    // A classification of the wrong format: the occupancy image (R8) in its place.
    world::BarrierVolume wrong = sources.classification_volume;
    wrong.image = &sources.occupancy;
    const std::string format_error = error_of([&] { field.prepare(camera, wrong, nullptr); });
    EXPECT_MENTIONS(format_error, "barrier.classification");
    EXPECT_MENTIONS(format_error, "test occupancy");
    EXPECT_MENTIONS(format_error, "R8G8_UNORM");
    // A 2D image.
    gpu::ImageDesc flat;
    flat.name = "flat classification";
    flat.format = VK_FORMAT_R8G8_UNORM;
    flat.width = flat.height = 4;
    gpu::Image flat_image = gpu::Image::create(ctx(), flat);
    wrong.image = &flat_image;
    EXPECT_MENTIONS(error_of([&] { field.prepare(camera, wrong, nullptr); }),
                    "barrier.classification: image 'flat classification' is not a 3D image");
    // Mappings: a texel of 0, a non-finite origin, no image.
    wrong = sources.classification_volume;
    wrong.texel_m = 0.0f;
    EXPECT_MENTIONS(error_of([&] { field.prepare(camera, wrong, nullptr); }),
                    "barrier.classification.texel_m");
    wrong = sources.classification_volume;
    wrong.origin_m.y = INFINITY;
    EXPECT_MENTIONS(error_of([&] { field.prepare(camera, wrong, nullptr); }),
                    "barrier.classification.origin_m");
    wrong.image = nullptr;
    EXPECT_MENTIONS(error_of([&] { field.prepare(camera, wrong, nullptr); }),
                    "barrier.classification: no image");
    // An occupancy of the wrong format: the classification (RG8) in its place.
    world::BarrierVolume occupancy = sources.occupancy_volume;
    occupancy.image = &sources.classification;
    EXPECT_MENTIONS(
        error_of([&] { field.prepare(camera, sources.classification_volume, &occupancy); }),
        "barrier.occupancy");

    // Queries: over the limit, non-finite points; the frame's points so far are kept.
    runner.frame(camera, sources.classification_volume, nullptr, [&] {
        const std::vector<glm::vec3> many(barrier_max_query_points + 1, camera);
        const std::string over = error_of([&] { field.request_distances(many); });
        EXPECT_MENTIONS(over, "barrier.points");
        EXPECT_MENTIONS(over, "4096");
        const std::vector<glm::vec3> bad = {camera, glm::vec3(0.0f, NAN, 0.0f)};
        EXPECT_MENTIONS(error_of([&] { field.request_distances(bad); }), "barrier.points[1]");
        const std::vector<glm::vec3> all(barrier_max_query_points, camera);
        field.request_distances(all);  // exactly the limit is fine
        EXPECT_MENTIONS(error_of([&] { field.request_distances(std::span(all).first(1)); }),
                        "at most 4096 a frame");
    });
    // A request after the frame's query pass was recorded waits for the next frame's pass: it
    // is neither refused nor lost, and that frame's limit is its own.
    const BarrierTicket late = field.request_distances(std::vector<glm::vec3>{camera});
    EXPECT_EQ(field.query_status(late), BarrierQueryStatus::pending);
    runner.frame(camera, sources.classification_volume, nullptr);
    for (int f = 0; f < 2 && field.query_status(late) == BarrierQueryStatus::pending; ++f)
        runner.frame(camera, sources.classification_volume, nullptr);
    const auto answer = field.take_distances(late);
    ASSERT_TRUE(answer.has_value());
    EXPECT_EQ(answer->size(), 1u);
}

TEST_F(BarrierBadInputGpu, SettingsAreCheckedWhenTheFieldIsMade) {
    core::FrameRing ring(ctx(), 2);
    world::BarrierSettings s;
    s.resolution = 48;
    try {
        world::BarrierField field(ctx(), ring, s, "world.barrier");
        ADD_FAILURE() << "48 accepted";
    } catch (const Error& e) {
        EXPECT_MENTIONS(std::string(e.what()), "world.barrier.resolution: 48");
    }
}

}  // namespace
}  // namespace brume
