// A long run holds its memory flat: 1000 frames of every medium at a tiny size.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "gpu/pipeline.h"
#include "soak/soak_run.h"
#include "support/gpu_fixture.h"

namespace brume {
namespace {

class Soak : public test::GpuTest {};

// Between frame 100 and the last (1000), after every cache and pool has settled:
// - Brume's own memory report (every image and buffer it allocated) may not grow at all:
//   everything it allocates is sized by the first frames of each kind (the staging slots
//   at their largest frame's need, the graph's images at the output size).
// - The process's resident memory may grow by at most 4 MiB: a leak of 4.7 KB a frame
//   exceeds it over these 900 frames, and a driver that compiles and keeps a shader variant
//   per pass and frame (lavapipe with uniform-dependent branches, gpu/pipeline.cpp) grows
//   1.4-3.7 MB a frame. Measured: 0 KiB (128.13 MiB at frame 100 and at frame 999,
//   validation on).
TEST_F(Soak, ThousandFramesOfEveryMediumKeepMemoryFlat) {
    soak::SoakOptions options;
    options.frames = 1000;
    const auto samples = soak::run_soak(ctx(), options);
    const soak::Sample* at_100 = nullptr;
    for (const auto& s : samples)
        if (s.frame == 100) at_100 = &s;
    ASSERT_NE(at_100, nullptr);
    const soak::Sample& last = samples.back();
    ASSERT_EQ(last.frame, options.frames - 1);
    for (const auto& s : samples)
        std::printf("frame %5u  resident %8.2f MiB  live heap %8.2f MiB  brume %8.1f KiB\n",
                    s.frame, double(s.resident_bytes) / (1 << 20),
                    double(s.live_heap_bytes) / (1 << 20), double(s.brume_bytes) / 1024.0);
    EXPECT_EQ(last.brume_bytes, at_100->brume_bytes);
    // The process's memory: its resident size, or under AddressSanitizer (whose quarantine
    // and allocator hold freed pages) its live heap, with the same 4 MiB bound.
    const bool sanitized = BRUME_SOAK_SANITIZED != 0;
    const double before = double(sanitized ? at_100->live_heap_bytes : at_100->resident_bytes);
    const double after = double(sanitized ? last.live_heap_bytes : last.resident_bytes);
    ASSERT_GT(before, 0.0);
    const double growth = after - before;
    std::printf("%s growth from frame 100 to %u: %.1f KiB (%.2f KiB a frame)\n",
                sanitized ? "live heap" : "resident", last.frame, growth / 1024.0,
                growth / 1024.0 / double(last.frame - 100));
    EXPECT_LE(growth, 4.0 * (1 << 20));
}

// What keeps lavapipe from compiling a shader variant per bind (gpu/pipeline.cpp): there, a
// uniform block is reflected and bound as a read-only storage buffer; elsewhere it stays a
// uniform block. Both are read the same way by the shader (explicit offsets).
TEST_F(Soak, UniformBlocksAreReadOnlyStorageBuffersOnLavapipe) {
    const bool lavapipe = ctx().info().name.find("llvmpipe") != std::string::npos;
    ASSERT_EQ(ctx().state().uniform_blocks_as_storage, lavapipe);
    const gpu::BindingInfo* froxel = ctx().pipeline("froxel/populate").binding("froxel");
    ASSERT_NE(froxel, nullptr);
    EXPECT_EQ(froxel->kind,
              lavapipe ? gpu::BindingKind::storage_buffer : gpu::BindingKind::uniform_buffer);
    EXPECT_TRUE(froxel->reads);
    EXPECT_FALSE(froxel->writes);
}

}  // namespace
}  // namespace brume
