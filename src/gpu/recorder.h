// Records Brume's passes into a command buffer (Brume's own or the host's). A dispatch
// names the resources it binds; what each binding does (read, write, sampled) comes from
// the shader's reflection, and the recorder inserts exactly the barriers and layout
// transitions that follow from each resource's previous use. Nothing is hand-placed.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <vulkan/vulkan.h>

#include "brume/gpu.h"
#include "brume/gpu_resources.h"
#include "brume/gpu_timer.h"
#include "gpu/pipeline.h"

namespace brume::gpu {

// One resource for the shader binding of that reflected name (see BindingInfo::name), e.g.
// `gpu::Bind{"prev_media", &image}`, `gpu::Bind{"volumes", &buffer}`.
struct Bind {
    Bind() = default;  // binds nothing: a slot of a fixed array filled in later
    Bind(std::string_view binding_name, Image* bound_image,
         VkSampler image_sampler = VK_NULL_HANDLE)
        : name(binding_name), image(bound_image), sampler(image_sampler) {}
    // Only `range` of the image (a mip level of a chain, a layer of an array): its view,
    // and barriers scoped to it. as_2d: a single layer of an array as a 2D image.
    Bind(std::string_view binding_name, Image* bound_image, Subresources image_range,
         bool as_2d_view = false, VkSampler image_sampler = VK_NULL_HANDLE)
        : name(binding_name),
          image(bound_image),
          sampler(image_sampler),
          range(image_range),
          ranged(true),
          as_2d(as_2d_view) {}
    Bind(std::string_view binding_name, Buffer* bound_buffer)
        : name(binding_name), buffer(bound_buffer) {}
    // A descriptor array (`uniform sampler2D textures[4]`): one image per element, in order;
    // the span must outlive the dispatch call.
    Bind(std::string_view binding_name, std::span<Image* const> bound_images,
         VkSampler image_sampler = VK_NULL_HANDLE)
        : name(binding_name), images(bound_images), sampler(image_sampler) {}

    std::string_view name;  // must outlive the dispatch call (a literal, in practice)
    Image* image = nullptr;
    Buffer* buffer = nullptr;
    std::span<Image* const> images;      // a descriptor array
    VkSampler sampler = VK_NULL_HANDLE;  // sampled images: the context's linear clamp if null
    Subresources range;                  // the whole image unless `ranged`
    bool ranged = false;
    bool as_2d = false;
};

class Recorder {
public:
    Recorder(Context& context, VkCommandBuffer cmd, GpuTimer* timer = nullptr);

    VkCommandBuffer command_buffer() const { return cmd_; }
    Context& context() const { return context_; }

    // Binds every binding the shader declares, each by its name (a name the shader does not
    // declare, one bound twice, a declared one left unbound or an image for a buffer or the
    // reverse is a brume::Error naming the pass and binding) and dispatches `groups`
    // workgroups.
    void dispatch(Pipeline& pipeline, std::span<const Bind> binds, const void* push,
                  std::uint32_t push_bytes, glm::uvec3 groups);
    void dispatch(Pipeline& pipeline, std::initializer_list<Bind> binds, const void* push,
                  std::uint32_t push_bytes, glm::uvec3 groups) {
        dispatch(pipeline, std::span<const Bind>(binds.begin(), binds.size()), push, push_bytes,
                 groups);
    }
    template <class Push>
    void dispatch(Pipeline& pipeline, std::initializer_list<Bind> binds, const Push& push,
                  glm::uvec3 groups) {
        dispatch(pipeline, binds, &push, sizeof(Push), groups);
    }
    // One invocation per element of `extent`, rounded up to whole workgroups.
    template <class Push>
    void dispatch_over(Pipeline& pipeline, std::initializer_list<Bind> binds, const Push& push,
                       glm::uvec3 extent) {
        dispatch(pipeline, binds, &push, sizeof(Push), pipeline.groups_for(extent));
    }

    // Writes up to 64 KiB into a buffer in command order (per-frame constants).
    void update_buffer(Buffer& buffer, const void* data, std::uint32_t bytes);
    void clear_image(Image& image, glm::vec4 value);
    void copy_buffer_to_image(Buffer& src, Image& dst);
    // Copies several boxes of `src` into mip 0, layer 0 of `dst` in one command: each
    // region's texels, tightly packed from its buffer offset (whole blocks for a
    // block-compressed image), into the box at `offset` of size `extent`.
    struct ImageRegion {
        std::uint64_t buffer_offset = 0;
        glm::uvec3 offset{0u}, extent{0u};
    };
    void copy_buffer_to_image_regions(Buffer& src, Image& dst,
                                      std::span<const ImageRegion> regions);
    void copy_image_to_buffer(Image& src, Buffer& dst);
    void copy_buffer(Buffer& src, Buffer& dst, std::uint64_t bytes, std::uint64_t src_offset = 0,
                     std::uint64_t dst_offset = 0);
    // Makes transfer writes to a host-visible buffer visible to the host after the submit.
    void make_host_visible(Buffer& buffer);
    // Hands an image back to the host in `layout`, visible to its `stages` / `access`.
    void release_to_host(Image& image, VkImageLayout layout, VkPipelineStageFlags2 stages,
                         VkAccessFlags2 access);

    // Timestamped scope; passes nest no deeper than one level.
    void begin_pass(std::string_view name);
    void end_pass();

private:
    void use_image(Image& image, VkPipelineStageFlags2 stage, VkAccessFlags2 access, bool write,
                   VkImageLayout layout, const Subresources& range = {});
    void use_buffer(Buffer& buffer, VkPipelineStageFlags2 stage, VkAccessFlags2 access, bool write);
    void flush_barriers();

    Context& context_;
    VkCommandBuffer cmd_;
    GpuTimer* timer_;
    std::uint32_t open_pass_ = UINT32_MAX;
    std::vector<VkImageMemoryBarrier2> image_barriers_;
    std::vector<VkBufferMemoryBarrier2> buffer_barriers_;
};

// RAII pass scope: `auto pass = ScopedPass(rec, "froxel populate");`
class ScopedPass {
public:
    ScopedPass(Recorder& rec, std::string_view name) : rec_(rec) { rec_.begin_pass(name); }
    ~ScopedPass() { rec_.end_pass(); }
    ScopedPass(const ScopedPass&) = delete;
    ScopedPass& operator=(const ScopedPass&) = delete;

private:
    Recorder& rec_;
};

}  // namespace brume::gpu
