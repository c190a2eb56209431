#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <utility>

#include <fmt/format.h>

#include "brume/error.h"
#include "brume/gpu.h"
#include "gpu/context_state.h"
#include "gpu/pipeline.h"

namespace brume::gpu {

void check_vk(VkResult result, const char* what) {
    if (result != VK_SUCCESS)
        throw Error(fmt::format("Vulkan: {} failed (VkResult {})", what, static_cast<int>(result)));
}

std::vector<const char*> required_device_extensions() {
    return {VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};
}

namespace {

constexpr const char* k_validation_layer = "VK_LAYER_KHRONOS_validation";

bool env_flag(const char* name) {
    const char* v = std::getenv(name);
    return v != nullptr && std::strcmp(v, "0") != 0 && *v != 0;
}

std::string type_name(VkPhysicalDeviceType type) {
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
            return "discrete";
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
            return "integrated";
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
            return "virtual";
        case VK_PHYSICAL_DEVICE_TYPE_CPU:
            return "cpu";
        default:
            return "other";
    }
}

int type_rank(const std::string& type) {
    if (type == "discrete") return 0;
    if (type == "integrated") return 1;
    if (type == "virtual") return 2;
    if (type == "cpu") return 3;
    return 4;
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

// Installed ICD manifests, for the "no device" message.
std::string installed_drivers() {
    std::vector<std::string> found;
    for (const char* dir : {"/usr/share/vulkan/icd.d", "/etc/vulkan/icd.d"}) {
        std::error_code ec;
        for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
            found.push_back(entry.path().filename().string());
    }
    if (found.empty()) return "no Vulkan drivers (ICD manifests) are installed";
    std::string s = "installed Vulkan driver manifests:";
    for (const auto& f : found) s += " " + f;
    return s;
}

constexpr const char* k_install_hint =
    "to run without a GPU install lavapipe, Mesa's CPU Vulkan driver: "
    "apt-get install mesa-vulkan-drivers";

std::uint32_t compute_queue_family(VkPhysicalDevice device) {
    std::uint32_t count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(device, &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vkGetPhysicalDeviceQueueFamilyProperties(device, &count, families.data());
    // Prefer a queue family with compute and graphics (the one hosts record on), then any
    // compute family; timestamps are needed for timings.
    std::uint32_t best = UINT32_MAX;
    for (std::uint32_t i = 0; i < count; ++i) {
        if (!(families[i].queueFlags & VK_QUEUE_COMPUTE_BIT)) continue;
        if (best == UINT32_MAX || (families[i].queueFlags & VK_QUEUE_GRAPHICS_BIT)) best = i;
    }
    return best;
}

DeviceInfo describe(VkPhysicalDevice device, std::uint32_t index) {
    VkPhysicalDeviceSubgroupProperties subgroup{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props.pNext = &subgroup;
    vkGetPhysicalDeviceProperties2(device, &props);
    VkPhysicalDeviceVulkan12Properties p12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_PROPERTIES};
    VkPhysicalDeviceProperties2 props12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props12.pNext = &p12;
    if (props.properties.apiVersion >= VK_API_VERSION_1_2)
        vkGetPhysicalDeviceProperties2(device, &props12);

    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    if (props.properties.apiVersion >= VK_API_VERSION_1_3) features.pNext = &f13;
    vkGetPhysicalDeviceFeatures2(device, &features);

    std::uint32_t ext_count = 0;
    vkEnumerateDeviceExtensionProperties(device, nullptr, &ext_count, nullptr);
    std::vector<VkExtensionProperties> exts(ext_count);
    vkEnumerateDeviceExtensionProperties(device, nullptr, &ext_count, exts.data());

    VkPhysicalDeviceMemoryProperties mem{};
    vkGetPhysicalDeviceMemoryProperties(device, &mem);

    DeviceInfo info;
    info.index = index;
    info.name = props.properties.deviceName;
    info.type = type_name(props.properties.deviceType);
    info.driver = p12.driverInfo[0] ? fmt::format("{} {}", p12.driverName, p12.driverInfo)
                                    : std::string(p12.driverName);
    info.api_version = props.properties.apiVersion;
    info.bc_compression = features.features.textureCompressionBC == VK_TRUE;
    info.timestamp_period_ns = props.properties.limits.timestampPeriod;
    info.max_image_dimension_2d = props.properties.limits.maxImageDimension2D;
    info.max_image_dimension_3d = props.properties.limits.maxImageDimension3D;
    info.max_compute_workgroup_invocations = props.properties.limits.maxComputeWorkGroupInvocations;
    info.max_push_constants_size = props.properties.limits.maxPushConstantsSize;
    info.subgroup_size = subgroup.subgroupSize;
    for (std::uint32_t i = 0; i < mem.memoryHeapCount; ++i)
        if (mem.memoryHeaps[i].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)
            info.device_local_bytes += mem.memoryHeaps[i].size;

    const std::uint32_t family = compute_queue_family(device);
    if (family != UINT32_MAX) {
        std::uint32_t count = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(device, &count, nullptr);
        std::vector<VkQueueFamilyProperties> families(count);
        vkGetPhysicalDeviceQueueFamilyProperties(device, &count, families.data());
        info.timestamps = families[family].timestampValidBits > 0;
    }

    auto has_ext = [&](const char* name) {
        return std::any_of(exts.begin(), exts.end(), [&](const VkExtensionProperties& e) {
            return std::strcmp(e.extensionName, name) == 0;
        });
    };
    if (info.api_version < VK_API_VERSION_1_3) {
        info.unsuitable_reason = "needs Vulkan 1.3";
    } else if (family == UINT32_MAX) {
        info.unsuitable_reason = "has no compute queue";
    } else if (!f13.synchronization2) {
        info.unsuitable_reason = "lacks synchronization2";
    } else {
        for (const char* ext : required_device_extensions())
            if (!has_ext(ext)) info.unsuitable_reason = fmt::format("lacks {}", ext);
    }
    info.suitable = info.unsuitable_reason.empty();
    return info;
}

VkInstance create_instance(bool validation, VkDebugUtilsMessengerCreateInfoEXT* messenger_info) {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "brume";
    app.pEngineName = "brume";
    app.apiVersion = VK_API_VERSION_1_3;

    std::vector<const char*> layers, extensions;
    // Synchronization validation catches read/write hazards between passes, which is what
    // derived barriers can get wrong; it is chained on the instance (not the messenger).
    VkValidationFeatureEnableEXT enables[] = {
        VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;

    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pApplicationInfo = &app;
    if (validation) {
        std::uint32_t count = 0;
        vkEnumerateInstanceLayerProperties(&count, nullptr);
        std::vector<VkLayerProperties> available(count);
        vkEnumerateInstanceLayerProperties(&count, available.data());
        const bool found = std::any_of(available.begin(), available.end(), [](auto& l) {
            return std::strcmp(l.layerName, k_validation_layer) == 0;
        });
        if (!found)
            throw Error(
                "Vulkan validation was requested (BRUME_VALIDATION=1 or --validation) but "
                "VK_LAYER_KHRONOS_validation is not installed: apt-get install "
                "vulkan-validationlayers");
        layers.push_back(k_validation_layer);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        messenger_info->pNext = &features;
        info.pNext = messenger_info;  // also reports messages from vkCreateInstance itself
    }
    info.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
    info.ppEnabledLayerNames = layers.data();
    info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();

    VkInstance instance = VK_NULL_HANDLE;
    VkResult result = vkCreateInstance(&info, nullptr, &instance);
    if (result == VK_ERROR_INCOMPATIBLE_DRIVER)
        throw Error(fmt::format("no Vulkan 1.3 driver could be loaded ({}); {}",
                                installed_drivers(), k_install_hint));
    check_vk(result, "vkCreateInstance");
    return instance;
}

VKAPI_ATTR VkBool32 VKAPI_CALL on_validation_message(
    VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
    const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    auto* state = static_cast<ContextState*>(user);
    const char* level =
        (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) ? "error" : "warning";
    std::lock_guard lock(state->message_mutex);
    state->messages.push_back(fmt::format("validation {}: {}", level, data->pMessage));
    return VK_FALSE;
}

std::vector<VkPhysicalDevice> physical_devices(VkInstance instance) {
    std::uint32_t count = 0;
    vkEnumeratePhysicalDevices(instance, &count, nullptr);
    std::vector<VkPhysicalDevice> devices(count);
    vkEnumeratePhysicalDevices(instance, &count, devices.data());
    return devices;
}

std::string device_list(const std::vector<DeviceInfo>& infos) {
    std::string s;
    for (const auto& d : infos)
        s += fmt::format("\n  [{}] {} ({}){}", d.index, d.name, d.type,
                         d.suitable ? "" : ", unsuitable: " + d.unsuitable_reason);
    return s;
}

std::uint32_t choose_device(const std::vector<DeviceInfo>& infos, std::string selector) {
    if (infos.empty())
        throw Error(
            fmt::format("no Vulkan device found ({}); {}", installed_drivers(), k_install_hint));
    if (!selector.empty()) {
        const bool numeric = std::all_of(selector.begin(), selector.end(),
                                         [](unsigned char c) { return std::isdigit(c); });
        for (const auto& d : infos) {
            const bool match = numeric ? std::to_string(d.index) == selector
                                       : lower(d.name).find(lower(selector)) != std::string::npos;
            if (!match) continue;
            if (!d.suitable)
                throw Error(
                    fmt::format("device '{}' was asked for but {}", d.name, d.unsuitable_reason));
            return d.index;
        }
        throw Error(fmt::format("no Vulkan device matches '{}'; devices found:{}", selector,
                                device_list(infos)));
    }
    const DeviceInfo* best = nullptr;
    for (const auto& d : infos)
        if (d.suitable && (!best || type_rank(d.type) < type_rank(best->type))) best = &d;
    if (!best)
        throw Error(fmt::format("no suitable Vulkan device; devices found:{}\n{}",
                                device_list(infos), k_install_hint));
    return best->index;
}

void finish_setup(ContextState& s) {
    s.info = describe(s.physical_device, s.info.index);
    VkPhysicalDeviceVulkan12Properties p12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_PROPERTIES};
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props.pNext = &p12;
    vkGetPhysicalDeviceProperties2(s.physical_device, &props);
    s.uniform_blocks_as_storage = p12.driverID == VK_DRIVER_ID_MESA_LLVMPIPE;
    vkGetPhysicalDeviceMemoryProperties(s.physical_device, &s.memory_properties);
    s.cmd_push_descriptor_set = reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(
        vkGetDeviceProcAddr(s.device, "vkCmdPushDescriptorSetKHR"));
    if (!s.cmd_push_descriptor_set)
        throw Error(
            "the Vulkan device was created without VK_KHR_push_descriptor, which Brume "
            "needs (see brume::gpu::required_device_extensions())");

    VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pool.queueFamilyIndex = s.queue_family;
    check_vk(vkCreateCommandPool(s.device, &pool, nullptr, &s.immediate_pool),
             "vkCreateCommandPool");
    VkFenceCreateInfo fence{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    check_vk(vkCreateFence(s.device, &fence, nullptr, &s.immediate_fence), "vkCreateFence");

    VkSamplerCreateInfo sampler{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    sampler.magFilter = sampler.minFilter = VK_FILTER_LINEAR;
    sampler.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    sampler.addressModeU = sampler.addressModeV = sampler.addressModeW =
        VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    sampler.maxLod = 0.0f;
    check_vk(vkCreateSampler(s.device, &sampler, nullptr, &s.linear_clamp), "vkCreateSampler");
    sampler.magFilter = sampler.minFilter = VK_FILTER_NEAREST;
    check_vk(vkCreateSampler(s.device, &sampler, nullptr, &s.nearest_clamp), "vkCreateSampler");
}

}  // namespace

std::vector<DeviceInfo> enumerate_devices() {
    VkDebugUtilsMessengerCreateInfoEXT unused{};
    VkInstance instance = create_instance(false, &unused);
    std::vector<DeviceInfo> infos;
    std::uint32_t index = 0;
    for (VkPhysicalDevice d : physical_devices(instance)) infos.push_back(describe(d, index++));
    vkDestroyInstance(instance, nullptr);
    return infos;
}

std::uint32_t ContextState::memory_type(std::uint32_t type_bits,
                                        VkMemoryPropertyFlags wanted) const {
    for (std::uint32_t i = 0; i < memory_properties.memoryTypeCount; ++i)
        if ((type_bits & (1u << i)) &&
            (memory_properties.memoryTypes[i].propertyFlags & wanted) == wanted)
            return i;
    throw Error(fmt::format("no Vulkan memory type with properties {:#x}", wanted));
}

void ContextState::immediate(const std::function<void(VkCommandBuffer)>& record) {
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = immediate_pool;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    check_vk(vkAllocateCommandBuffers(device, &alloc, &cmd), "vkAllocateCommandBuffers");
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vkBeginCommandBuffer(cmd, &begin);
    record(cmd);
    check_vk(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    check_vk(vkQueueSubmit(queue, 1, &submit, immediate_fence), "vkQueueSubmit");
    check_vk(vkWaitForFences(device, 1, &immediate_fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
    vkResetFences(device, 1, &immediate_fence);
    vkFreeCommandBuffers(device, immediate_pool, 1, &cmd);
}

void ContextState::track(std::uint64_t handle, ResourceRecord record) {
    std::lock_guard lock(resource_mutex);
    resources[handle] = std::move(record);
}

void ContextState::untrack(std::uint64_t handle) {
    std::lock_guard lock(resource_mutex);
    resources.erase(handle);
}

Context::Context() : state_(std::make_unique<ContextState>()) {}

std::unique_ptr<Context> Context::create(const ContextOptions& options) {
    std::unique_ptr<Context> ctx(new Context());
    ContextState& s = *ctx->state_;
    s.validation = options.validation || env_flag("BRUME_VALIDATION");

    VkDebugUtilsMessengerCreateInfoEXT messenger{
        VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    messenger.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                                VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messenger.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                            VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                            VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    messenger.pfnUserCallback = on_validation_message;
    messenger.pUserData = &s;

    s.instance = create_instance(s.validation, &messenger);
    s.owns_instance = true;
    if (s.validation) {
        messenger.pNext = nullptr;
        auto create_messenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(s.instance, "vkCreateDebugUtilsMessengerEXT"));
        check_vk(create_messenger(s.instance, &messenger, nullptr, &s.messenger),
                 "vkCreateDebugUtilsMessengerEXT");
    }

    const auto devices = physical_devices(s.instance);
    std::vector<DeviceInfo> infos;
    for (std::uint32_t i = 0; i < devices.size(); ++i) infos.push_back(describe(devices[i], i));
    std::string selector = options.device;
    if (selector.empty() && std::getenv("BRUME_DEVICE")) selector = std::getenv("BRUME_DEVICE");
    const std::uint32_t chosen = choose_device(infos, selector);
    s.physical_device = devices[chosen];
    s.info.index = chosen;
    s.queue_family = compute_queue_family(s.physical_device);

    // Features Brume uses where the device has them: BC textures (fog model tiles),
    // extended storage formats (rg16f, r11g11b10f froxels), host query reset (timers).
    VkPhysicalDeviceFeatures2 supported{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    vkGetPhysicalDeviceFeatures2(s.physical_device, &supported);
    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    f13.synchronization2 = VK_TRUE;
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    f12.pNext = &f13;
    f12.hostQueryReset = VK_TRUE;
    VkPhysicalDeviceFeatures2 enabled{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    enabled.pNext = &f12;
    enabled.features.textureCompressionBC = supported.features.textureCompressionBC;
    enabled.features.shaderStorageImageExtendedFormats =
        supported.features.shaderStorageImageExtendedFormats;

    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queue{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue.queueFamilyIndex = s.queue_family;
    queue.queueCount = 1;
    queue.pQueuePriorities = &priority;
    const auto extensions = required_device_extensions();
    VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    info.pNext = &enabled;
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &queue;
    info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    check_vk(vkCreateDevice(s.physical_device, &info, nullptr, &s.device), "vkCreateDevice");
    s.owns_device = true;
    vkGetDeviceQueue(s.device, s.queue_family, 0, &s.queue);
    finish_setup(s);
    return ctx;
}

std::unique_ptr<Context> Context::adopt(const HostDevice& host) {
    if (!host.instance || !host.physical_device || !host.device || !host.queue)
        throw Error(
            "Context::adopt: the host's instance, physical device, device and queue "
            "must all be set");
    std::unique_ptr<Context> ctx(new Context());
    ContextState& s = *ctx->state_;
    s.instance = host.instance;
    s.physical_device = host.physical_device;
    s.device = host.device;
    s.queue = host.queue;
    s.queue_family = host.queue_family;
    std::uint32_t index = 0;
    for (VkPhysicalDevice d : physical_devices(host.instance)) {
        if (d == host.physical_device) s.info.index = index;
        ++index;
    }
    const DeviceInfo info = describe(host.physical_device, s.info.index);
    if (!info.suitable)
        throw Error(fmt::format("Context::adopt: the host's device '{}' {}", info.name,
                                info.unsuitable_reason));
    finish_setup(s);
    return ctx;
}

Context::~Context() {
    ContextState& s = *state_;
    if (s.device) vkDeviceWaitIdle(s.device);
    s.pipelines.clear();
    if (s.linear_clamp) vkDestroySampler(s.device, s.linear_clamp, nullptr);
    if (s.nearest_clamp) vkDestroySampler(s.device, s.nearest_clamp, nullptr);
    if (s.immediate_fence) vkDestroyFence(s.device, s.immediate_fence, nullptr);
    if (s.immediate_pool) vkDestroyCommandPool(s.device, s.immediate_pool, nullptr);
    if (s.owns_device) vkDestroyDevice(s.device, nullptr);
    if (s.messenger) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(s.instance, "vkDestroyDebugUtilsMessengerEXT"));
        destroy(s.instance, s.messenger, nullptr);
    }
    if (s.owns_instance) vkDestroyInstance(s.instance, nullptr);
}

VkInstance Context::instance() const {
    return state_->instance;
}
VkPhysicalDevice Context::physical_device() const {
    return state_->physical_device;
}
VkDevice Context::device() const {
    return state_->device;
}
VkQueue Context::queue() const {
    return state_->queue;
}
std::uint32_t Context::queue_family() const {
    return state_->queue_family;
}
const DeviceInfo& Context::info() const {
    return state_->info;
}
bool Context::owns_device() const {
    return state_->owns_device;
}
bool Context::validation_enabled() const {
    return state_->validation;
}
VkSampler Context::linear_clamp_sampler() const {
    return state_->linear_clamp;
}
VkSampler Context::nearest_clamp_sampler() const {
    return state_->nearest_clamp;
}

std::vector<std::string> Context::take_validation_messages() {
    std::lock_guard lock(state_->message_mutex);
    return std::exchange(state_->messages, {});
}

std::vector<ResourceRecord> Context::memory_report() const {
    std::lock_guard lock(state_->resource_mutex);
    std::vector<ResourceRecord> out;
    for (const auto& [handle, record] : state_->resources) out.push_back(record);
    std::sort(out.begin(), out.end(),
              [](const auto& a, const auto& b) { return a.bytes > b.bytes; });
    return out;
}

Pipeline& Context::pipeline(const std::string& shader_name) {
    auto it = state_->pipelines.find(shader_name);
    if (it != state_->pipelines.end()) return *it->second;
    auto pipeline = std::make_unique<Pipeline>(*state_, shader_name);
    Pipeline& ref = *pipeline;
    state_->pipelines.emplace(shader_name, std::move(pipeline));
    return ref;
}

void Context::warm_pipelines(const std::string& prefix) {
    for (const auto& name : embedded_shader_names())
        if (name.rfind(prefix, 0) == 0 && name.rfind("tests/", 0) != 0) pipeline(name);
}

}  // namespace brume::gpu
