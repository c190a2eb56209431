#include "assets/detail_noise.h"

#include <algorithm>
#include <atomic>
#include <mutex>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace brume::assets {

float detail_noise_texel(const NoiseConfig& config, std::uint32_t channel, glm::ivec3 texel) {
    const shd::DetailNoiseChannel c = shader_channel(config, channel);
    return shd::detail_noise_remap(
        c, shd::detail_noise_fbm_texel(c, texel, static_cast<int>(config.size)));
}

DetailNoiseVolume generate_detail_noise(const NoiseConfig& config, const ProgressSink& progress) {
    validate_noise_config(config);
    const std::uint32_t n = config.size;
    DetailNoiseVolume volume;
    volume.size = n;
    volume.rgba.resize(std::size_t{n} * n * n * 4);
    std::array<shd::DetailNoiseChannel, 4> channels;
    for (std::uint32_t c = 0; c < 4; ++c) channels[c] = shader_channel(config, c);

    Progress report(progress);
    report.stage("noise", n);
    std::atomic<std::uint64_t> slices_done{0};
    std::mutex report_mutex;  // Progress is not thread-safe; whoever holds it reports
    const int size = static_cast<int>(n);
    // One task per z-slice: each texel is written by exactly one task, so the bytes do not
    // depend on the schedule.
    tbb::parallel_for(
        tbb::blocked_range<std::uint32_t>(0, n, 1),
        [&](const tbb::blocked_range<std::uint32_t>& range) {
            for (std::uint32_t z = range.begin(); z != range.end(); ++z) {
                std::uint8_t* out = volume.rgba.data() + std::size_t{z} * n * n * 4;
                for (int y = 0; y < size; ++y) {
                    for (int x = 0; x < size; ++x) {
                        const glm::ivec3 texel(x, y, static_cast<int>(z));
                        for (const auto& c : channels) {
                            const float v = shd::detail_noise_remap(
                                c, shd::detail_noise_fbm_texel(c, texel, size));
                            *out++ = static_cast<std::uint8_t>(shd::detail_noise_unorm8(v));
                        }
                    }
                }
                const std::uint64_t done = ++slices_done;
                std::unique_lock lock(report_mutex, std::try_to_lock);
                if (lock.owns_lock()) report.advance(done);
            }
        });
    report.finish();
    volume.stats = noise_stats(volume.rgba);
    return volume;
}

std::array<NoiseChannelStats, 4> noise_stats(const std::vector<std::uint8_t>& rgba) {
    std::array<NoiseChannelStats, 4> stats{};
    std::array<std::uint8_t, 4> lo{255, 255, 255, 255}, hi{0, 0, 0, 0};
    std::array<std::uint64_t, 4> sum{};
    const std::size_t texels = rgba.size() / 4;
    for (std::size_t i = 0; i < texels; ++i) {
        for (int c = 0; c < 4; ++c) {
            const std::uint8_t v = rgba[i * 4 + c];
            lo[c] = std::min(lo[c], v);
            hi[c] = std::max(hi[c], v);
            sum[c] += v;
        }
    }
    for (int c = 0; c < 4; ++c) {
        if (texels == 0) break;
        stats[c].min = lo[c] / 255.0;
        stats[c].max = hi[c] / 255.0;
        stats[c].mean = double(sum[c]) / double(texels) / 255.0;
    }
    return stats;
}

}  // namespace brume::assets
