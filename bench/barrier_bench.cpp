// The barrier field's generation (src/world/barrier_field.h): GPU time per pass at the
// talk's 128^3 and at 256^3, against the exact Euclidean transform on the CPU
// (world/barrier_cpu.h, Felzenszwalb-Huttenlocher, one thread) of the same seed. Reported,
// never asserted; the device is printed with the numbers.
//
//   brume_barrier_bench [frames] [size]   (default 5 timed frames after one warm-up; both
//                                          sizes, or only `size`)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <fmt/format.h>

#include "brume/gpu_timer.h"
#include "core/frame_graph.h"
#include "core/frame_ring.h"
#include "gpu/context_state.h"
#include "gpu/recorder.h"
#include "world/barrier_cpu.h"
#include "world/barrier_field.h"

namespace {

using namespace brume;

// A shroud-like seed: a valley of dangerous fog with a deadly core, blobs above it.
std::vector<std::uint8_t> seed_classes(std::uint32_t n) {
    std::vector<std::uint8_t> out(std::size_t(n) * n * n);
    const float s = float(n) / 128.0f;
    for (std::uint32_t z = 0; z < n; ++z)
        for (std::uint32_t y = 0; y < n; ++y)
            for (std::uint32_t x = 0; x < n; ++x) {
                const glm::vec3 p = glm::vec3(x, y, z) / s;
                const float floor = 30.0f + 12.0f * std::sin(p.x / 17.0f) * std::cos(p.z / 23.0f);
                std::uint8_t c = 0;
                if (p.y < floor - 20.0f)
                    c = shd::BARRIER_GEOMETRY;
                else if (p.y < floor)
                    c = glm::length(p - glm::vec3(64.0f, 25.0f, 64.0f)) < 20.0f
                            ? shd::BARRIER_DANGEROUS | shd::BARRIER_DEADLY
                            : shd::BARRIER_DANGEROUS;
                else if ((x * 7 + y * 13 + z * 3) % 1009 == 0)
                    c = shd::BARRIER_DANGEROUS;
                out[(std::size_t(z) * n + y) * n + x] = c;
            }
    return out;
}

gpu::Image volume(gpu::Context& ctx, const char* name, VkFormat format, std::uint32_t n,
                  const std::vector<std::uint8_t>& texels) {
    gpu::ImageDesc d;
    d.name = name;
    d.format = format;
    d.kind = gpu::ImageKind::image3d;
    d.width = d.height = d.depth = n;
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    gpu::Image image = gpu::Image::create(ctx, d);
    gpu::upload_image(ctx, image, gpu::as_bytes_of(texels));
    return image;
}

void bench_size(gpu::Context& ctx, std::uint32_t n, std::uint32_t frames) {
    const auto classes = seed_classes(n);
    std::vector<std::uint8_t> rg(classes.size() * 2), r(classes.size());
    for (std::size_t i = 0; i < classes.size(); ++i) {
        rg[2 * i] = (classes[i] & shd::BARRIER_DANGEROUS) ? 255 : 0;
        rg[2 * i + 1] = (classes[i] & shd::BARRIER_DEADLY) ? 255 : 0;
        r[i] = (classes[i] & shd::BARRIER_GEOMETRY) ? 255 : 0;
    }
    gpu::Image classification = volume(ctx, "bench classification", VK_FORMAT_R8G8_UNORM, n, rg);
    gpu::Image occupancy = volume(ctx, "bench occupancy", VK_FORMAT_R8_UNORM, n, r);
    const world::BarrierVolume c{&classification, glm::vec3(0.0f), 1.0f};
    const world::BarrierVolume o{&occupancy, glm::vec3(0.0f), 1.0f};

    world::BarrierSettings settings;
    settings.resolution = n;
    core::FrameRing ring(ctx, 2);
    core::FrameGraph graph(ctx, ring, 1, 1);
    world::BarrierField field(ctx, ring, settings);
    field.declare(graph);
    gpu::GpuTimer timer(ctx);
    std::vector<std::vector<gpu::PassTime>> times;
    for (std::uint32_t f = 0; f <= frames; ++f) {
        ring.begin_frame(f);
        // The camera walks half a voxel a frame: the box re-centres every other frame.
        field.prepare(glm::vec3(float(n / 2) + 0.5f * float(f), float(n / 2), float(n / 2)), c, &o);
        graph.begin_frame();
        timer.reset();
        ctx.state().immediate([&](VkCommandBuffer cmd) {
            gpu::Recorder rec(ctx, cmd, &timer);
            graph.execute(rec);
        });
        if (f > 0) times.push_back(timer.results());  // the first frame compiles pipelines
    }
    const auto stats = gpu::summarize(times);
    double total = 0.0;
    for (const auto& s : stats) total += s.median_ms;
    std::printf("\n== barrier field %u^3 at 1 m (+-%u m), %s ==\n%s", n, n / 2,
                ctx.info().name.c_str(), gpu::format_timing_table(stats).c_str());
    std::printf("GPU generation (sum of medians): %.2f ms; transform memory %.1f MiB\n", total,
                double(world::barrier_memory_bytes(n)) / (1024.0 * 1024.0));

    const auto t0 = std::chrono::steady_clock::now();
    const auto exact = world::barrier_exact_distances(classes, n);
    const double cpu_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf(
        "CPU exact transform (Felzenszwalb-Huttenlocher, both channels, one thread): "
        "%.1f ms (%zu voxels)\n",
        cpu_ms, exact.size());
}

}  // namespace

int main(int argc, char** argv) {
    const std::uint32_t frames = argc > 1 ? std::uint32_t(std::atoi(argv[1])) : 5u;
    auto ctx = gpu::Context::create({});
    const std::uint32_t only = argc > 2 ? std::uint32_t(std::atoi(argv[2])) : 0u;
    for (std::uint32_t n : {128u, 256u})
        if (only == 0 || only == n) bench_size(*ctx, n, frames);
    return 0;
}
