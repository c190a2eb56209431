#include "app/noise_job.h"

#include <cctype>
#include <chrono>
#include <filesystem>
#include <thread>

#include <fmt/format.h>

#include "brume/error.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "voxel/ktx2.h"

namespace brume {

namespace {
constexpr std::array<char, 4> k_channel_names = {'r', 'g', 'b', 'a'};
}  // namespace

std::vector<std::uint32_t> noise_slice_depths(std::uint32_t size) {
    return {0, size / 4, size / 2, 3 * size / 4};
}

NoiseJobReport run_noise_job(const NoiseJobOptions& options, const assets::ProgressSink& progress) {
    if (options.out_path.empty()) throw Error("--out: the texture's file name is empty");
    NoiseJobReport report;
    report.config = assets::load_noise_config(options.config_path);
    // Every input checked before the work: the slices' folder too.
    if (!options.slices_dir.empty()) io::prepare_output_dir(options.slices_dir, "--slices");
    const auto start = std::chrono::steady_clock::now();
    assets::DetailNoiseVolume volume = assets::generate_detail_noise(report.config, progress);
    report.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report.stats = volume.stats;

    const std::uint32_t n = volume.size;
    voxel::Rgba8Volume ktx{n, n, n, std::move(volume.rgba)};
    voxel::write_ktx2(options.out_path, ktx);
    std::error_code ec;
    report.ktx2_bytes = std::filesystem::file_size(options.out_path, ec);
    if (ec) throw Error(options.out_path + ": written, but cannot be read back: " + ec.message());
    report.files.push_back(options.out_path);

    if (!options.slices_dir.empty()) {
        for (std::uint32_t z : noise_slice_depths(n)) {
            for (std::uint32_t c = 0; c < 4; ++c) {
                io::ImageRGBA8 img = io::ImageRGBA8::make(n, n, {0, 0, 0, 255});
                for (std::uint32_t y = 0; y < n; ++y) {
                    for (std::uint32_t x = 0; x < n; ++x) {
                        const std::uint8_t v =
                            ktx.texels[(std::size_t{z} * n * n + std::size_t{y} * n + x) * 4 + c];
                        std::uint8_t* p = img.at(x, y);
                        p[0] = p[1] = p[2] = v;
                    }
                }
                const std::string path = (std::filesystem::path(options.slices_dir) /
                                          fmt::format("noise_{}_z{:03}.png", k_channel_names[c], z))
                                             .string();
                io::write_png(path, img);
                report.files.push_back(path);
            }
        }
    }
    return report;
}

std::string format_noise_summary(const NoiseJobReport& report) {
    const assets::NoiseConfig& c = report.config;
    std::string out = fmt::format("detail noise {0}x{0}x{0} RGBA8, seed {1}\n", c.size, c.seed);
    out += fmt::format("{:<8} {:<16} {:>9} {:>8} {:>6} {:>6} {:>6}\n", "channel", "kind",
                       "frequency", "octaves", "min", "max", "mean");
    for (std::size_t i = 0; i < 4; ++i) {
        const auto& ch = c.channels[i];
        const auto& s = report.stats[i];
        out += fmt::format("{:<8} {:<16} {:>9} {:>8} {:>6.3f} {:>6.3f} {:>6.3f}\n",
                           char(std::toupper(k_channel_names[i])), assets::noise_kind_name(ch.kind),
                           ch.frequency, ch.octaves, s.min, s.max, s.mean);
    }
    out += fmt::format("generated in {:.2f} s on {} threads; wrote {} files ({}: {} bytes)\n",
                       report.seconds, std::thread::hardware_concurrency(), report.files.size(),
                       report.files.empty() ? "" : report.files.front(), report.ktx2_bytes);
    return out;
}

}  // namespace brume
