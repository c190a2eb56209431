// Running the barrier field on the GPU for the tests: a frames-in-flight ring, a frame graph
// holding only the field's passes, the sources uploaded from class patterns or volumes.
#pragma once

#include <cstring>
#include <functional>
#include <vector>

#include <glm/glm.hpp>

#include "barrier/barrier_fixtures.h"
#include "core/frame_graph.h"
#include "core/frame_ring.h"
#include "gpu/recorder.h"
#include "support/gpu_fixture.h"
#include "world/barrier_field.h"

namespace brume::test {

inline gpu::Image make_volume(gpu::Context& ctx, const char* name, VkFormat format,
                              glm::uvec3 extent, std::span<const std::byte> texels) {
    gpu::ImageDesc d;
    d.name = name;
    d.format = format;
    d.kind = gpu::ImageKind::image3d;
    d.width = extent.x;
    d.height = extent.y;
    d.depth = extent.z;
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    gpu::Image image = gpu::Image::create(ctx, d);
    gpu::upload_image(ctx, image, texels);
    return image;
}

// Sources that reproduce a class pattern exactly through the seed pass: RG8 fog densities
// (255 where the class holds) and R8 occupancy, one texel per voxel of the box at `origin`.
struct PatternSources {
    gpu::Image classification, occupancy;
    world::BarrierVolume classification_volume, occupancy_volume;
    bool has_geometry = false;

    PatternSources(gpu::Context& ctx, const std::vector<std::uint8_t>& classes, std::uint32_t n,
                   glm::ivec3 origin_voxel, float voxel_m) {
        std::vector<std::uint8_t> rg(classes.size() * 2), r(classes.size());
        for (std::size_t i = 0; i < classes.size(); ++i) {
            rg[2 * i] = (classes[i] & shd::BARRIER_DANGEROUS) ? 255 : 0;
            rg[2 * i + 1] = (classes[i] & shd::BARRIER_DEADLY) ? 255 : 0;
            r[i] = (classes[i] & shd::BARRIER_GEOMETRY) ? 255 : 0;
            has_geometry |= r[i] != 0;
        }
        classification = make_volume(ctx, "test classification", VK_FORMAT_R8G8_UNORM,
                                     glm::uvec3(n), gpu::as_bytes_of(rg));
        occupancy = make_volume(ctx, "test occupancy", VK_FORMAT_R8_UNORM, glm::uvec3(n),
                                gpu::as_bytes_of(r));
        const glm::vec3 origin = glm::vec3(origin_voxel) * voxel_m;
        classification_volume = {&classification, origin, voxel_m};
        occupancy_volume = {&occupancy, origin, voxel_m};
    }
    const world::BarrierVolume* occupancy_or_null() const {
        return has_geometry ? &occupancy_volume : nullptr;
    }
};

class BarrierRunner {
public:
    BarrierRunner(gpu::Context& ctx, const world::BarrierSettings& settings,
                  std::uint32_t frames_in_flight = 2)
        : ctx_(ctx),
          ring_(ctx, frames_in_flight),
          graph_(ctx, ring_, 1, 1),
          field_(ctx, ring_, settings) {
        field_.declare(graph_);
    }

    // One frame: begin, prepare, `between` (requests), execute, submit and wait.
    void frame(glm::vec3 camera, const world::BarrierVolume& classification,
               const world::BarrierVolume* occupancy, const std::function<void()>& between = {}) {
        ring_.begin_frame(frame_++);
        field_.prepare(camera, classification, occupancy);
        if (between) between();
        graph_.begin_frame();
        submit_and_wait([&](VkCommandBuffer cmd) {
            gpu::Recorder rec(ctx_, cmd);
            graph_.execute(rec);
        });
    }
    // The stored SNORM pairs, voxel by voxel (x fastest).
    std::vector<glm::i16vec2> field_texels() {
        const auto bytes = gpu::readback_image(ctx_, graph_.image(field_.field()));
        std::vector<glm::i16vec2> out(bytes.size() / 4);
        std::memcpy(out.data(), bytes.data(), out.size() * 4);
        return out;
    }
    std::vector<std::uint8_t> classes() {
        const auto bytes = gpu::readback_image(ctx_, graph_.image(field_.classes()));
        std::vector<std::uint8_t> out(bytes.size());
        std::memcpy(out.data(), bytes.data(), out.size());
        return out;
    }
    world::BarrierField& field() { return field_; }
    core::FrameRing& ring() { return ring_; }
    std::uint64_t next_frame() const { return frame_; }

private:
    gpu::Context& ctx_;
    core::FrameRing ring_;
    core::FrameGraph graph_;
    world::BarrierField field_;
    std::uint64_t frame_ = 0;
};

// The box whose voxel 0 is `origin_voxel`: a camera in the middle of voxel N / 2.
inline glm::vec3 camera_for_box(glm::ivec3 origin_voxel, std::uint32_t n, float voxel_m) {
    return (glm::vec3(origin_voxel + int(n / 2)) + 0.5f) * voxel_m;
}

}  // namespace brume::test
