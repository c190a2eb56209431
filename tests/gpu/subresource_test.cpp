// Barriers scoped to subresources: a mip chain built level by level in one command buffer
// (each pass samples level k - 1 while it writes level k, two layouts in one image), and the
// layers of an array written one by one through 2D views of each. Synchronization
// validation is on: a barrier that covered the whole image, or missed a level, is a message.
#include <array>
#include <cmath>
#include <span>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gpu/recorder.h"
#include "io/gpu_readback.h"
#include "support/gpu_fixture.h"
#include "support/test_files.h"

namespace brume {
namespace {

using ::testing::HasSubstr;

class Subresources : public test::GpuTest {};

struct Push {
    std::uint32_t mode;
    float value;
};

gpu::Image image(gpu::Context& ctx, const char* name, std::uint32_t size, std::uint32_t mips,
                 std::uint32_t layers = 1) {
    gpu::ImageDesc d;
    d.name = name;
    d.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    d.kind = layers > 1 ? gpu::ImageKind::image2d_array : gpu::ImageKind::image2d;
    d.width = d.height = size;
    d.mips = mips;
    d.layers = layers;
    return gpu::Image::create(ctx, d);
}

TEST_F(Subresources, AMipChainIsBuiltLevelByLevelWithBarriersPerLevel) {
    constexpr std::uint32_t size = 16, mips = 5;  // 16, 8, 4, 2, 1
    gpu::Image chain = image(ctx(), "chain", size, mips);
    std::vector<float> texels(std::size_t(size) * size * 4);
    for (std::uint32_t y = 0; y < size; ++y)
        for (std::uint32_t x = 0; x < size; ++x)
            for (int c = 0; c < 4; ++c)
                texels[(std::size_t(y) * size + x) * 4 + c] = float(x * x + 3 * y + c);
    gpu::upload_image(ctx(), chain, gpu::as_bytes_of(texels));
    gpu::Image level2 = image(ctx(), "level 2 out", 4, 1),
               level4 = image(ctx(), "level 4 out", 1, 1);
    auto& p = ctx().pipeline("tests/mip_probe");
    const VkSampler nearest = ctx().nearest_clamp_sampler();
    test::submit_and_wait([&](VkCommandBuffer cmd) {
        gpu::Recorder rec(ctx(), cmd);
        for (std::uint32_t k = 1; k < mips; ++k) {
            const std::uint32_t s = size >> k;
            rec.dispatch(p,
                         {gpu::Bind{"finer", &chain, gpu::Subresources{k - 1, 1}, false, nearest},
                          gpu::Bind{"coarser", &chain, gpu::Subresources{k, 1}}},
                         Push{0u, 0.0f}, p.groups_for({s, s, 1}));
        }
        rec.dispatch(p,
                     {gpu::Bind{"finer", &chain, gpu::Subresources{2, 1}, false, nearest},
                      gpu::Bind{"coarser", &level2}},
                     Push{2u, 0.0f}, p.groups_for({4, 4, 1}));
        rec.dispatch(p,
                     {gpu::Bind{"finer", &chain, gpu::Subresources{4, 1}, false, nearest},
                      gpu::Bind{"coarser", &level4}},
                     Push{2u, 0.0f}, p.groups_for({1, 1, 1}));
    });
    // Level 2 is the mean of each 4x4 block; level 4 the mean of all (box filters of
    // powers of two compose exactly; the sums of these small integers are exact in float).
    const io::ImageRGBA32F l2 = io::read_image_rgba(ctx(), level2);
    for (std::uint32_t by = 0; by < 4; ++by)
        for (std::uint32_t bx = 0; bx < 4; ++bx) {
            double sum = 0.0;
            for (std::uint32_t y = 4 * by; y < 4 * by + 4; ++y)
                for (std::uint32_t x = 4 * bx; x < 4 * bx + 4; ++x) sum += double(x * x + 3 * y);
            EXPECT_FLOAT_EQ(l2.at(bx, by)[0], float(sum / 16.0)) << bx << ", " << by;
        }
    double all = 0.0;
    for (std::uint32_t y = 0; y < size; ++y)
        for (std::uint32_t x = 0; x < size; ++x) all += double(x * x + 3 * y);
    EXPECT_FLOAT_EQ(io::read_image_rgba(ctx(), level4).at(0, 0)[2], float(all / 256.0 + 2.0));
}

TEST_F(Subresources, TheLayersOfAnArrayAreWrittenOneByOne) {
    constexpr std::uint32_t layers = 4;
    gpu::Image array = image(ctx(), "layers", 8, 1, layers);
    gpu::Image unused = image(ctx(), "unused", 8, 1);
    auto& p = ctx().pipeline("tests/mip_probe");
    test::submit_and_wait([&](VkCommandBuffer cmd) {
        gpu::Recorder rec(ctx(), cmd);
        for (std::uint32_t l = 0; l < layers; ++l)
            rec.dispatch(p,
                         {gpu::Bind{"finer", &unused},
                          gpu::Bind{"coarser", &array, gpu::Subresources{0, 1, l, 1}, true}},
                         Push{1u, float(l + 1)}, p.groups_for({8, 8, 1}));
    });
    const std::vector<std::byte> bytes = gpu::readback_image(ctx(), array);
    ASSERT_EQ(bytes.size(), std::size_t(8) * 8 * layers * 16);
    const float* f = reinterpret_cast<const float*>(bytes.data());
    for (std::uint32_t l = 0; l < layers; ++l)
        EXPECT_EQ(f[std::size_t(l) * 8 * 8 * 4 + 5], float(l + 1)) << "layer " << l;
}

TEST_F(Subresources, AStorageBindingOfAWholeChainOrARangeOutsideTheImageIsRefused) {
    gpu::Image chain = image(ctx(), "chain", 16, 3), out = image(ctx(), "out", 4, 1);
    auto& p = ctx().pipeline("tests/mip_probe");
    std::string whole, outside;
    test::submit_and_wait([&](VkCommandBuffer cmd) {
        gpu::Recorder rec(ctx(), cmd);
        whole = test::error_message_of([&] {
            rec.dispatch(p, {gpu::Bind{"finer", &out}, gpu::Bind{"coarser", &chain}},
                         Push{1u, 0.0f}, {1, 1, 1});
        });
        outside = test::error_message_of([&] {
            rec.dispatch(
                p,
                {gpu::Bind{"finer", &chain, gpu::Subresources{3, 1}}, gpu::Bind{"coarser", &out}},
                Push{0u, 0.0f}, {1, 1, 1});
        });
    });
    EXPECT_THAT(whole,
                HasSubstr("storage image 'coarser' ('chain') must bind one mip level of its 3"));
    EXPECT_THAT(outside, HasSubstr("image 'chain': mips 3+1"));
}

}  // namespace
}  // namespace brume

