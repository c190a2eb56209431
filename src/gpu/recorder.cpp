#include "gpu/recorder.h"

#include <array>
#include <string>

#include <fmt/format.h>

#include "brume/error.h"
#include "gpu/context_state.h"

namespace brume::gpu {

// ---------------------------------------------------------------------------------------
// GpuTimer

GpuTimer::GpuTimer(Context& context, std::uint32_t max_passes)
    : context_(context), max_passes_(max_passes) {
    VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    info.queryType = VK_QUERY_TYPE_TIMESTAMP;
    info.queryCount = 2 * max_passes;
    check_vk(vkCreateQueryPool(context.device(), &info, nullptr, &pool_), "vkCreateQueryPool");
    reset();
}

GpuTimer::~GpuTimer() {
    vkDestroyQueryPool(context_.device(), pool_, nullptr);
}

void GpuTimer::reset() {
    vkResetQueryPool(context_.device(), pool_, 0, 2 * max_passes_);
    names_.clear();
}

std::uint32_t GpuTimer::begin(VkCommandBuffer cmd, std::string_view name) {
    if (names_.size() >= max_passes_)
        throw Error(fmt::format("GpuTimer: more than {} passes in one frame", max_passes_));
    const auto pass = static_cast<std::uint32_t>(names_.size());
    names_.emplace_back(name);
    vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_, 2 * pass);
    return pass;
}

void GpuTimer::end(VkCommandBuffer cmd, std::uint32_t pass) {
    vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_, 2 * pass + 1);
}

