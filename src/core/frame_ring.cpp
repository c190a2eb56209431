#include "core/frame_ring.h"

#include <algorithm>
#include <cstring>

#include <fmt/format.h>

#include "brume/error.h"

namespace brume::core {

namespace {
// The first staging buffer of a slot; it doubles when a frame needs more.
constexpr std::uint64_t k_initial_staging_bytes = 256u << 10;
// Copies start at multiples of 16 bytes (any buffer copy alignment a device asks for).
constexpr std::uint64_t k_staging_alignment = 16;
}  // namespace

FrameRing::FrameRing(gpu::Context& context, std::uint32_t frames_in_flight)
    : context_(context), frames_in_flight_(frames_in_flight) {
    if (frames_in_flight == 0 || frames_in_flight > k_max_frames_in_flight)
        throw Error(fmt::format("frames in flight: {} is outside 1 .. {}", frames_in_flight,
                                k_max_frames_in_flight));
}

void FrameRing::begin_frame(std::uint64_t number) {
    if (started_ && number <= frame_)
        throw Error(fmt::format("frame number {} after {}: it must grow each recorded frame",
                                number, frame_));
    frame_ = number;
    started_ = true;
    // Frame `number` may only start once `number - frames_in_flight` completed, so whatever
    // was retired while recording that frame or earlier is unused now.
    while (!retired_.empty() && retired_.front().frame + frames_in_flight_ <= number)
        retired_.pop_front();
    slots_[slot()].used = 0;
}

void FrameRing::retire(gpu::Buffer&& buffer) {
    if (buffer) retired_.push_back({frame_, std::move(buffer)});
}

void FrameRing::retire(gpu::Image&& image) {
    if (image) retired_.push_back({frame_, std::move(image)});
}

void FrameRing::upload(gpu::Recorder& rec, gpu::Buffer& dst, const void* data, std::uint64_t bytes,
                       std::uint64_t dst_offset) {
    if (bytes == 0) return;
    if (dst_offset + bytes > dst.size())
        throw Error(fmt::format("upload of {} bytes at {} into '{}' of {} bytes", bytes, dst_offset,
                                dst.name(), dst.size()));
    Slot& s = slots_[slot()];
    std::uint64_t at =
        (s.used + k_staging_alignment - 1) / k_staging_alignment * k_staging_alignment;
    if (!s.staging || at + bytes > s.staging.size()) {
        // A bigger buffer (twice the last, so a slot settles at its largest frame's need);
        // this frame's earlier copies still read the old one, so it is retired, not freed.
        std::uint64_t size =
            std::max(k_initial_staging_bytes, s.staging ? 2 * s.staging.size() : 0);
        while (size < bytes) size *= 2;
        retire(std::move(s.staging));
        s.staging = gpu::Buffer::create(context_, fmt::format("staging ring slot {}", slot()), size,
                                        VK_BUFFER_USAGE_TRANSFER_SRC_BIT, gpu::MemoryUse::upload);
        at = 0;
    }
    std::memcpy(static_cast<std::byte*>(s.staging.mapped()) + at, data, bytes);
    rec.copy_buffer(s.staging, dst, bytes, at, dst_offset);
    s.used = at + bytes;
}

}  // namespace brume::core
