#include "world/barrier_query.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "brume/error.h"
#include "world/barrier_passes.h"

namespace brume::world {

BarrierQueries::BarrierQueries(gpu::Context& context, core::FrameRing& ring) : ring_(ring) {
    const std::uint64_t bytes = std::uint64_t(barrier_max_query_points) * sizeof(glm::vec4);
    for (std::uint32_t s = 0; s < ring.frames_in_flight(); ++s) {
        slots_[s].points =
            gpu::Buffer::create(context, fmt::format("barrier query points {}", s), bytes,
                                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUse::upload);
        slots_[s].distances =
            gpu::Buffer::create(context, fmt::format("barrier query distances {}", s), bytes,
                                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryUse::readback);
    }
}

BarrierQueries::~BarrierQueries() {
    for (Slot& slot : slots_) {
        if (slot.points) ring_.retire(std::move(slot.points));
        if (slot.distances) ring_.retire(std::move(slot.distances));
    }
}

void BarrierQueries::harvest() {
    const std::uint64_t now = ring_.frame();
    for (std::uint32_t s = 0; s < ring_.frames_in_flight(); ++s) {
        Slot& slot = slots_[s];
        // Frame F has completed once frame F + frames_in_flight records (core/frame_ring.h).
        if (!slot.in_flight || slot.frame + ring_.frames_in_flight() > now) continue;
        Answer a;
        a.frame = slot.frame;
        a.batch = slot.batch;
        a.distances.resize(slot.count);
        std::memcpy(a.distances.data(), slot.distances.mapped(), slot.count * sizeof(glm::vec4));
        a.taken.assign(slot.count, false);
        answers_.push_back(std::move(a));
        slot.in_flight = false;
    }
    while (!answers_.empty() &&
           answers_.front().frame + ring_.frames_in_flight() + barrier_answer_keep_frames <= now)
        answers_.pop_front();
}

BarrierTicket BarrierQueries::request(std::span<const glm::vec3> points, const char* where) {
    harvest();
    if (batch_.size() + points.size() > barrier_max_query_points)
        throw Error(fmt::format(
            "{}.points: {} points in one frame ({} requested now): at most {} a frame", where,
            batch_.size() + points.size(), points.size(), barrier_max_query_points));
    for (std::size_t i = 0; i < points.size(); ++i)
        if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y) ||
            !std::isfinite(points[i].z))
            throw Error(fmt::format("{}.points[{}]: ({}, {}, {}) is not a finite position", where,
                                    i, points[i].x, points[i].y, points[i].z));
    BarrierTicket t;
    t.batch = batch_id_;
    t.first = std::uint32_t(batch_.size());
    t.count = std::uint32_t(points.size());
    for (const glm::vec3& p : points) batch_.push_back(glm::vec4(p, 1.0f));
    return t;
}

void BarrierQueries::record(gpu::Recorder& rec, gpu::Image& field, shd::BarrierQueryParams params) {
    harvest();
    const std::uint64_t batch = batch_id_++;
    if (batch_.empty()) return;
    Slot& slot = slots_[ring_.slot()];
    // The slot's last frame has completed and was harvested above: its buffers are free.
    std::memcpy(slot.points.mapped(), batch_.data(), batch_.size() * sizeof(glm::vec4));
    slot.frame = ring_.frame();
    slot.batch = batch;
    slot.count = std::uint32_t(batch_.size());
    slot.in_flight = true;
    batch_.clear();
    params.count = glm::uvec4(slot.count, 0u, 0u, 0u);
    record_barrier_query_pass(rec, field, params, slot.points, slot.distances);
}

BarrierQueryStatus BarrierQueries::status(const BarrierTicket& ticket) {
    harvest();
    for (const Answer& a : answers_)
        if (a.batch == ticket.batch)
            return ticket.first + ticket.count <= a.distances.size() &&
                           (ticket.count == 0 || !a.taken[ticket.first])
                       ? BarrierQueryStatus::ready
                       : BarrierQueryStatus::gone;
    for (std::uint32_t s = 0; s < ring_.frames_in_flight(); ++s)
        if (slots_[s].in_flight && slots_[s].batch == ticket.batch)
            return BarrierQueryStatus::pending;
    if (ticket.batch == batch_id_) return BarrierQueryStatus::pending;  // not yet recorded
    return BarrierQueryStatus::gone;
}

std::optional<std::vector<BarrierDistance>> BarrierQueries::take(const BarrierTicket& ticket) {
    if (status(ticket) != BarrierQueryStatus::ready) return std::nullopt;
    for (Answer& a : answers_) {
        if (a.batch != ticket.batch) continue;
        std::vector<BarrierDistance> out(ticket.count);
        for (std::uint32_t i = 0; i < ticket.count; ++i) {
            const glm::vec4& d = a.distances[ticket.first + i];
            out[i].dangerous_m = d.x;
            out[i].deadly_m = d.y;
            out[i].reach = d.z > 0.5f ? BarrierReach::within : BarrierReach::beyond;
        }
        if (ticket.count > 0) a.taken[ticket.first] = true;
        return out;
    }
    return std::nullopt;
}

}  // namespace brume::world
