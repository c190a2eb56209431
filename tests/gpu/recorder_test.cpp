// The recorder: barriers derived from reflection must make chains of passes correct (the
// synchronization validation layer is on and any message fails the test), and misuse of
// the binding API is an error, not undefined behaviour.
#include <cstring>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "brume/error.h"
#include "gpu/context_state.h"
#include "gpu/recorder.h"
#include "io/gpu_readback.h"
#include "support/gpu_fixture.h"
#include "support/test_files.h"

namespace brume::gpu {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

struct ProbePush {
    glm::mat4 unused_matrix;
    glm::vec4 scale;
    std::uint32_t count;
};
static_assert(sizeof(ProbePush) == 84);  // matches the shader block (GLM is 4-byte aligned)

class RecorderTest : public test::GpuTest {
protected:
    Image make(const char* name, VkFormat format, std::uint32_t w, std::uint32_t h) {
        ImageDesc d;
        d.name = name;
        d.format = format;
        d.width = w;
        d.height = h;
        return Image::create(ctx(), d);
    }
    void dispatch_probe(Recorder& rec, Buffer& params, Buffer& in, Buffer& out, Image& src,
                        Image& dst, Image& sampled, Image& rw, float scale, std::uint32_t count) {
        ProbePush push{};
        push.unused_matrix = glm::mat4(0.0f);
        push.scale = glm::vec4(scale);
        push.count = count;
        auto& p = ctx().pipeline("tests/reflect_probe");
        rec.dispatch(p,
                     {{"params", &params},
                      {"input_buffer", &in},
                      {"output_buffer", &out},
                      {"in_image", &src},
                      {"out_image", &dst},
                      {"sampled", &sampled},
                      {"read_write_image", &rw}},
                     &push, 84, p.groups_for({dst.desc().width, dst.desc().height, 1}));
    }
};

TEST_F(RecorderTest, ChainedPassesSeeEachOthersWrites) {
    constexpr std::uint32_t w = 13, h = 7;  // not a multiple of the 8x4 group
    Image a = make("a", VK_FORMAT_R32G32B32A32_SFLOAT, w, h);
    Image b = make("b", VK_FORMAT_R32G32B32A32_SFLOAT, w, h);
    Image sampled = make("sampled", VK_FORMAT_R32G32B32A32_SFLOAT, w, h);
    Image rw = make("rw", VK_FORMAT_R32_SFLOAT, w, h);
    Buffer params = Buffer::create(ctx(), "params", 16, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    Buffer in = Buffer::create(ctx(), "in", 16 * w * h, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    Buffer out = Buffer::create(ctx(), "out", 16 * w * h, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    const glm::vec4 offset(1.0f, 2.0f, 3.0f, 4.0f);

    test::submit_and_wait([&](VkCommandBuffer cmd) {
        Recorder rec(ctx(), cmd);
        rec.clear_image(a, glm::vec4(0.5f));
        rec.clear_image(sampled, glm::vec4(0.0f));
        rec.clear_image(rw, glm::vec4(0.0f));
        rec.update_buffer(params, &offset, sizeof(offset));
        std::vector<glm::vec4> zeros(w * h, glm::vec4(0.0f));
        rec.update_buffer(in, zeros.data(), static_cast<std::uint32_t>(zeros.size() * 16));
        // a -> b -> a -> b: each pass reads what the previous one wrote (read-after-write),
        // overwrites what it read before (write-after-read), and rw is read-modify-written
        // by every pass (write-after-write).
        dispatch_probe(rec, params, in, out, a, b, sampled, rw, 2.0f, 0);
        dispatch_probe(rec, params, in, out, b, a, sampled, rw, 2.0f, 0);
        dispatch_probe(rec, params, in, out, a, b, sampled, rw, 2.0f, w * h);
    });
    // ((0.5 * 2 + o) * 2 + o) * 2 + o = 4 + 7 o
    const io::ImageRGBA32F result = io::read_image_rgba(ctx(), b);
    for (std::uint32_t i = 0; i < w * h; ++i)
        for (int c = 0; c < 4; ++c)
            ASSERT_FLOAT_EQ(result.pixels[i * 4 + c], 4.0f + 7.0f * offset[c]) << i;
    const io::ImageR32F counts = io::read_image_channel(ctx(), rw);
    for (float v : counts.pixels) ASSERT_FLOAT_EQ(v, 3.0f);
    const auto bytes = readback_buffer(ctx(), out);
    std::vector<glm::vec4> values(w * h);
    std::memcpy(values.data(), bytes.data(), bytes.size());
    for (const auto& v : values) ASSERT_FLOAT_EQ(v.x, 4.0f + 7.0f * offset.x);
}

TEST_F(RecorderTest, MisuseIsAnError) {
    Image a = make("a", VK_FORMAT_R32G32B32A32_SFLOAT, 4, 4);
    Buffer buf = Buffer::create(ctx(), "buf", 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    auto& p = ctx().pipeline("tests/reflect_probe");
    ProbePush push{};
    test::submit_and_wait([&](VkCommandBuffer cmd) {
        Recorder rec(ctx(), cmd);
        // Too few bindings.
        EXPECT_THROW(rec.dispatch(p, {{"input_buffer", &buf}}, &push, 84, {1, 1, 1}), Error);
        // Wrong push-constant size.
        EXPECT_THROW(rec.dispatch(p, {}, &push, 16, {1, 1, 1}), Error);
        // An image where the shader declares a buffer.
        EXPECT_THROW(rec.dispatch(p,
                                  {{"params", &a},
                                   {"input_buffer", &a},
                                   {"output_buffer", &a},
                                   {"in_image", &a},
                                   {"out_image", &a},
                                   {"sampled", &a},
                                   {"read_write_image", &a}},
                                  &push, 84, {1, 1, 1}),
                     Error);
    });
    EXPECT_THROW(ctx().pipeline("no/such/shader"), Error);
    EXPECT_THROW(Buffer::create(ctx(), "empty", 0, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT), Error);
    ImageDesc huge;
    huge.name = "huge";
    huge.width = 1u << 20;
    EXPECT_THROW(Image::create(ctx(), huge), Error);
}

// Resources for every binding of tests/reflect_probe, bound by name; each test below spoils
// one of them and checks that the refusal names the pass and the binding at fault.
class RecorderBindingTest : public RecorderTest {
protected:
    void SetUp() override {
        RecorderTest::SetUp();
        params = Buffer::create(ctx(), "params", 16, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
        in = Buffer::create(ctx(), "in", 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
        out = Buffer::create(ctx(), "out", 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
        src = make("src", VK_FORMAT_R32G32B32A32_SFLOAT, 4, 4);
        dst = make("dst", VK_FORMAT_R32G32B32A32_SFLOAT, 4, 4);
        sampled = make("sampled", VK_FORMAT_R32G32B32A32_SFLOAT, 4, 4);
        rw = make("rw", VK_FORMAT_R32_SFLOAT, 4, 4);
    }
    // The message of the error the dispatch with `binds` raises while recording.
    std::string refusal(std::initializer_list<Bind> binds) {
        std::string message;
        test::submit_and_wait([&](VkCommandBuffer cmd) {
            Recorder rec(ctx(), cmd);
            ProbePush push{};
            auto& p = ctx().pipeline("tests/reflect_probe");
            message = test::error_message_of([&] { rec.dispatch(p, binds, &push, 84, {1, 1, 1}); });
        });
        return message;
    }
    Buffer params, in, out;
    Image src, dst, sampled, rw;
};

TEST_F(RecorderBindingTest, MisspeltNameIsRefusedNamingThePassAndTheName) {
    const std::string msg = refusal({{"params", &params},
                                     {"input_buffer", &in},
                                     {"output_buffer", &out},
                                     {"in_imgae", &src},
                                     {"out_image", &dst},
                                     {"sampled", &sampled},
                                     {"read_write_image", &rw}});
    EXPECT_THAT(msg, HasSubstr("tests/reflect_probe"));
    EXPECT_THAT(msg, HasSubstr("'in_imgae'"));
    // The names the shader does declare, to spot the right one.
    EXPECT_THAT(msg, HasSubstr("params, input_buffer, output_buffer, in_image, out_image, "
                               "sampled, read_write_image"));
}

TEST_F(RecorderBindingTest, MissingBindingIsRefusedNamingIt) {
    const std::string msg = refusal({{"params", &params},
                                     {"input_buffer", &in},
                                     {"output_buffer", &out},
                                     {"in_image", &src},
                                     {"out_image", &dst},
                                     {"read_write_image", &rw}});
    EXPECT_THAT(msg, HasSubstr("tests/reflect_probe"));
    EXPECT_THAT(msg, HasSubstr("'sampled'"));
    EXPECT_THAT(msg, Not(HasSubstr("'in_image'")));
}

TEST_F(RecorderBindingTest, NameBoundTwiceIsRefused) {
    const std::string msg = refusal({{"params", &params},
                                     {"input_buffer", &in},
                                     {"output_buffer", &out},
                                     {"in_image", &src},
                                     {"out_image", &dst},
                                     {"sampled", &sampled},
                                     {"in_image", &rw}});
    EXPECT_THAT(msg, HasSubstr("tests/reflect_probe"));
    EXPECT_THAT(msg, HasSubstr("'in_image' is bound twice"));
}

TEST_F(RecorderBindingTest, ImageAndBufferSwappedIsRefusedNamingTheBinding) {
    // The first binding in the call is checked first: a buffer where an image is declared.
    std::string msg = refusal({{"in_image", &in},
                               {"input_buffer", &src},
                               {"params", &params},
                               {"output_buffer", &out},
                               {"out_image", &dst},
                               {"sampled", &sampled},
                               {"read_write_image", &rw}});
    EXPECT_THAT(msg, HasSubstr("tests/reflect_probe"));
    EXPECT_THAT(msg, HasSubstr("'in_image' is a storage image and needs an image; a buffer"));
    msg = refusal({{"input_buffer", &src},
                   {"in_image", &in},
                   {"params", &params},
                   {"output_buffer", &out},
                   {"out_image", &dst},
                   {"sampled", &sampled},
                   {"read_write_image", &rw}});
    EXPECT_THAT(msg, HasSubstr("'input_buffer' is a storage buffer and needs a buffer; an image"));
}

TEST_F(RecorderBindingTest, EveryBindingByNameInAnyOrderIsAccepted) {
    test::submit_and_wait([&](VkCommandBuffer cmd) {
        Recorder rec(ctx(), cmd);
        ProbePush push{};
        auto& p = ctx().pipeline("tests/reflect_probe");
        EXPECT_NO_THROW(rec.dispatch(p,
                                     {{"read_write_image", &rw},
                                      {"sampled", &sampled},
                                      {"out_image", &dst},
                                      {"in_image", &src},
                                      {"output_buffer", &out},
                                      {"input_buffer", &in},
                                      {"params", &params}},
                                     &push, 84, {1, 1, 1}));
    });
    auto& p = ctx().pipeline("tests/reflect_probe");
    ASSERT_NE(p.binding("sampled"), nullptr);
    EXPECT_EQ(p.binding("sampled")->binding, 5u);
    EXPECT_EQ(p.binding("sampled")->kind, BindingKind::sampled_image);
    EXPECT_EQ(p.binding("no_such_binding"), nullptr);
}

TEST_F(RecorderTest, TimerMeasuresPassesAndMemoryIsReported) {
    GpuTimer timer(ctx());
    Image a = make("timed image", VK_FORMAT_R32G32B32A32_SFLOAT, 64, 64);
    test::submit_and_wait([&](VkCommandBuffer cmd) {
        Recorder rec(ctx(), cmd, &timer);
        ScopedPass pass(rec, "clear");
        rec.clear_image(a, glm::vec4(1.0f));
    });
    const auto times = timer.results();
    ASSERT_EQ(times.size(), 1u);
    EXPECT_EQ(times[0].name, "clear");
    EXPECT_GE(times[0].gpu_ms, 0.0);
    EXPECT_LT(times[0].gpu_ms, 10000.0);

    bool found = false;
    for (const auto& r : ctx().memory_report())
        if (r.name == "timed image") {
            found = true;
            EXPECT_GE(r.bytes, 64u * 64u * 16u);  // at least the texels
        }
    EXPECT_TRUE(found);
    const auto stats = summarize({times, times});
    ASSERT_EQ(stats.size(), 1u);
    EXPECT_EQ(stats[0].samples, 2u);
    EXPECT_NE(format_timing_table(stats).find("clear"), std::string::npos);
    EXPECT_NE(format_timing_json(stats, "dev").find("\"median_ms\""), std::string::npos);
}

TEST_F(RecorderTest, UploadAndReadbackRoundTrip) {
    Image a = make("roundtrip", VK_FORMAT_R32_SFLOAT, 5, 3);
    std::vector<float> v(15);
    for (int i = 0; i < 15; ++i) v[i] = static_cast<float>(i) * 0.25f - 1.0f;
    upload_image(ctx(), a, as_bytes_of(v));
    const auto back = io::read_image_channel(ctx(), a);
    for (int i = 0; i < 15; ++i) EXPECT_EQ(back.pixels[i], v[i]);
    std::vector<float> wrong(3);
    EXPECT_THROW(upload_image(ctx(), a, as_bytes_of(wrong)), Error);
}

}  // namespace
}  // namespace brume::gpu

namespace brume::gpu {
namespace {

class VolumeTest : public test::GpuTest {};

// A 3D image written by one dispatch and sampled by the next (linear filter at texel
// centres returns the texel exactly, up to the 8-bit sub-texel weight grid).
TEST_F(VolumeTest, ThreeDimensionalImageWriteThenSample) {
    ImageDesc d;
    d.name = "volume";
    d.kind = ImageKind::image3d;
    d.format = VK_FORMAT_R32_SFLOAT;
    d.width = 6;
    d.height = 5;
    d.depth = 7;
    Image volume = Image::create(ctx(), d);
    d.name = "unused volume";
    Image unused = Image::create(ctx(), d);
    Buffer samples =
        Buffer::create(ctx(), "samples", 6 * 5 * 7 * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    auto& p = ctx().pipeline("tests/volume_probe");
    for (VkSampler sampler : {ctx().linear_clamp_sampler(), ctx().nearest_clamp_sampler()}) {
        test::submit_and_wait([&](VkCommandBuffer cmd) {
            Recorder rec(ctx(), cmd);
            // Mode 0 writes `volume`; mode 1 samples it (storage write -> sampled read).
            std::uint32_t mode = 0;
            rec.dispatch_over(
                p,
                {{"volume_out", &volume}, {"volume_in", &unused, sampler}, {"samples", &samples}},
                mode, {6, 5, 7});
            mode = 1;
            rec.dispatch_over(
                p,
                {{"volume_out", &unused}, {"volume_in", &volume, sampler}, {"samples", &samples}},
                mode, {6, 5, 7});
        });
        const auto bytes = readback_buffer(ctx(), samples);
        std::vector<float> v(6 * 5 * 7);
        std::memcpy(v.data(), bytes.data(), bytes.size());
        for (int z = 0; z < 7; ++z)
            for (int y = 0; y < 5; ++y)
                for (int x = 0; x < 6; ++x)
                    ASSERT_NEAR(v[(z * 5 + y) * 6 + x], float(x + 10 * y + 100 * z), 1e-3f);
    }
}

}  // namespace
}  // namespace brume::gpu
