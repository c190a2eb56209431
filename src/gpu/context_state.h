// Internal state of a gpu::Context: the Vulkan objects, the resource registry that the
// memory report reads, the pipeline cache and the validation message sink.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "brume/gpu.h"

namespace brume::gpu {

struct ContextState {
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    std::uint32_t queue_family = 0;
    bool owns_instance = false;
    bool owns_device = false;
    bool validation = false;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    DeviceInfo info;
    VkPhysicalDeviceMemoryProperties memory_properties{};
    PFN_vkCmdPushDescriptorSetKHR cmd_push_descriptor_set = nullptr;
    // lavapipe: uniform blocks are declared as read-only storage buffers (pipeline.cpp says why).
    bool uniform_blocks_as_storage = false;

    VkCommandPool immediate_pool = VK_NULL_HANDLE;
    VkFence immediate_fence = VK_NULL_HANDLE;
    VkSampler linear_clamp = VK_NULL_HANDLE;
    VkSampler nearest_clamp = VK_NULL_HANDLE;

    std::mutex message_mutex;
    std::vector<std::string> messages;

    std::map<std::string, std::unique_ptr<Pipeline>> pipelines;
    mutable std::mutex resource_mutex;
    std::map<std::uint64_t, ResourceRecord> resources;  // keyed by Vulkan handle

    std::uint32_t memory_type(std::uint32_t type_bits, VkMemoryPropertyFlags wanted) const;
    // Records with `record`, submits, waits. For set-up and tests only.
    void immediate(const std::function<void(VkCommandBuffer)>& record);
    void track(std::uint64_t handle, ResourceRecord record);
    void untrack(std::uint64_t handle);
};

// Throws brume::Error with the call and the VkResult when a Vulkan call fails.
void check_vk(VkResult result, const char* what);

}  // namespace brume::gpu
