// Images and buffers of Brume's Vulkan layer. Each carries the access state the recorder
// derives barriers from: the last write (stage + access) not yet made visible, the stages
// that read since, and the current layout. Host images enter through Image::adopt with the
// layout they are in, and the recorder hands them back in the layout the host asks for.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace brume::gpu {

class Context;

enum class ImageKind { image2d, image2d_array, image3d };

struct ImageDesc {
    std::string name;
    VkFormat format = VK_FORMAT_R32_SFLOAT;
    ImageKind kind = ImageKind::image2d;
    std::uint32_t width = 1, height = 1, depth = 1, layers = 1;
    VkImageUsageFlags usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                              VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    std::uint32_t mips = 1;  // mip levels (a mip chain: each pass binds the levels it uses)
};

// What the recorder knows about a resource's last use, in recording order.
struct AccessState {
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkPipelineStageFlags2 write_stages = 0;  // stages of the last write (0: none pending)
    VkAccessFlags2 write_access = 0;
    VkPipelineStageFlags2 visible_stages = 0;  // stages the last write is already visible to
    VkPipelineStageFlags2 read_stages = 0;     // reads since the last write (for write-after-read)
};

// A range of an image's mip levels and array layers; the defaults cover the whole image.
struct Subresources {
    std::uint32_t base_mip = 0, mip_count = UINT32_MAX;  // UINT32_MAX: to the last level
    std::uint32_t base_layer = 0, layer_count = UINT32_MAX;
};

// Images carry the access state per subresource (mip level x array layer), so that one
// pass may read a level (or layer) while the next writes another, with barriers scoped to
// exactly the levels and layers each use.
class Image {
public:
    Image() = default;
    static Image create(Context& context, const ImageDesc& desc);
    // Wraps a host's image (Brume will not destroy it). `view` must cover every layer.
    static Image adopt(Context& context, VkImage image, VkImageView view, const ImageDesc& desc,
                       VkImageLayout current_layout);
    ~Image();
    Image(Image&& other) noexcept;
    Image& operator=(Image&& other) noexcept;
    Image(const Image&) = delete;
    Image& operator=(const Image&) = delete;

    explicit operator bool() const { return image_ != VK_NULL_HANDLE; }
    VkImage handle() const { return image_; }
    VkImageView view() const { return view_; }
    // A view of `range` only (created once, kept with the image), of the image's kind with
    // layers (a 2D array; a single layer of one as a 2D view when `as_2d`).
    VkImageView view(const Subresources& range, bool as_2d = false);
    // `range` with UINT32_MAX counts resolved; throws brume::Error when it leaves the image.
    Subresources resolve(const Subresources& range) const;
    const ImageDesc& desc() const { return desc_; }
    std::uint64_t bytes() const { return bytes_; }
    // The access state of one subresource (the recorder's; hosts use assume_layout).
    AccessState& state(std::uint32_t mip = 0, std::uint32_t layer = 0);
    // The host used the image outside Brume since Brume last did: it is now in `layout`,
    // and `stages` / `access` wrote it or changed its layout last (access 0: it only
    // read it or made the change visible itself). Brume's next use waits on that.
    void assume_layout(VkImageLayout layout, VkPipelineStageFlags2 stages, VkAccessFlags2 access);
    VkImageAspectFlags aspect() const;
    std::uint32_t texel_bytes() const;

private:
    void release();
    Context* context_ = nullptr;
    VkImage image_ = VK_NULL_HANDLE;
    VkImageView view_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    bool owned_ = false;
    ImageDesc desc_;
    std::uint64_t bytes_ = 0;
    std::vector<AccessState> states_;  // [mip * layers + layer]
    struct View {
        Subresources range;
        bool as_2d = false;
        VkImageView view = VK_NULL_HANDLE;
    };
    std::vector<View> views_;  // sub-range views, destroyed with the image
};

enum class MemoryUse { device, upload, readback };

class Buffer {
public:
    Buffer() = default;
    static Buffer create(Context& context, const std::string& name, std::uint64_t bytes,
                         VkBufferUsageFlags usage, MemoryUse use = MemoryUse::device);
    ~Buffer();
    Buffer(Buffer&& other) noexcept;
    Buffer& operator=(Buffer&& other) noexcept;
    Buffer(const Buffer&) = delete;
    Buffer& operator=(const Buffer&) = delete;

    explicit operator bool() const { return buffer_ != VK_NULL_HANDLE; }
    VkBuffer handle() const { return buffer_; }
    std::uint64_t size() const { return size_; }
    const std::string& name() const { return name_; }
    // Host-visible buffers (upload, readback) stay mapped for their lifetime.
    void* mapped() const { return mapped_; }
    AccessState& state() { return state_; }

private:
    void release();
    Context* context_ = nullptr;
    VkBuffer buffer_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    void* mapped_ = nullptr;
    std::uint64_t size_ = 0;
    std::string name_;
    AccessState state_;
};

// Blocking transfers for set-up and tests (never per frame): each submits and waits.
void upload_image(Context& context, Image& image, std::span<const std::byte> texels);
std::vector<std::byte> readback_image(Context& context, Image& image);
void upload_buffer(Context& context, Buffer& buffer, std::span<const std::byte> bytes);
std::vector<std::byte> readback_buffer(Context& context, Buffer& buffer);

template <class T>
std::span<const std::byte> as_bytes_of(const std::vector<T>& v) {
    return std::as_bytes(std::span<const T>(v));
}

}  // namespace brume::gpu
