// The detail noise on the GPU (src/voxel/detail_noise_texture.h, shaders/tests/
// detail_noise_probe.comp): the uploaded texture reads back as the file's bytes, a REPEAT
// sampler across the seam equals the CPU's trilinear interpolation of the wrapped texels, and
// the GLSL build of shaders/shared/detail_noise.h evaluates the same noise as the C++ build.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "assets/detail_noise.h"
#include "assets/noise_config.h"
#include "gpu/recorder.h"
#include "support/gpu_fixture.h"
#include "support/test_files.h"
#include "voxel/detail_noise_texture.h"
#include "voxel/ktx2.h"

namespace brume {
namespace {

struct ProbePush {
    shd::DetailNoiseChannel channel;
    std::uint32_t mode = 0;
    std::uint32_t count = 0;
    std::uint32_t pad0 = 0, pad1 = 0;
};
static_assert(sizeof(ProbePush) == 64);

class DetailNoiseGpu : public test::GpuTest {
protected:
    // Runs the probe over `inputs` (or `count` texels in mode 0) and returns its outputs.
    std::vector<glm::vec4> probe(voxel::DetailNoiseTexture& texture, std::uint32_t mode,
                                 const std::vector<glm::vec4>& inputs, std::uint32_t count,
                                 const shd::DetailNoiseChannel& channel = {}) {
        const std::uint64_t bytes = std::uint64_t{std::max(count, 1u)} * 16;
        gpu::Buffer in =
            gpu::Buffer::create(ctx(), "probe inputs", bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
        gpu::Buffer out =
            gpu::Buffer::create(ctx(), "probe outputs", bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
        std::vector<glm::vec4> padded = inputs;
        padded.resize(std::max(count, 1u), glm::vec4(0.0f));
        gpu::upload_buffer(ctx(), in, gpu::as_bytes_of(padded));
        ProbePush push;
        push.channel = channel;
        push.mode = mode;
        push.count = count;
        test::submit_and_wait([&](VkCommandBuffer cmd) {
            gpu::Recorder rec(ctx(), cmd);
            auto& p = ctx().pipeline("tests/detail_noise_probe");
            rec.dispatch_over(p,
                              {{"noise", &texture.image(), texture.sampler()},
                               {"inputs", &in},
                               {"outputs", &out}},
                              push, {count, 1, 1});
        });
        const auto raw = gpu::readback_buffer(ctx(), out);
        std::vector<glm::vec4> result(count);
        std::memcpy(result.data(), raw.data(), std::size_t{count} * 16);
        return result;
    }
};

assets::NoiseConfig small_config() {
    assets::NoiseConfig c =
        assets::load_noise_config(BRUME_SOURCE_DIR "/assets/noise/default.json");
    c.size = 16;
    // Octaves dropped until the finest keeps two texels per cell (8 cells at 16 texels).
    for (auto& ch : c.channels)
        while (assets::finest_frequency(ch) > c.size / 2) --ch.octaves;
    return c;
}

TEST_F(DetailNoiseGpu, UploadedTexelsReadBackAsTheFileBytes) {
    // UNORM8 -> float -> x 255 rounds back to the byte exactly (the conversion error is far
    // under half a step), so the comparison is exact; through a KTX2 file on disk, as loaded.
    const assets::DetailNoiseVolume noise = assets::generate_detail_noise(small_config(), {});
    test::TempDir dir("noise_gpu");
    const std::string path = dir.file("noise.ktx2");
    voxel::write_ktx2(path, {16, 16, 16, noise.rgba});
    voxel::DetailNoiseTexture texture = voxel::DetailNoiseTexture::load(ctx(), path);
    const std::uint32_t n = 16 * 16 * 16;
    const std::vector<glm::vec4> fetched = probe(texture, 0, {}, n);
    for (std::uint32_t i = 0; i < n; ++i) {
        for (int c = 0; c < 4; ++c) {
            ASSERT_EQ(std::lround(fetched[i][c] * 255.0f), noise.rgba[std::size_t(i) * 4 + c])
                << "texel " << i << " channel " << c;
        }
    }
    const auto back = gpu::readback_image(ctx(), texture.image());
    ASSERT_EQ(back.size(), noise.rgba.size());
    EXPECT_EQ(std::memcmp(back.data(), noise.rgba.data(), back.size()), 0);
}

TEST_F(DetailNoiseGpu, RepeatSamplerAcrossTheSeamMatchesCpuTrilinear) {
    const std::uint32_t size = 16;
    const assets::DetailNoiseVolume noise = assets::generate_detail_noise(small_config(), {});
    voxel::DetailNoiseTexture texture =
        voxel::DetailNoiseTexture::create(ctx(), {size, size, size, noise.rgba});
    // Points on and around the seams of all three axes: exactly on the wrap (u = 0, 1, 2, -1),
    // within a texel of it, and beyond [0, 1] where REPEAT must wrap.
    std::vector<glm::vec4> points;
    std::uint32_t state = 3;
    auto next = [&state]() {
        state = shd::detail_noise_hash(glm::uvec4(state, 5u, 6u, 7u)).x;
        return float(state >> 8) / 16777216.0f;
    };
    const float texel = 1.0f / float(size);
    for (float u : {0.0f, 1.0f, 2.0f, -1.0f, 0.5f * texel, -0.5f * texel, 1.0f - 0.25f * texel}) {
        for (int i = 0; i < 16; ++i) points.push_back(glm::vec4(u, next(), next(), 0.0f));
    }
    for (int i = 0; i < 1500; ++i) {
        glm::vec4 p(next(), next(), next(), 0.0f);
        const int axis = i % 3;
        p[axis] = (next() - 0.5f) * 4.0f * texel + float(int(next() * 4.0f) - 1);  // near a wrap
        points.push_back(p);
    }
    const std::uint32_t count = static_cast<std::uint32_t>(points.size());
    const std::vector<glm::vec4> sampled = probe(texture, 1, points, count);

    auto texel_value = [&](int x, int y, int z, int c) {
        const int n = static_cast<int>(size);
        x = ((x % n) + n) % n;
        y = ((y % n) + n) % n;
        z = ((z % n) + n) % n;
        return noise.rgba[((std::size_t(z) * size + y) * size + x) * 4 + c] / 255.0;
    };
    double worst_excess = -1.0, worst_error = 0.0;
    for (std::uint32_t i = 0; i < count; ++i) {
        // Vulkan's linear filter: texel coordinate u size - 0.5, its floor and fraction, the
        // eight neighbours wrapped (REPEAT), weights the fractions' products.
        const glm::dvec3 t = glm::dvec3(glm::vec3(points[i])) * double(size) - 0.5;
        const glm::dvec3 f0 = glm::floor(t);
        const glm::dvec3 a = t - f0;
        const glm::ivec3 i0(f0);
        for (int c = 0; c < 4; ++c) {
            double expected = 0.0, lo = 1.0, hi = 0.0;
            for (int k = 0; k < 8; ++k) {
                const glm::ivec3 o(k & 1, (k >> 1) & 1, (k >> 2) & 1);
                const double w =
                    (o.x ? a.x : 1.0 - a.x) * (o.y ? a.y : 1.0 - a.y) * (o.z ? a.z : 1.0 - a.z);
                const double v = texel_value(i0.x + o.x, i0.y + o.y, i0.z + o.z, c);
                expected += w * v;
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
            // The filter's weights are quantised (8 sub-texel bits on lavapipe): each axis's
            // fraction is off by up to 1/256, moving the result by up to 1/256 of the spread of
            // the neighbours per axis; an 8-bit filter path rounds the result to 1/255 too.
            const double bound = 3.0 * (hi - lo) / 256.0 + 1.0 / 255.0 + 1e-6;
            const double error = std::abs(sampled[i][c] - expected);
            worst_error = std::max(worst_error, error);
            worst_excess = std::max(worst_excess, error - bound);
            ASSERT_LE(error, bound) << "point " << i << " (" << points[i].x << ", " << points[i].y
                                    << ", " << points[i].z << ") channel " << c;
        }
    }
    RecordProperty("worst_error", std::to_string(worst_error));
    std::printf("worst |GPU - CPU trilinear| = %.6f (bound margin %.6f)\n", worst_error,
                -worst_excess);
}

TEST_F(DetailNoiseGpu, GlslBuildOfTheSharedMathsMatchesCpp) {
    // The same header compiled as GLSL (the probe) and as C++. Vulkan rounds +, -, * correctly
    // but allows sqrt and / a few ulps and may fuse a * b + c, so positions differ by ~1e-6
    // cells; the field is continuous with a slope under ~10 per cell at these frequencies, so
    // 1e-4 bounds the difference of the fBm (measured below 1e-5).
    const assets::NoiseConfig config =
        assets::load_noise_config(BRUME_SOURCE_DIR "/assets/noise/default.json");
    voxel::DetailNoiseTexture texture =
        voxel::DetailNoiseTexture::create(ctx(), {1, 1, 1, {0, 0, 0, 0}});
    std::vector<glm::vec4> points;
    std::uint32_t state = 11;
    auto next = [&state]() {
        state = shd::detail_noise_hash(glm::uvec4(state, 8u, 9u, 10u)).x;
        return float(state >> 8) / 16777216.0f;
    };
    for (int i = 0; i < 2048; ++i)
        points.push_back(glm::vec4(next() * 3.0f - 1.0f, next(), next() * 2.0f, 0.0f));
    const std::uint32_t count = static_cast<std::uint32_t>(points.size());
    double worst = 0.0;
    for (std::uint32_t c = 0; c < 4; ++c) {
        const shd::DetailNoiseChannel ch = assets::shader_channel(config, c);
        const std::vector<glm::vec4> gpu_values = probe(texture, 2, points, count, ch);
        for (std::uint32_t i = 0; i < count; ++i) {
            const float fbm = shd::detail_noise_fbm(ch, glm::vec3(points[i]));
            ASSERT_NEAR(gpu_values[i].x, fbm, 1e-4f) << "channel " << c << " point " << i;
            ASSERT_NEAR(gpu_values[i].y, shd::detail_noise_remap(ch, fbm), 2e-4f);
            worst = std::max(worst, double(std::abs(gpu_values[i].x - fbm)));
        }
    }
    std::printf("worst |GPU - CPU fBm| = %.3g\n", worst);
}

}  // namespace
}  // namespace brume