namespace brume {
namespace {

TEST_F(Subresources, ADescriptorArrayBindsOneImagePerElementInOrder) {
    auto& p = ctx().pipeline("tests/array_probe");
    const gpu::BindingInfo* layers = p.binding("layers");
    ASSERT_NE(layers, nullptr);
    EXPECT_EQ(layers->count, 3u);
    EXPECT_EQ(layers->kind, gpu::BindingKind::sampled_image);
    std::vector<gpu::Image> sources;
    for (int i = 0; i < 3; ++i) {
        sources.push_back(image(ctx(), "source", 4, 1));
        test::submit_and_wait([&](VkCommandBuffer cmd) {
            gpu::Recorder rec(ctx(), cmd);
            rec.clear_image(sources.back(), glm::vec4(float(i + 1)));
        });
    }
    gpu::Image out = image(ctx(), "sum", 4, 1);
    const std::array<gpu::Image*, 3> elements = {&sources[0], &sources[1], &sources[2]};
    const std::array<gpu::Image*, 2> too_few = {&sources[0], &sources[1]};
    std::string refused;
    test::submit_and_wait([&](VkCommandBuffer cmd) {
        gpu::Recorder rec(ctx(), cmd);
        refused = test::error_message_of([&] {
            rec.dispatch(p,
                         {gpu::Bind{"layers", std::span<gpu::Image* const>(too_few)},
                          gpu::Bind{"sum", &out}},
                         nullptr, 0, {1, 1, 1});
        });
        rec.dispatch(
            p,
            {gpu::Bind{"layers", std::span<gpu::Image* const>(elements)}, gpu::Bind{"sum", &out}},
            nullptr, 0, p.groups_for({4, 4, 1}));
    });
    EXPECT_THAT(refused, HasSubstr("binding 'layers' is an array of 3 images; 2 given"));
    EXPECT_EQ(io::read_image_rgba(ctx(), out).at(3, 2)[0], 321.0f) << "1 + 10 x 2 + 100 x 3";
}

}  // namespace
}  // namespace brume
