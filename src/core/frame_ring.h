// The frames-in-flight ring: the engine records frame F while up to `frames_in_flight - 1`
// earlier frames may still run on the GPU; it promises that frame F - frames_in_flight has
// completed when it records frame F (the usual contract of engine middleware). The ring
// turns that promise into two services:
//   - deferred deletion: a resource a recorded frame may still use is retired, not freed,
//     and destroyed once the frames that could use it have completed;
//   - staging uploads: bytes for the GPU are copied into the current slot's host-visible
//     memory and the copy is recorded into the frame's command buffer (no blocking
//     transfer inside a frame). Each slot's memory grows to the largest frame's need and
//     is then reused, so memory stays flat.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <variant>

#include "brume/gpu_resources.h"
#include "gpu/recorder.h"

namespace brume::core {

inline constexpr std::uint32_t k_max_frames_in_flight = 3;

class FrameRing {
public:
    FrameRing(gpu::Context& context, std::uint32_t frames_in_flight);

    // Starts frame `number` (it must grow by at least one each frame): frees what was
    // retired frames_in_flight or more frames ago and rewinds this slot's staging memory.
    void begin_frame(std::uint64_t number);
    std::uint64_t frame() const { return frame_; }
    std::uint32_t slot() const { return std::uint32_t(frame_ % frames_in_flight_); }
    std::uint32_t frames_in_flight() const { return frames_in_flight_; }

    // Keeps a resource the frames in flight may use alive until they have completed.
    void retire(gpu::Buffer&& buffer);
    void retire(gpu::Image&& image);
    std::size_t retired() const { return retired_.size(); }

    // Copies `bytes` into this slot's staging memory and records their copy into `dst` at
    // `dst_offset` (a transfer destination buffer).
    void upload(gpu::Recorder& rec, gpu::Buffer& dst, const void* data, std::uint64_t bytes,
                std::uint64_t dst_offset = 0);

private:
    struct Slot {
        gpu::Buffer staging;
        std::uint64_t used = 0;
    };
    struct Retired {
        std::uint64_t frame = 0;
        std::variant<gpu::Buffer, gpu::Image> resource;
    };
    gpu::Context& context_;
    std::uint32_t frames_in_flight_;
    std::uint64_t frame_ = 0;
    bool started_ = false;
    std::array<Slot, k_max_frames_in_flight> slots_;
    std::deque<Retired> retired_;
};

}  // namespace brume::core
