#include <cstring>
#include <utility>

#include <fmt/format.h>

#include "brume/error.h"
#include "brume/gpu.h"
#include "brume/gpu_resources.h"
#include "gpu/context_state.h"
#include "gpu/recorder.h"

namespace brume::gpu {

namespace {

std::uint32_t format_bytes(VkFormat format) {
    switch (format) {
        case VK_FORMAT_R8_UNORM:
        case VK_FORMAT_R8_UINT:
            return 1;
        case VK_FORMAT_R16_SFLOAT:
        case VK_FORMAT_R16_UNORM:
        case VK_FORMAT_R16_UINT:
        case VK_FORMAT_R8G8_UNORM:
        case VK_FORMAT_D16_UNORM:
            return 2;
        case VK_FORMAT_R32_SFLOAT:
        case VK_FORMAT_D32_SFLOAT:
        case VK_FORMAT_R32_UINT:
        case VK_FORMAT_R16G16_SFLOAT:
        case VK_FORMAT_R16G16_UNORM:
        case VK_FORMAT_R16G16_SNORM:
        case VK_FORMAT_R8G8B8A8_UNORM:
        case VK_FORMAT_R8G8B8A8_SRGB:
        case VK_FORMAT_B10G11R11_UFLOAT_PACK32:
        case VK_FORMAT_A2B10G10R10_UNORM_PACK32:
            return 4;
        case VK_FORMAT_R16G16B16A16_SFLOAT:
        case VK_FORMAT_R32G32_SFLOAT:
            return 8;
        case VK_FORMAT_R32G32B32A32_SFLOAT:
            return 16;
        default:
            return 0;
    }
}

}  // namespace

std::uint32_t Image::texel_bytes() const {
    return format_bytes(desc_.format);
}

void Image::assume_layout(VkImageLayout layout, VkPipelineStageFlags2 stages,
                          VkAccessFlags2 access) {
    for (AccessState& st : states_) {
        st = AccessState{};
        st.layout = layout;
        // The next use waits on `stages` (a layout change is a write to wait on even with
        // no access of its own).
        st.write_stages = stages;
        st.write_access = access;
    }
}

AccessState& Image::state(std::uint32_t mip, std::uint32_t layer) {
    if (mip >= desc_.mips || layer >= desc_.layers)
        throw Error(
            fmt::format("image '{}': no subresource mip {} layer {}", desc_.name, mip, layer));
    return states_[std::size_t(mip) * desc_.layers + layer];
}

Subresources Image::resolve(const Subresources& r) const {
    Subresources out = r;
    if (out.mip_count == UINT32_MAX && out.base_mip < desc_.mips)
        out.mip_count = desc_.mips - out.base_mip;
    if (out.layer_count == UINT32_MAX && out.base_layer < desc_.layers)
        out.layer_count = desc_.layers - out.base_layer;
    if (out.mip_count == 0 || out.layer_count == 0 ||
        out.base_mip + std::uint64_t(out.mip_count) > desc_.mips ||
        out.base_layer + std::uint64_t(out.layer_count) > desc_.layers)
        throw Error(fmt::format(
            "image '{}': mips {}+{} layers {}+{} outside its {} mips and {} layers", desc_.name,
            r.base_mip, r.mip_count, r.base_layer, r.layer_count, desc_.mips, desc_.layers));
    return out;
}

VkImageView Image::view(const Subresources& range, bool as_2d) {
    const Subresources r = resolve(range);
    if (r.base_mip == 0 && r.mip_count == desc_.mips && r.base_layer == 0 &&
        r.layer_count == desc_.layers && !as_2d)
        return view_;
    for (const View& v : views_)
        if (v.as_2d == as_2d && v.range.base_mip == r.base_mip &&
            v.range.mip_count == r.mip_count && v.range.base_layer == r.base_layer &&
            v.range.layer_count == r.layer_count)
            return v.view;
    if (as_2d && r.layer_count != 1)
        throw Error(fmt::format("image '{}': a 2D view covers one layer, {} asked", desc_.name,
                                r.layer_count));
    VkImageViewCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    info.image = image_;
    info.viewType = desc_.kind == ImageKind::image3d                   ? VK_IMAGE_VIEW_TYPE_3D
                    : desc_.kind == ImageKind::image2d_array && !as_2d ? VK_IMAGE_VIEW_TYPE_2D_ARRAY
                                                                       : VK_IMAGE_VIEW_TYPE_2D;
    info.format = desc_.format;
    info.subresourceRange = {aspect(), r.base_mip, r.mip_count, r.base_layer, r.layer_count};
    View v{r, as_2d, VK_NULL_HANDLE};
    check_vk(vkCreateImageView(context_->device(), &info, nullptr, &v.view),
             fmt::format("vkCreateImageView '{}' (a sub-range)", desc_.name).c_str());
    views_.push_back(v);
    return v.view;
}

VkImageAspectFlags Image::aspect() const {
    switch (desc_.format) {
        case VK_FORMAT_D32_SFLOAT:
        case VK_FORMAT_D16_UNORM:
            return VK_IMAGE_ASPECT_DEPTH_BIT;
        default:
            return VK_IMAGE_ASPECT_COLOR_BIT;
    }
}

Image Image::create(Context& context, const ImageDesc& desc) {
    ContextState& s = context.state();
    if (desc.width == 0 || desc.height == 0 || desc.depth == 0 || desc.layers == 0)
        throw Error(fmt::format("image '{}': zero extent {}x{}x{}x{}", desc.name, desc.width,
                                desc.height, desc.depth, desc.layers));
    const std::uint32_t max_dim = desc.kind == ImageKind::image3d ? s.info.max_image_dimension_3d
                                                                  : s.info.max_image_dimension_2d;
    if (desc.width > max_dim || desc.height > max_dim || desc.depth > max_dim)
        throw Error(fmt::format("image '{}': {}x{}x{} exceeds the device limit of {}", desc.name,
                                desc.width, desc.height, desc.depth, max_dim));
    Image img;
    img.context_ = &context;
    img.desc_ = desc;
    img.owned_ = true;

    VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.imageType = desc.kind == ImageKind::image3d ? VK_IMAGE_TYPE_3D : VK_IMAGE_TYPE_2D;
    info.format = desc.format;
    info.extent = {desc.width, desc.height, desc.kind == ImageKind::image3d ? desc.depth : 1u};
    std::uint32_t max_mips = 1;
    for (std::uint32_t m =
             std::max({desc.width, desc.height, desc.kind == ImageKind::image3d ? desc.depth : 1u});
         m > 1; m /= 2)
        ++max_mips;
    if (desc.mips == 0 || desc.mips > max_mips)
        throw Error(fmt::format("image '{}': {} mip levels, 1 to {} for {}x{}x{}", desc.name,
                                desc.mips, max_mips, desc.width, desc.height, desc.depth));
    info.mipLevels = desc.mips;
    info.arrayLayers = desc.kind == ImageKind::image2d_array ? desc.layers : 1u;
    info.samples = VK_SAMPLE_COUNT_1_BIT;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = desc.usage;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    check_vk(vkCreateImage(s.device, &info, nullptr, &img.image_),
             fmt::format("vkCreateImage '{}'", desc.name).c_str());
    img.desc_.layers = info.arrayLayers;
    img.desc_.depth = info.extent.depth;

    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(s.device, img.image_, &req);
    VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    alloc.allocationSize = req.size;
    alloc.memoryTypeIndex = s.memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    check_vk(
        vkAllocateMemory(s.device, &alloc, nullptr, &img.memory_),
        fmt::format("vkAllocateMemory for image '{}' ({} bytes)", desc.name, req.size).c_str());
    vkBindImageMemory(s.device, img.image_, img.memory_, 0);
    img.bytes_ = req.size;

    VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view.image = img.image_;
    view.viewType = desc.kind == ImageKind::image3d         ? VK_IMAGE_VIEW_TYPE_3D
                    : desc.kind == ImageKind::image2d_array ? VK_IMAGE_VIEW_TYPE_2D_ARRAY
                                                            : VK_IMAGE_VIEW_TYPE_2D;
    view.format = desc.format;
    view.subresourceRange = {img.aspect(), 0, desc.mips, 0, info.arrayLayers};
    check_vk(vkCreateImageView(s.device, &view, nullptr, &img.view_), "vkCreateImageView");
    img.states_.assign(std::size_t(desc.mips) * info.arrayLayers, AccessState{});
    s.track(reinterpret_cast<std::uint64_t>(img.image_), {desc.name, "image", img.bytes_});
    return img;
}

Image Image::adopt(Context& context, VkImage image, VkImageView view, const ImageDesc& desc,
                   VkImageLayout current_layout) {
    if (image == VK_NULL_HANDLE || view == VK_NULL_HANDLE)
        throw Error(fmt::format("Image::adopt '{}': image and view must be valid", desc.name));
    Image img;
    img.context_ = &context;
    img.image_ = image;
    img.view_ = view;
    img.desc_ = desc;
    img.owned_ = false;
    if (desc.mips == 0 || desc.layers == 0)
        throw Error(
            fmt::format("Image::adopt '{}': mips and layers must be at least 1", desc.name));
    // The host may have written it with any stage before handing it over.
    img.states_.assign(std::size_t(desc.mips) * desc.layers, AccessState{});
    img.assume_layout(current_layout, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                      VK_ACCESS_2_MEMORY_WRITE_BIT);
    return img;
}

void Image::release() {
    if (context_)
        for (const View& v : views_) vkDestroyImageView(context_->device(), v.view, nullptr);
    views_.clear();
    if (context_ && owned_) {
        ContextState& s = context_->state();
        s.untrack(reinterpret_cast<std::uint64_t>(image_));
        vkDestroyImageView(s.device, view_, nullptr);
        vkDestroyImage(s.device, image_, nullptr);
        vkFreeMemory(s.device, memory_, nullptr);
    }
    context_ = nullptr;
    image_ = VK_NULL_HANDLE;
    view_ = VK_NULL_HANDLE;
    memory_ = VK_NULL_HANDLE;
}

Image::~Image() {
    release();
}

Image::Image(Image&& o) noexcept {
    *this = std::move(o);
}

Image& Image::operator=(Image&& o) noexcept {
    if (this != &o) {
        release();
        context_ = std::exchange(o.context_, nullptr);
        image_ = std::exchange(o.image_, VK_NULL_HANDLE);
        view_ = std::exchange(o.view_, VK_NULL_HANDLE);
        memory_ = std::exchange(o.memory_, VK_NULL_HANDLE);
        owned_ = o.owned_;
        desc_ = o.desc_;
        bytes_ = o.bytes_;
        states_ = std::move(o.states_);
        views_ = std::move(o.views_);
        o.views_.clear();
    }
    return *this;
}

Buffer Buffer::create(Context& context, const std::string& name, std::uint64_t bytes,
                      VkBufferUsageFlags usage, MemoryUse use) {
    ContextState& s = context.state();
    if (bytes == 0) throw Error(fmt::format("buffer '{}': zero size", name));
    Buffer buf;
    buf.context_ = &context;
    buf.name_ = name;
    buf.size_ = bytes;
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = bytes;
    info.usage = usage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    // Where shaders read uniform blocks as storage buffers (pipeline.cpp), bound as such.
    if (s.uniform_blocks_as_storage && (usage & VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT))
        info.usage |= VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    check_vk(vkCreateBuffer(s.device, &info, nullptr, &buf.buffer_),
             fmt::format("vkCreateBuffer '{}'", name).c_str());
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(s.device, buf.buffer_, &req);
    VkMemoryPropertyFlags wanted = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
    if (use == MemoryUse::upload)
        wanted = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    if (use == MemoryUse::readback)
        wanted = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    alloc.allocationSize = req.size;
    alloc.memoryTypeIndex = s.memory_type(req.memoryTypeBits, wanted);
    check_vk(vkAllocateMemory(s.device, &alloc, nullptr, &buf.memory_),
             fmt::format("vkAllocateMemory for buffer '{}' ({} bytes)", name, req.size).c_str());
    vkBindBufferMemory(s.device, buf.buffer_, buf.memory_, 0);
    if (use != MemoryUse::device)
        check_vk(vkMapMemory(s.device, buf.memory_, 0, VK_WHOLE_SIZE, 0, &buf.mapped_),
                 "vkMapMemory");
    s.track(reinterpret_cast<std::uint64_t>(buf.buffer_), {name, "buffer", req.size});
    return buf;
}

void Buffer::release() {
    if (context_) {
        ContextState& s = context_->state();
        s.untrack(reinterpret_cast<std::uint64_t>(buffer_));
        vkDestroyBuffer(s.device, buffer_, nullptr);
        vkFreeMemory(s.device, memory_, nullptr);
    }
    context_ = nullptr;
    buffer_ = VK_NULL_HANDLE;
    memory_ = VK_NULL_HANDLE;
    mapped_ = nullptr;
}

Buffer::~Buffer() {
    release();
}

Buffer::Buffer(Buffer&& o) noexcept {
    *this = std::move(o);
}

Buffer& Buffer::operator=(Buffer&& o) noexcept {
    if (this != &o) {
        release();
        context_ = std::exchange(o.context_, nullptr);
        buffer_ = std::exchange(o.buffer_, VK_NULL_HANDLE);
        memory_ = std::exchange(o.memory_, VK_NULL_HANDLE);
        mapped_ = std::exchange(o.mapped_, nullptr);
        size_ = o.size_;
        name_ = std::move(o.name_);
        state_ = o.state_;
    }
    return *this;
}

namespace {
std::uint64_t image_bytes(const Image& image) {
    const auto& d = image.desc();
    if (image.texel_bytes() == 0)
        throw Error(fmt::format("image '{}': format {} has no known texel size for transfers",
                                d.name, static_cast<int>(d.format)));
    return std::uint64_t(d.width) * d.height * d.depth * d.layers * image.texel_bytes();
}
}  // namespace

void upload_image(Context& context, Image& image, std::span<const std::byte> texels) {
    const std::uint64_t bytes = image_bytes(image);
    if (texels.size() != bytes)
        throw Error(fmt::format("upload to image '{}': {} bytes given, {} expected",
                                image.desc().name, texels.size(), bytes));
    Buffer staging =
        Buffer::create(context, image.desc().name + " (staging)", bytes, 0, MemoryUse::upload);
    std::memcpy(staging.mapped(), texels.data(), bytes);
    context.state().immediate([&](VkCommandBuffer cmd) {
        Recorder rec(context, cmd);
        rec.copy_buffer_to_image(staging, image);
    });
}

std::vector<std::byte> readback_image(Context& context, Image& image) {
    const std::uint64_t bytes = image_bytes(image);
    Buffer staging =
        Buffer::create(context, image.desc().name + " (readback)", bytes, 0, MemoryUse::readback);
    context.state().immediate([&](VkCommandBuffer cmd) {
        Recorder rec(context, cmd);
        rec.copy_image_to_buffer(image, staging);
        rec.make_host_visible(staging);
    });
    std::vector<std::byte> out(bytes);
    std::memcpy(out.data(), staging.mapped(), bytes);
    return out;
}

void upload_buffer(Context& context, Buffer& buffer, std::span<const std::byte> bytes) {
    if (bytes.size() > buffer.size())
        throw Error(fmt::format("upload to buffer '{}': {} bytes do not fit in {}", buffer.name(),
                                bytes.size(), buffer.size()));
    if (buffer.mapped()) {
        std::memcpy(buffer.mapped(), bytes.data(), bytes.size());
        return;
    }
    Buffer staging =
        Buffer::create(context, buffer.name() + " (staging)", bytes.size(), 0, MemoryUse::upload);
    std::memcpy(staging.mapped(), bytes.data(), bytes.size());
    context.state().immediate([&](VkCommandBuffer cmd) {
        Recorder rec(context, cmd);
        rec.copy_buffer(staging, buffer, bytes.size());
    });
}

std::vector<std::byte> readback_buffer(Context& context, Buffer& buffer) {
    Buffer staging = Buffer::create(context, buffer.name() + " (readback)", buffer.size(), 0,
                                    MemoryUse::readback);
    context.state().immediate([&](VkCommandBuffer cmd) {
        Recorder rec(context, cmd);
        rec.copy_buffer(buffer, staging, buffer.size());
        rec.make_host_visible(staging);
    });
    std::vector<std::byte> out(buffer.size());
    std::memcpy(out.data(), staging.mapped(), buffer.size());
    return out;
}

}  // namespace brume::gpu
