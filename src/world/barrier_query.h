// Gameplay's questions to the barrier field: the dangerous and deadly distances at a list of
// world points, answered without a stall. A request returns a ticket for the next query pass
// to be recorded (batch B, one per recorded frame); the query pass of that frame F samples
// the frame's field into the ring slot's host-visible buffer, and the answer is read on the
// CPU once frame F has completed, which the frames-in-flight contract (core/frame_ring.h)
// promises when frame F + frames_in_flight records. Nothing waits on the GPU. The public
// types (tickets, answers, limits) are brume/barrier.h's.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "brume/barrier.h"
#include "brume/gpu_resources.h"
#include "core/frame_ring.h"
#include "gpu/recorder.h"
#include "shared/barrier.h"

namespace brume::world {

class BarrierQueries {
public:
    BarrierQueries(gpu::Context& context, core::FrameRing& ring);
    // The buffers go back through the ring: a frame in flight may still write them.
    ~BarrierQueries();
    BarrierQueries(const BarrierQueries&) = delete;
    BarrierQueries& operator=(const BarrierQueries&) = delete;

    // Points for the next query pass recorded (this frame's, or the next frame's once this
    // frame's is recorded). Throws brume::Error naming `where`.points[i] for a non-finite
    // point, and the limit when the batch's points would exceed barrier_max_query_points.
    BarrierTicket request(std::span<const glm::vec3> points, const char* where);
    // This frame's query pass over `field` (the box in `params`): answers the batch so far.
    void record(gpu::Recorder& rec, gpu::Image& field, shd::BarrierQueryParams params);

    BarrierQueryStatus status(const BarrierTicket& ticket);
    // The answer, one per point in request order, once ready (nullopt before or after).
    std::optional<std::vector<BarrierDistance>> take(const BarrierTicket& ticket);

private:
    // Reads the answers of every recorded frame that has completed.
    void harvest();

    struct Slot {
        gpu::Buffer points;     // host-visible: this frame's points (vec4)
        gpu::Buffer distances;  // host-visible: the answers (vec4: dangerous, deadly, within)
        std::uint64_t frame = UINT64_MAX;  // the ring frame that recorded it
        std::uint64_t batch = UINT64_MAX;
        std::uint32_t count = 0;
        bool in_flight = false;
    };
    struct Answer {
        std::uint64_t frame = 0;  // the ring frame that recorded it
        std::uint64_t batch = 0;
        std::vector<glm::vec4> distances;
        std::vector<bool> taken;  // per ticket's first point: one take per ticket
    };
    core::FrameRing& ring_;
    std::array<Slot, core::k_max_frames_in_flight> slots_;
    std::vector<glm::vec4> batch_;  // the next query pass's points so far
    std::uint64_t batch_id_ = 0;    // the next query pass's batch
    std::deque<Answer> answers_;
};

}  // namespace brume::world
