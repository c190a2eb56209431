// Brume's thin Vulkan layer, public part: the device context (Brume's own, or adopted
// from a host engine) and the handful of requirements a host device must meet.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace brume::gpu {

// What Brume needs from a VkDevice it did not create. Hosts enable these when they create
// their device; Context::adopt() checks them and throws brume::Error naming what is missing.
//   - Vulkan 1.3 with synchronization2 (barriers are derived and recorded as VkDependencyInfo);
//   - VK_KHR_push_descriptor (passes bind resources without descriptor pools);
//   - a queue with compute support; timestamps are optional (timings read 0 without them);
//     a gpu::GpuTimer also needs the Vulkan 1.2 feature hostQueryReset (its reset is a host
//     query reset).
std::vector<const char*> required_device_extensions();

struct ContextOptions {
    // Device choice: "" picks discrete > integrated > virtual > CPU; otherwise an index
    // into the list `brume info` prints, or a case-insensitive substring of the name.
    // When empty, the environment variable BRUME_DEVICE is consulted.
    std::string device;
    // Enable VK_LAYER_KHRONOS_validation; also on when BRUME_VALIDATION=1.
    bool validation = false;
};

// A host's already-created Vulkan objects. Brume never destroys them.
struct HostDevice {
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    std::uint32_t queue_family = 0;
    VkQueue queue = VK_NULL_HANDLE;
};

struct DeviceInfo {
    std::uint32_t index = 0;
    std::string name;
    std::string type;  // "discrete", "integrated", "virtual", "cpu", "other"
    std::string driver;
    std::uint32_t api_version = 0;
    bool suitable = false;  // Vulkan 1.3, compute queue, push descriptors, sync2
    std::string unsuitable_reason;
    bool bc_compression = false;
    bool timestamps = false;
    float timestamp_period_ns = 0.0f;
    std::uint32_t max_image_dimension_2d = 0;
    std::uint32_t max_image_dimension_3d = 0;
    std::uint32_t max_compute_workgroup_invocations = 0;
    std::uint32_t max_push_constants_size = 0;
    std::uint32_t subgroup_size = 0;
    std::uint64_t device_local_bytes = 0;
};

// Lists every physical device the loader reports, with why each is (un)suitable.
std::vector<DeviceInfo> enumerate_devices();

// One GPU resource as the memory report lists it.
struct ResourceRecord {
    std::string name;
    std::string kind;  // "image" or "buffer"
    std::uint64_t bytes = 0;
};

class Pipeline;
struct ContextState;

// The device Brume records on. Created by Brume (create) or adopted from a host (adopt);
// in both cases Brume creates only its own objects (pipelines, samplers, its images) and
// destroys only those. Thread-compatible: one thread records at a time.
class Context {
public:
    static std::unique_ptr<Context> create(const ContextOptions& options = {});
    static std::unique_ptr<Context> adopt(const HostDevice& host);
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    VkInstance instance() const;
    VkPhysicalDevice physical_device() const;
    VkDevice device() const;
    VkQueue queue() const;
    std::uint32_t queue_family() const;
    const DeviceInfo& info() const;
    bool owns_device() const;

    // Validation messages (warnings and errors) seen since the last call; only for a
    // context Brume created with validation on.
    std::vector<std::string> take_validation_messages();
    bool validation_enabled() const;

    // Every live resource Brume allocated, with its size.
    std::vector<ResourceRecord> memory_report() const;

    // Compute pipeline for an embedded shader ("host/gbuffer"), created once and cached.
    Pipeline& pipeline(const std::string& shader_name);
    // Creates every embedded pipeline whose name starts with prefix, so that the driver's
    // compile happens before anything is timed.
    void warm_pipelines(const std::string& prefix = "");

    VkSampler linear_clamp_sampler() const;
    VkSampler nearest_clamp_sampler() const;

    ContextState& state() { return *state_; }

private:
    Context();
    std::unique_ptr<ContextState> state_;
};

}  // namespace brume::gpu
