// Gameplay's questions to the barrier field: the dangerous and deadly distances at a list of
// world points, answered without a stall. A request in frame F returns a ticket; the query
// pass of frame F samples that frame's field into the ring slot's host-visible buffer, and
// the answer is read on the CPU once frame F has completed, which the frames-in-flight
// contract (core/frame_ring.h) promises when frame F + frames_in_flight records. Nothing
// waits on the GPU.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "brume/gpu_resources.h"
#include "core/frame_ring.h"
#include "gpu/recorder.h"
#include "shared/barrier.h"

namespace brume::world {

// Points per frame, all requests together: 64 KiB of points a ring slot. Gameplay asks about
// a few dozen (players, NPCs, projectiles); a frame's worth of thousands is a bug.
inline constexpr std::uint32_t barrier_max_query_points = 4096;
// Frames an answer is kept after it arrived; an answer not taken by then is dropped, so
// forgotten tickets cannot grow memory.
inline constexpr std::uint32_t barrier_answer_keep_frames = 8;

enum class BarrierReach : std::uint32_t {
    within,  // the point lies in the box: the distances are measured
    beyond,  // outside the box (farther than the range from the camera along an axis): the
             // field knows nothing there and the distances are 0, not a measurement
};

struct BarrierDistance {
    float dangerous_m = 0.0f;  // signed: negative inside dangerous (or deadly) fog
    float deadly_m = 0.0f;     // signed: negative inside deadly fog
    BarrierReach reach = BarrierReach::beyond;
};

struct BarrierTicket {
    std::uint64_t frame = UINT64_MAX;  // the frame whose field answers it
    std::uint32_t first = 0;           // its points in that frame's batch
    std::uint32_t count = 0;
};

enum class BarrierQueryStatus {
    pending,  // its frame has not completed yet
    ready,    // take() returns the answer
    gone,     // taken, dropped after barrier_answer_keep_frames, or never issued
};

class BarrierQueries {
public:
    BarrierQueries(gpu::Context& context, core::FrameRing& ring);
    // The buffers go back through the ring: a frame in flight may still write them.
    ~BarrierQueries();
    BarrierQueries(const BarrierQueries&) = delete;
    BarrierQueries& operator=(const BarrierQueries&) = delete;

    // Points for this frame's query pass. Throws brume::Error naming `where`.points[i] for a
    // non-finite point, and the limit when this frame's points would exceed
    // barrier_max_query_points or the frame's query pass has already been recorded.
    BarrierTicket request(std::span<const glm::vec3> points, const char* where);
    // This frame's query pass over `field` (the box in `params`).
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
        std::uint64_t frame = UINT64_MAX;
        std::uint32_t count = 0;
        bool in_flight = false;
    };
    struct Answer {
        std::uint64_t frame = 0;
        std::vector<glm::vec4> distances;
        std::vector<bool> taken;  // per ticket's first point: one take per ticket
    };
    core::FrameRing& ring_;
    std::array<Slot, core::k_max_frames_in_flight> slots_;
    std::vector<glm::vec4> batch_;  // this frame's points so far
    std::uint64_t batch_frame_ = UINT64_MAX;
    bool batch_recorded_ = false;
    std::deque<Answer> answers_;
};

}  // namespace brume::world
