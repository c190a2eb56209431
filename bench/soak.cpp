// The long soak: 10,000 frames (by default) of every medium Brume renders, the fog volumes
// and their density textures changed every frame, with the process's resident memory and
// Brume's own memory report along the way. Reported, never asserted (the suite's soak test
// asserts the bound over 1000 frames).
//
//   brume_soak [--frames N] [--width W] [--height H] [--every K]
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <string>

#include <fmt/format.h>

#include "brume/error.h"
#include "soak/soak_run.h"

int main(int argc, char** argv) {
    brume::soak::SoakOptions o;
    o.frames = 10000;
    o.change_every_frame = true;
    o.sample_every = 1000;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::uint32_t {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "error: %s needs a value\n", a.c_str());
                std::exit(2);
            }
            const long v = std::strtol(argv[++i], nullptr, 10);
            if (v < 1 || v > 1000000) {
                std::fprintf(stderr, "error: %s %s: must be an integer in 1..1000000\n", a.c_str(),
                             argv[i]);
                std::exit(2);
            }
            return static_cast<std::uint32_t>(v);
        };
        if (a == "--frames") {
            o.frames = value();
        } else if (a == "--width") {
            o.width = value();
        } else if (a == "--height") {
            o.height = value();
        } else if (a == "--every") {
            o.sample_every = value();
        } else if (a == "--help" || a == "-h") {
            std::printf(
                "brume_soak [--frames N (10000)] [--width W (32)] [--height H (18)] "
                "[--every K (1000): memory sampled every K frames]\n");
            return 0;
        } else {
            std::fprintf(stderr, "error: unknown option '%s' (see --help)\n", a.c_str());
            return 2;
        }
    }
    try {
        auto ctx = brume::gpu::Context::create({});
        const auto t0 = std::chrono::steady_clock::now();
        const auto samples = brume::soak::run_soak(*ctx, o);
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        fmt::print(
            "soak: {} frames at {}x{} on {}, fog volumes and density textures changed "
            "every frame, {:.1f} s ({:.2f} ms a frame)\n",
            o.frames, o.width, o.height, ctx->info().name, s, 1e3 * s / o.frames);
        fmt::print("{:>8}  {:>14}  {:>14}\n", "frame", "resident MiB", "Brume KiB");
        for (const auto& x : samples)
            fmt::print("{:>8}  {:>14.2f}  {:>14.1f}\n", x.frame,
                       double(x.resident_bytes) / (1 << 20), double(x.brume_bytes) / 1024.0);
        // Growth per frame after the first tenth (caches and pools settled).
        const auto& first = samples[samples.size() > 2 ? 1 : 0];
        const auto& last = samples.back();
        if (last.frame > first.frame)
            fmt::print(
                "from frame {} to {}: resident {:+.1f} KiB ({:+.3f} KiB a frame), "
                "Brume {:+.1f} KiB\n",
                first.frame, last.frame,
                (double(last.resident_bytes) - double(first.resident_bytes)) / 1024.0,
                (double(last.resident_bytes) - double(first.resident_bytes)) / 1024.0 /
                    double(last.frame - first.frame),
                (double(last.brume_bytes) - double(first.brume_bytes)) / 1024.0);
        return 0;
    } catch (const brume::Error& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
}