std::vector<PassTime> GpuTimer::results() const {
    std::vector<PassTime> out;
    if (names_.empty()) return out;
    std::vector<std::uint64_t> ticks(2 * names_.size());
    check_vk(vkGetQueryPoolResults(
                 context_.device(), pool_, 0, static_cast<std::uint32_t>(ticks.size()),
                 ticks.size() * sizeof(std::uint64_t), ticks.data(), sizeof(std::uint64_t),
                 VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
             "vkGetQueryPoolResults");
    const double ns_per_tick = context_.info().timestamp_period_ns;
    for (std::size_t i = 0; i < names_.size(); ++i) {
        const double ticks_elapsed = static_cast<double>(ticks[2 * i + 1] - ticks[2 * i]);
        out.push_back({names_[i], ticks_elapsed * ns_per_tick * 1e-6});
    }
    return out;
}

// ---------------------------------------------------------------------------------------
// Recorder

Recorder::Recorder(Context& context, VkCommandBuffer cmd, GpuTimer* timer)
    : context_(context), cmd_(cmd), timer_(timer) {}

namespace {
constexpr VkAccessFlags2 k_write_bits =
    VK_ACCESS_2_SHADER_WRITE_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT |
    VK_ACCESS_2_TRANSFER_WRITE_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT | VK_ACCESS_2_HOST_WRITE_BIT;

struct Hazard {
    bool needed = false;
    VkPipelineStageFlags2 src_stages = 0;
    VkAccessFlags2 src_access = 0;
};

// The one rule every barrier comes from: a pending write must be made visible to a reader
// (read-after-write) and ordered before a writer (write-after-write); earlier reads must
// finish before a writer (write-after-read); a layout change orders everything before it.
Hazard hazard(const AccessState& st, VkPipelineStageFlags2 stage, bool write, bool layout_change) {
    Hazard h;
    if (layout_change) {
        h.needed = true;
        h.src_stages = st.write_stages | st.read_stages;
        h.src_access = st.write_access;
    } else if (write) {
        if (st.write_stages || st.read_stages) {
            h.needed = true;
            h.src_stages = st.write_stages | st.read_stages;
            h.src_access = st.write_access;
        }
    } else if (st.write_stages && (st.visible_stages & stage) != stage) {
        h.needed = true;
        h.src_stages = st.write_stages;
        h.src_access = st.write_access;
    }
    if (h.src_stages == 0) h.src_stages = VK_PIPELINE_STAGE_2_NONE;
    return h;
}

bool same_state(const AccessState& a, const AccessState& b) {
    return a.layout == b.layout && a.write_stages == b.write_stages &&
           a.write_access == b.write_access && a.visible_stages == b.visible_stages &&
           a.read_stages == b.read_stages;
}

void advance(AccessState& st, VkPipelineStageFlags2 stage, VkAccessFlags2 access, bool write,
             bool barrier_placed) {
    if (write) {
        st.write_stages = stage;
        st.write_access = access & k_write_bits;
        st.visible_stages = 0;
        st.read_stages = 0;
    } else {
        if (barrier_placed) st.visible_stages |= stage;
        st.read_stages |= stage;
    }
}
}  // namespace

void Recorder::use_image(Image& image, VkPipelineStageFlags2 stage, VkAccessFlags2 access,
                         bool write, VkImageLayout layout, const Subresources& range) {
    const Subresources r = image.resolve(range);
    // One barrier for the whole range when its subresources agree (the common case); else
    // one per subresource, each from its own last use.
    bool uniform = true;
    const AccessState first = image.state(r.base_mip, r.base_layer);
    for (std::uint32_t m = r.base_mip; m < r.base_mip + r.mip_count && uniform; ++m)
        for (std::uint32_t l = r.base_layer; l < r.base_layer + r.layer_count; ++l)
            if (!same_state(image.state(m, l), first)) {
                uniform = false;
                break;
            }
    auto use = [&](AccessState& st, std::uint32_t mip, std::uint32_t mips, std::uint32_t layer,
                   std::uint32_t layers, bool place) {
        const bool layout_change = st.layout != layout;
        const Hazard h = hazard(st, stage, write, layout_change);
        if (h.needed && place) {
            VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
            b.srcStageMask = h.src_stages;
            b.srcAccessMask = h.src_access;
            b.dstStageMask = stage;
            b.dstAccessMask = access;
            b.oldLayout = st.layout;
            b.newLayout = layout;
            b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
            b.image = image.handle();
            b.subresourceRange = {image.aspect(), mip, mips, layer, layers};
            image_barriers_.push_back(b);
        }
        st.layout = layout;
        if (layout_change && !write) {
            // The transition is ordered before this reader; later readers in other stages
            // still need a dependency on it.
            st.write_stages = stage;
            st.write_access = 0;
            st.visible_stages = stage;
            st.read_stages = stage;
            return;
        }
        advance(st, stage, access, write, h.needed);
    };
    for (std::uint32_t m = r.base_mip; m < r.base_mip + r.mip_count; ++m)
        for (std::uint32_t l = r.base_layer; l < r.base_layer + r.layer_count; ++l) {
            const bool whole = uniform && m == r.base_mip && l == r.base_layer;
            use(image.state(m, l), uniform ? r.base_mip : m, uniform ? r.mip_count : 1,
                uniform ? r.base_layer : l, uniform ? r.layer_count : 1, !uniform || whole);
        }
}

void Recorder::use_buffer(Buffer& buffer, VkPipelineStageFlags2 stage, VkAccessFlags2 access,
                          bool write) {
    AccessState& st = buffer.state();
    const Hazard h = hazard(st, stage, write, false);
    if (h.needed) {
        VkBufferMemoryBarrier2 b{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
        b.srcStageMask = h.src_stages;
        b.srcAccessMask = h.src_access;
        b.dstStageMask = stage;
        b.dstAccessMask = access;
        b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        b.buffer = buffer.handle();
        b.offset = 0;
        b.size = VK_WHOLE_SIZE;
        buffer_barriers_.push_back(b);
    }
    advance(st, stage, access, write, h.needed);
}

void Recorder::flush_barriers() {
    if (image_barriers_.empty() && buffer_barriers_.empty()) return;
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.imageMemoryBarrierCount = static_cast<std::uint32_t>(image_barriers_.size());
    dep.pImageMemoryBarriers = image_barriers_.data();
    dep.bufferMemoryBarrierCount = static_cast<std::uint32_t>(buffer_barriers_.size());
    dep.pBufferMemoryBarriers = buffer_barriers_.data();
    vkCmdPipelineBarrier2(cmd_, &dep);
    image_barriers_.clear();
    buffer_barriers_.clear();
}

namespace {
const char* kind_name(BindingKind kind) {
    switch (kind) {
        case BindingKind::storage_image:
            return "storage image";
        case BindingKind::sampled_image:
            return "sampled image";
        case BindingKind::storage_buffer:
            return "storage buffer";
        case BindingKind::uniform_buffer:
            return "uniform buffer";
    }
    return "resource";
}

std::string declared_names(const ShaderReflection& refl) {
    std::string names;
    for (const auto& b : refl.bindings) names += (names.empty() ? "" : ", ") + b.name;
    return names.empty() ? "none" : names;
}
}  // namespace

void Recorder::dispatch(Pipeline& pipeline, std::span<const Bind> binds, const void* push,
                        std::uint32_t push_bytes, glm::uvec3 groups) {
    const auto& refl = pipeline.reflection();
    if (push_bytes != refl.push_constant_bytes)
        throw Error(
            fmt::format("pass '{}': {} bytes of push constants given, the shader "
                        "declares {}",
                        pipeline.name(), push_bytes, refl.push_constant_bytes));

    // Fixed storage: recording a dispatch allocates nothing.
    constexpr std::size_t k_max_bindings = 32;
    if (refl.bindings.size() > k_max_bindings)
        throw Error(
            fmt::format("pass '{}': more than {} bindings", pipeline.name(), k_max_bindings));
    // Every name is resolved and checked before anything is recorded, so a refused dispatch
    // leaves no barrier or resource state behind. bound[i] binds refl.bindings[i].
    std::array<const Bind*, k_max_bindings> bound{};
    for (const Bind& b : binds) {
        std::size_t index = 0;
        while (index < refl.bindings.size() && refl.bindings[index].name != b.name) ++index;
        if (index == refl.bindings.size())
            throw Error(fmt::format("pass '{}': the shader declares no binding '{}' (it has: {})",
                                    pipeline.name(), b.name, declared_names(refl)));
        const BindingInfo& info = refl.bindings[index];
        if (bound[index])
            throw Error(
                fmt::format("pass '{}': binding '{}' is bound twice", pipeline.name(), info.name));
        const bool wants_image =
            info.kind == BindingKind::storage_image || info.kind == BindingKind::sampled_image;
        const bool array = !b.images.empty();
        if (array || info.count > 1) {
            if (!wants_image)
                throw Error(fmt::format(
                    "pass '{}': binding '{}' is an array of buffers, which Brume does not bind",
                    pipeline.name(), info.name));
            if (b.images.size() != info.count || b.image || b.buffer)
                throw Error(fmt::format(
                    "pass '{}': binding '{}' is an array of {} images; {} given", pipeline.name(),
                    info.name, info.count,
                    array ? fmt::format("{}", b.images.size()) : std::string("one resource")));
            for (std::size_t e = 0; e < b.images.size(); ++e)
                if (!b.images[e])
                    throw Error(fmt::format("pass '{}': binding '{}': element {} is null",
                                            pipeline.name(), info.name, e));
            bound[index] = &b;
            continue;
        }
        if (wants_image != (b.image != nullptr) || (b.image && b.buffer) ||
            (!b.image && !b.buffer)) {
            const char* given = b.image && b.buffer ? "both an image and a buffer"
                                : b.image           ? "an image"
                                : b.buffer          ? "a buffer"
                                                    : "nothing";
            throw Error(fmt::format("pass '{}': binding '{}' is a {} and needs {}; {} was given",
                                    pipeline.name(), info.name, kind_name(info.kind),
                                    wants_image ? "an image" : "a buffer", given));
        }
        if (b.image && info.kind == BindingKind::storage_image &&
            b.image->resolve(b.range).mip_count != 1)
            throw Error(fmt::format(
                "pass '{}': storage image '{}' ('{}') must bind one mip level of its {}",
                pipeline.name(), info.name, b.image->desc().name, b.image->desc().mips));
        if (b.image) b.image->resolve(b.range);  // a range outside the image is refused here
        bound[index] = &b;
    }
    std::string unbound;
    for (std::size_t i = 0; i < refl.bindings.size(); ++i)
        if (!bound[i]) unbound += (unbound.empty() ? "'" : ", '") + refl.bindings[i].name + "'";
    if (!unbound.empty())
        throw Error(fmt::format("pass '{}': nothing bound to the shader's binding(s) {}",
                                pipeline.name(), unbound));

    std::array<VkWriteDescriptorSet, k_max_bindings> writes;
    std::array<VkDescriptorImageInfo, k_max_bindings> image_infos;  // arrays' elements too
    std::array<VkDescriptorBufferInfo, k_max_bindings> buffer_infos;
    std::size_t slot = 0, image_slot = 0;
    std::size_t descriptors = 0;
    for (const BindingInfo& info : refl.bindings) descriptors += info.count;
    if (descriptors > k_max_bindings)
        throw Error(fmt::format("pass '{}': {} descriptors, more than {}", pipeline.name(),
                                descriptors, k_max_bindings));
    constexpr VkPipelineStageFlags2 cs = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
    for (std::size_t i = 0; i < refl.bindings.size(); ++i) {
        const BindingInfo* info = &refl.bindings[i];
        const Bind& b = *bound[i];
        VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstBinding = info->binding;
        w.descriptorCount = 1;
        VkAccessFlags2 access = 0;
        if (info->reads) access |= VK_ACCESS_2_SHADER_READ_BIT;
        if (info->writes) access |= VK_ACCESS_2_SHADER_WRITE_BIT;
        switch (info->kind) {
            case BindingKind::storage_image:
            case BindingKind::sampled_image: {
                const bool storage = info->kind == BindingKind::storage_image;
                const VkImageLayout layout =
                    storage ? VK_IMAGE_LAYOUT_GENERAL : VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
                const VkSampler sampler =
                    storage ? VK_NULL_HANDLE
                            : (b.sampler ? b.sampler : context_.linear_clamp_sampler());
                w.descriptorType = storage ? VK_DESCRIPTOR_TYPE_STORAGE_IMAGE
                                           : VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
                w.pImageInfo = &image_infos[image_slot];
                w.descriptorCount = info->count;
                for (std::uint32_t e = 0; e < info->count; ++e) {
                    Image& image = b.images.empty() ? *b.image : *b.images[e];
                    const Subresources range = b.images.empty() ? b.range : Subresources{};
                    if (storage)
                        use_image(image, cs, access, info->writes, layout, range);
                    else
                        use_image(image, cs, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, false, layout,
                                  range);
                    image_infos[image_slot++] = {
                        sampler,
                        b.images.empty() && b.ranged ? image.view(range, b.as_2d) : image.view(),
                        layout};
                }
                break;
            }
            case BindingKind::storage_buffer:
                use_buffer(*b.buffer, cs, access, info->writes);
                buffer_infos[slot] = {b.buffer->handle(), 0, VK_WHOLE_SIZE};
                w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
                w.pBufferInfo = &buffer_infos[slot];
                break;
            case BindingKind::uniform_buffer:
                use_buffer(*b.buffer, cs, VK_ACCESS_2_UNIFORM_READ_BIT, false);
                buffer_infos[slot] = {b.buffer->handle(), 0, VK_WHOLE_SIZE};
                w.descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
                w.pBufferInfo = &buffer_infos[slot];
                break;
        }
        writes[slot] = w;
        ++slot;
    }
    flush_barriers();
    vkCmdBindPipeline(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.handle());
    context_.state().cmd_push_descriptor_set(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE,
                                             pipeline.layout(), 0, static_cast<std::uint32_t>(slot),
                                             writes.data());
    if (push_bytes)
        vkCmdPushConstants(cmd_, pipeline.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes,
                           push);
    if (groups.x && groups.y && groups.z) vkCmdDispatch(cmd_, groups.x, groups.y, groups.z);
}

void Recorder::update_buffer(Buffer& buffer, const void* data, std::uint32_t bytes) {
    if (bytes > 65536 || bytes % 4 != 0 || bytes > buffer.size())
        throw Error(
            fmt::format("update of buffer '{}': {} bytes (must be a multiple of 4, at "
                        "most 65536 and the buffer's size)",
                        buffer.name(), bytes));
    use_buffer(buffer, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, true);
    flush_barriers();
    vkCmdUpdateBuffer(cmd_, buffer.handle(), 0, bytes, data);
}

void Recorder::clear_image(Image& image, glm::vec4 value) {
    use_image(image, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, true,
              VK_IMAGE_LAYOUT_GENERAL);
    flush_barriers();
    VkClearColorValue color;
    color.float32[0] = value.x;
    color.float32[1] = value.y;
    color.float32[2] = value.z;
    color.float32[3] = value.w;
    VkImageSubresourceRange range{image.aspect(), 0, image.desc().mips, 0, image.desc().layers};
    vkCmdClearColorImage(cmd_, image.handle(), VK_IMAGE_LAYOUT_GENERAL, &color, 1, &range);
}

namespace {
VkBufferImageCopy whole_image(const Image& image) {
    VkBufferImageCopy region{};
    region.imageSubresource = {image.aspect(), 0, 0, image.desc().layers};
    region.imageExtent = {image.desc().width, image.desc().height, image.desc().depth};
    return region;
}
}  // namespace

void Recorder::copy_buffer_to_image(Buffer& src, Image& dst) {
    use_buffer(src, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, false);
    use_image(dst, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, true,
              VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, {0, 1});  // copies move mip 0
    flush_barriers();
    const VkBufferImageCopy region = whole_image(dst);
    vkCmdCopyBufferToImage(cmd_, src.handle(), dst.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                           1, &region);
}

void Recorder::copy_buffer_to_image_regions(Buffer& src, Image& dst,
                                            std::span<const ImageRegion> regions) {
    if (regions.empty()) return;
    use_buffer(src, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, false);
    use_image(dst, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, true,
              VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, {0, 1});
    flush_barriers();
    std::vector<VkBufferImageCopy> copies;
    copies.reserve(regions.size());
    for (const ImageRegion& r : regions) {
        VkBufferImageCopy c{};
        c.bufferOffset = r.buffer_offset;
        c.imageSubresource = {dst.aspect(), 0, 0, 1};
        c.imageOffset = {std::int32_t(r.offset.x), std::int32_t(r.offset.y),
                         std::int32_t(r.offset.z)};
        c.imageExtent = {r.extent.x, r.extent.y, r.extent.z};
        copies.push_back(c);
    }
    vkCmdCopyBufferToImage(cmd_, src.handle(), dst.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                           std::uint32_t(copies.size()), copies.data());
}

void Recorder::copy_image_to_buffer(Image& src, Buffer& dst) {
    use_image(src, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, false,
              VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, {0, 1});
    use_buffer(dst, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, true);
    flush_barriers();
    const VkBufferImageCopy region = whole_image(src);
    vkCmdCopyImageToBuffer(cmd_, src.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst.handle(),
                           1, &region);
}

void Recorder::copy_buffer(Buffer& src, Buffer& dst, std::uint64_t bytes, std::uint64_t src_offset,
                           std::uint64_t dst_offset) {
    use_buffer(src, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, false);
    use_buffer(dst, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, true);
    flush_barriers();
    VkBufferCopy region{src_offset, dst_offset, bytes};
    vkCmdCopyBuffer(cmd_, src.handle(), dst.handle(), 1, &region);
}

void Recorder::make_host_visible(Buffer& buffer) {
    use_buffer(buffer, VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT, false);
    flush_barriers();
}

void Recorder::release_to_host(Image& image, VkImageLayout layout, VkPipelineStageFlags2 stages,
                               VkAccessFlags2 access) {
    use_image(image, stages, access, (access & k_write_bits) != 0, layout);
    flush_barriers();
    // From here on the host owns the image's synchronisation; assume it wrote it.
    image.assume_layout(layout, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT);
}

void Recorder::begin_pass(std::string_view name) {
    if (open_pass_ != UINT32_MAX)
        throw Error(fmt::format("pass '{}' begun inside another pass", name));
    open_pass_ = timer_ ? timer_->begin(cmd_, name) : 0;
}

void Recorder::end_pass() {
    if (timer_ && open_pass_ != UINT32_MAX) timer_->end(cmd_, open_pass_);
    open_pass_ = UINT32_MAX;
}

}  // namespace brume::gpu
