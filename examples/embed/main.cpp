// Embedding Brume in an engine, as an engine does it. This program is the engine: it owns
// the VkInstance and VkDevice (created with what brume::gpu::required_device_extensions()
// asks for), its images, its command buffers and its frame. Each frame it
//   1. rasterises its meshes (a heightfield ground and a few boxes, raster.h) into its own
//      directional-light shadow cascades (a D32 2D array, one forward-Z orthographic light
//      projection per split of its camera frustum),
//   2. rasterises them again from its camera into its D32 forward-Z depth buffer and an
//      RGBA16F HDR colour target it shades itself (Lambert sun + constant ambient),
//   3. hands depth, colour and cascades to Brume's one public context,
//      brume::VolumetricsContext (include/brume/volumetrics.h), which records height fog, a
//      fog volume, the sky and aerial perspective into the engine's command buffer,
//   4. submits.
// Brume sees the engine only through gpu::Context::adopt, gpu::Image::adopt and the plain
// data of brume/scene.h: nothing of the demo host (brume/host_scene.h) is used.
//
// As a test (ctest embed.engine_stand_in_gets_fog_and_sky) it then checks the pictures
// against the same frame without Brume and against closed forms (see check_showcase and
// check_closed_form), and fails on any validation message or brume::Error. With --dump it
// also writes one frame of its world (world.h) for tests/embed/embed_vs_host_test.cpp, which
// renders the same world through the demo host and compares what Brume added.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <span>
#include <vector>

#include <vulkan/vulkan.h>
#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/glm.hpp>

#include "brume/error.h"
#include "brume/gpu.h"
#include "brume/gpu_resources.h"
#include "brume/scene.h"
#include "brume/volumetrics.h"
#include "raster.h"

namespace {

// SPIR-V of shaders/mesh.vert and mesh.frag, compiled by glslc at build time (CMakeLists.txt).
const std::uint32_t k_mesh_vert[] =
#include "mesh.vert.inc"
    ;
const std::uint32_t k_mesh_frag[] =
#include "mesh.frag.inc"
    ;

// Small enough for lavapipe (Mesa's CPU driver) to run the test in seconds.
using engine::k_far_m;
using engine::k_fov_y;
using engine::k_height;
using engine::k_near_m;
using engine::k_width;
constexpr std::uint32_t k_cascade_count = 4, k_cascade_size = 512;
constexpr float k_shadow_distance_m = 150.0f;   // where the last cascade ends
constexpr std::uint32_t k_showcase_frames = 4;  // a moving camera; then one closed-form frame
constexpr VkFormat k_depth_format = VK_FORMAT_D32_SFLOAT;
constexpr VkFormat k_color_format = VK_FORMAT_R16G16B16A16_SFLOAT;

using engine::check_vk;

// --- Validation: every message is a failure -------------------------------------------

int g_validation_messages = 0;

VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                          VkDebugUtilsMessageTypeFlagsEXT,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
    std::fprintf(stderr, "validation: %s\n", data->pMessage);
    ++g_validation_messages;
    return VK_FALSE;
}

// --- The engine's Vulkan resources (nothing here is Brume's) --------------------------

std::uint32_t find_memory(VkPhysicalDevice gpu, std::uint32_t bits, VkMemoryPropertyFlags flags) {
    VkPhysicalDeviceMemoryProperties props;
    vkGetPhysicalDeviceMemoryProperties(gpu, &props);
    for (std::uint32_t i = 0; i < props.memoryTypeCount; ++i)
        if ((bits & (1u << i)) && (props.memoryTypes[i].propertyFlags & flags) == flags) return i;
    std::fprintf(stderr, "embed: no memory type with flags %#x\n", flags);
    std::exit(1);
}

struct EngineImage {
    VkImage image = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;  // every layer: what Brume reads
    std::vector<VkImageView>
        layer_views;  // one 2D view per layer: what the shadow pass renders into
};

EngineImage create_image(VkPhysicalDevice gpu, VkDevice device, VkFormat format, std::uint32_t w,
                         std::uint32_t h, std::uint32_t layers, VkImageViewType view_type,
                         VkImageUsageFlags usage) {
    EngineImage img;
    VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.imageType = VK_IMAGE_TYPE_2D;
    info.format = format;
    info.extent = {w, h, 1};
    info.mipLevels = 1;
    info.arrayLayers = layers;
    info.samples = VK_SAMPLE_COUNT_1_BIT;
    info.usage = usage;
    check_vk(vkCreateImage(device, &info, nullptr, &img.image), "vkCreateImage");
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(device, img.image, &req);
    VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    alloc.allocationSize = req.size;
    alloc.memoryTypeIndex =
        find_memory(gpu, req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    check_vk(vkAllocateMemory(device, &alloc, nullptr, &img.memory), "vkAllocateMemory");
    check_vk(vkBindImageMemory(device, img.image, img.memory, 0), "vkBindImageMemory");
    const VkImageAspectFlags aspect =
        format == k_depth_format ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
    VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view.image = img.image;
    view.viewType = view_type;
    view.format = format;
    view.subresourceRange = {aspect, 0, 1, 0, layers};
    check_vk(vkCreateImageView(device, &view, nullptr, &img.view), "vkCreateImageView");
    if (view_type == VK_IMAGE_VIEW_TYPE_2D_ARRAY)
        for (std::uint32_t layer = 0; layer < layers; ++layer) {
            view.viewType = VK_IMAGE_VIEW_TYPE_2D;
            view.subresourceRange = {aspect, 0, 1, layer, 1};
            check_vk(vkCreateImageView(device, &view, nullptr, &img.layer_views.emplace_back()),
                     "vkCreateImageView");
        }
    return img;
}

void destroy_image(VkDevice device, EngineImage& img) {
    for (VkImageView v : img.layer_views) vkDestroyImageView(device, v, nullptr);
    vkDestroyImageView(device, img.view, nullptr);
    vkDestroyImage(device, img.image, nullptr);
    vkFreeMemory(device, img.memory, nullptr);
}

// Host-visible and coherent, mapped for good: the meshes (an engine would stage them into
// device-local memory; it makes no difference to Brume) and the test's readback.
struct HostBuffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    void* mapped = nullptr;
};

HostBuffer create_host_buffer(VkPhysicalDevice gpu, VkDevice device, VkDeviceSize bytes,
                              VkBufferUsageFlags usage) {
    HostBuffer b;
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = bytes;
    info.usage = usage;
    check_vk(vkCreateBuffer(device, &info, nullptr, &b.buffer), "vkCreateBuffer");
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(device, b.buffer, &req);
    VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    alloc.allocationSize = req.size;
    alloc.memoryTypeIndex =
        find_memory(gpu, req.memoryTypeBits,
                    VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    check_vk(vkAllocateMemory(device, &alloc, nullptr, &b.memory), "vkAllocateMemory");
    check_vk(vkBindBufferMemory(device, b.buffer, b.memory, 0), "vkBindBufferMemory");
    check_vk(vkMapMemory(device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped), "vkMapMemory");
    return b;
}

void destroy_buffer(VkDevice device, HostBuffer& b) {
    vkDestroyBuffer(device, b.buffer, nullptr);
    vkFreeMemory(device, b.memory, nullptr);
}

void image_barrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect,
                   std::uint32_t layers, VkImageLayout old_layout, VkImageLayout new_layout,
                   VkPipelineStageFlags2 src_stages, VkAccessFlags2 src_access,
                   VkPipelineStageFlags2 dst_stages, VkAccessFlags2 dst_access) {
    VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
    b.srcStageMask = src_stages;
    b.srcAccessMask = src_access;
    b.dstStageMask = dst_stages;
    b.dstAccessMask = dst_access;
    b.oldLayout = old_layout;
    b.newLayout = new_layout;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image;
    b.subresourceRange = {aspect, 0, 1, 0, layers};
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.imageMemoryBarrierCount = 1;
    dep.pImageMemoryBarriers = &b;
    vkCmdPipelineBarrier2(cmd, &dep);
}

// A whole k_width x k_height image (one aspect) into `buffer` at `offset`, tightly packed.
void copy_to_buffer(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect,
                    VkImageLayout layout, VkBuffer buffer, VkDeviceSize offset) {
    VkBufferImageCopy region{};
    region.bufferOffset = offset;
    region.imageSubresource = {aspect, 0, 0, 1};
    region.imageExtent = {k_width, k_height, 1};
    vkCmdCopyImageToBuffer(cmd, image, layout, buffer, 1, &region);
}

// Brume's AOVs are Brume's images on the engine's device, handed back like the engine's own
// images (in final_layout, visible to final_stages / final_access). The engine copies them
// in its own command buffer, then tells Brume what it did (assume_layout), so that Brume's
// next frame waits on the copy.
void copy_brume_image(VkCommandBuffer cmd, brume::gpu::Image& image, VkBuffer buffer,
                      VkDeviceSize offset) {
    copy_to_buffer(cmd, image.handle(), image.aspect(), VK_IMAGE_LAYOUT_GENERAL, buffer, offset);
    image.assume_layout(VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COPY_BIT, 0);
}

// --- The engine's camera and cascades --------------------------------------------------

struct Camera {
    glm::mat4 view{1.0f};
    glm::mat4 projection{1.0f};
    glm::vec3 position{0.0f};
};

// Forward-Z perspective in Vulkan clip space: depth 0 at the near plane, 1 at the far plane,
// clip.w = -view_z, and y down (row 1 negated), which Brume checks.
glm::mat4 forward_z_projection() {
    glm::mat4 p =
        glm::perspectiveRH_ZO(k_fov_y, float(k_width) / float(k_height), k_near_m, k_far_m);
    p[1][1] = -p[1][1];
    return p;
}

// The camera of a frame of world.h's path.
Camera camera_at(std::uint32_t frame) {
    Camera c;
    c.position = engine::camera_position(frame);
    c.view = glm::lookAtRH(c.position, engine::k_camera_target, glm::vec3(0.0f, 1.0f, 0.0f));
    c.projection = forward_z_projection();
    return c;
}

struct CascadeSet {
    std::array<glm::mat4, 4> world_to_clip{};
    std::array<float, 4> end_depth_m{};
};

// One orthographic forward-Z light projection per split of the camera frustum (the
// "practical" split: 3/4 logarithmic, 1/4 uniform). Each encloses its split's bounding
// sphere, so its size does not change as the camera turns, and its centre snaps to whole
// texels, so the map does not shimmer as the camera moves. The depth range reaches 60 m
// further towards the sun than the sphere: the casters above it (the boxes are lower).
CascadeSet fit_cascades(const Camera& camera, glm::vec3 towards_sun) {
    CascadeSet set;
    const glm::mat4 camera_to_world = glm::inverse(camera.view);
    const float tan_y = std::tan(0.5f * k_fov_y), tan_x = tan_y * float(k_width) / float(k_height);
    const glm::vec3 up = std::abs(towards_sun.y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
    const glm::mat4 light_view = glm::lookAtRH(glm::vec3(0.0f), -towards_sun, up);
    float start = k_near_m;
    for (std::uint32_t i = 0; i < k_cascade_count; ++i) {
        const float t = float(i + 1) / float(k_cascade_count);
        const float end = 0.75f * k_near_m * std::pow(k_shadow_distance_m / k_near_m, t) +
                          0.25f * (k_near_m + (k_shadow_distance_m - k_near_m) * t);
        std::array<glm::vec3, 8> corners;
        for (int c = 0; c < 8; ++c) {
            const float d = (c & 4) ? end : start;
            const glm::vec4 v((c & 1 ? 1.0f : -1.0f) * d * tan_x,
                              (c & 2 ? 1.0f : -1.0f) * d * tan_y, -d, 1.0f);
            corners[c] = glm::vec3(camera_to_world * v);
        }
        glm::vec3 centre(0.0f);
        for (const glm::vec3& p : corners) centre += p / 8.0f;
        float radius = 0.0f;
        for (const glm::vec3& p : corners) radius = std::max(radius, glm::length(p - centre));
        const glm::vec3 c = glm::vec3(light_view * glm::vec4(centre, 1.0f));
        const float texel = 2.0f * radius / float(k_cascade_size);
        const float cx = std::floor(c.x / texel) * texel, cy = std::floor(c.y / texel) * texel;
        const float depth = -c.z;  // along the light, away from the sun
        // glm's ortho with near/far as distances along -z: forward-Z, 0 nearest the sun.
        set.world_to_clip[i] = glm::orthoRH_ZO(cx - radius, cx + radius, cy - radius, cy + radius,
                                               depth - radius - 60.0f, depth + radius) *
                               light_view;
        set.end_depth_m[i] = end;
        start = end;
    }
    return set;
}

// --- The test's readback ---------------------------------------------------------------

float half_to_float(std::uint16_t h) {
    const std::uint32_t exponent = (h >> 10) & 0x1fu, mantissa = h & 0x3ffu;
    float v;
    if (exponent == 0)
        v = std::ldexp(float(mantissa), -24);  // zero and subnormals
    else if (exponent == 31)
        v = mantissa ? NAN : INFINITY;
    else
        v = std::ldexp(float(mantissa | 0x400u), int(exponent) - 25);
    return (h & 0x8000u) ? -v : v;
}

// One frame's pictures: the engine's colour before and after Brume, its depth, and
// Brume's two AOVs. Offsets into the readback buffer, in that order.
constexpr VkDeviceSize k_rgba16_bytes = VkDeviceSize(k_width) * k_height * 8;
constexpr VkDeviceSize k_before_at = 0, k_after_at = k_rgba16_bytes,
                       k_depth_at = 2 * k_rgba16_bytes;
constexpr VkDeviceSize k_in_scatter_at = k_depth_at + VkDeviceSize(k_width) * k_height * 4;
constexpr VkDeviceSize k_transmittance_at = k_in_scatter_at + k_rgba16_bytes;
constexpr VkDeviceSize k_readback_bytes = k_transmittance_at + k_rgba16_bytes;

struct Pictures {
    std::vector<glm::vec4> before, after, in_scatter, transmittance;
    std::vector<float> depth;
};

std::vector<glm::vec4> decode_rgba16f(const void* base, VkDeviceSize offset) {
    std::vector<std::uint16_t> halves(k_width * k_height * 4);
    std::memcpy(halves.data(), static_cast<const std::byte*>(base) + offset, halves.size() * 2);
    std::vector<glm::vec4> out(k_width * k_height);
    for (std::size_t i = 0; i < out.size(); ++i)
        for (int c = 0; c < 4; ++c) out[i][c] = half_to_float(halves[4 * i + c]);
    return out;
}

// The fog layer's in-scatter is pre-exposed like the colour: the checks read it in cd/m^2.
Pictures read_pictures(const HostBuffer& readback, float pre_exposure) {
    Pictures p;
    p.before = decode_rgba16f(readback.mapped, k_before_at);
    p.after = decode_rgba16f(readback.mapped, k_after_at);
    p.in_scatter = decode_rgba16f(readback.mapped, k_in_scatter_at);
    for (glm::vec4& l : p.in_scatter) l = glm::vec4(glm::vec3(l) / pre_exposure, l.w);
    p.transmittance = decode_rgba16f(readback.mapped, k_transmittance_at);
    p.depth.resize(k_width * k_height);
    std::memcpy(p.depth.data(), static_cast<const std::byte*>(readback.mapped) + k_depth_at,
                p.depth.size() * 4);
    return p;
}

bool finite(glm::vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// The engine's own reconstruction of what a pixel sees from its forward-Z depth: the
// distance to the surface along the pixel's centre ray (double: forward-Z's 1 - d
// cancels half of float's digits at 100 m) and the ray's world direction.
double surface_distance_m(const glm::mat4& projection, std::uint32_t x, std::uint32_t y,
                          float device_depth) {
    // clip.z = P22 view_z + P32 and clip.w = -view_z: view depth = P32 / (d + P22).
    const double view_depth =
        double(projection[3][2]) / (double(device_depth) + double(projection[2][2]));
    const double ndc_x = (x + 0.5) / k_width * 2.0 - 1.0, ndc_y = (y + 0.5) / k_height * 2.0 - 1.0;
    const double tx = ndc_x / projection[0][0], ty = ndc_y / projection[1][1];
    return view_depth * std::sqrt(1.0 + tx * tx + ty * ty);
}

glm::vec3 pixel_direction(const Camera& camera, std::uint32_t x, std::uint32_t y) {
    const glm::mat4 clip_to_world = glm::inverse(camera.projection * camera.view);
    const float ndc_x = (x + 0.5f) / k_width * 2.0f - 1.0f,
                ndc_y = (y + 0.5f) / k_height * 2.0f - 1.0f;
    const glm::vec4 p = clip_to_world * glm::vec4(ndc_x, ndc_y, 0.5f, 1.0f);
    return glm::normalize(glm::vec3(p) / p.w - camera.position);
}

// --- The test's checks -------------------------------------------------------------------

constexpr float k_pi = 3.14159265f;

// Every frame: nothing Brume wrote is NaN or infinite (a single one would also poison the
// froxel history for good).
int check_finite(const Pictures& p, std::uint32_t frame) {
    std::size_t bad = 0;
    for (std::size_t i = 0; i < p.after.size(); ++i)
        bad += !finite(p.after[i]) + !finite(p.in_scatter[i]) + !finite(p.transmittance[i]);
    if (bad)
        std::fprintf(stderr, "embed: frame %u: %zu non-finite values in the colour or AOVs\n",
                     frame, bad);
    return bad ? 1 : 0;
}

// The last showcase frame (with history): the sky, fog and air Brume added, against the
// same frame before Brume.
int check_showcase(const Pictures& p, const Camera& camera, float pre_exposure) {
    std::size_t sky = 0, sky_unchanged = 0, upper = 0, upper_not_blue = 0, surface = 0,
                surface_clear = 0;
    float min_blue_over_red = INFINITY, max_surface_t = 0.0f, max_composite_error = 0.0f;
    for (std::uint32_t y = 0; y < k_height; ++y)
        for (std::uint32_t x = 0; x < k_width; ++x) {
            const std::size_t i = std::size_t(y) * k_width + x;
            const glm::vec3 after(p.after[i]), before(p.before[i]);
            if (p.depth[i] == 1.0f) {
                // (a) A sky pixel (the forward-Z clear value): Brume drew the sky over the
                // engine's clear colour (black).
                ++sky;
                if (!(std::max({after.r, after.g, after.b}) > 0.0f)) ++sky_unchanged;
                // At noon the sky above the horizon is blue: single Rayleigh scattering is
                // 5.7x stronger in blue than in red; the multiple scattering, the Mie haze and
                // the fog's grey in-scatter lower that, hence b > 1.5 r (measured: 2.2 and
                // up). Within 5 degrees of the horizon tens of kilometres of fog and air
                // whiten it, so only pixels above count.
                if (pixel_direction(camera, x, y).y > std::sin(5.0f * k_pi / 180.0f)) {
                    ++upper;
                    min_blue_over_red = std::min(min_blue_over_red, after.b / after.r);
                    if (!(after.b > 1.5f * after.r)) ++upper_not_blue;
                }
                continue;
            }
            // (b) A surface pixel: the fog and the air in front of it dim it and add light.
            // The nearest ground is 9 m away through 0.001 .. 0.004 /m of fog (T ~ 0.98), so
            // T < 0.999 everywhere (measured: at most 0.978).
            ++surface;
            const glm::vec3 t(p.transmittance[i]), l(p.in_scatter[i]);
            max_surface_t = std::max({max_surface_t, t.r, t.g, t.b});
            if (!(std::max({t.r, t.g, t.b}) < 0.999f) || !(std::min({l.r, l.g, l.b}) > 0.0f))
                ++surface_clear;
            // The composite is the engine's colour seen through the AOVs, before x T +
            // exposure x L (L in cd/m^2). `after` is rounded to a half float once (by up to
            // 2^-11 = 4.9e-4 of it), and the AOVs' T and L differ from the shader's by their
            // own rounding (2^-11 of before x T and of L): 9.8e-4 of the value together, so
            // 2e-3 (measured: 8.3e-4).
            const glm::vec3 expected = before * t + l * pre_exposure;
            for (int c = 0; c < 3; ++c)
                max_composite_error =
                    std::max(max_composite_error,
                             std::abs(after[c] - expected[c]) / std::max(expected[c], 1e-6f));
        }
    std::printf(
        "embed: showcase: %zu sky pixels, %zu not drawn; %zu above 5 degrees, %zu not blue (min "
        "b/r %.3f)\n",
        sky, sky_unchanged, upper, upper_not_blue, min_blue_over_red);
    std::printf(
        "embed: showcase: %zu surface pixels, %zu without fog (max T %.4f); composite error %.2e\n",
        surface, surface_clear, max_surface_t, max_composite_error);
    int failures = 0;
    // The camera looks slightly up: at least a fifth of the picture is sky above 5 degrees
    // and a third is ground and boxes (else the checks above would test little).
    if (upper < k_width * k_height / 5 || surface < k_width * k_height / 3) {
        std::fprintf(stderr, "embed: showcase: the picture is not half sky, half scene\n");
        ++failures;
    }
    if (sky_unchanged || upper_not_blue) {
        std::fprintf(stderr, "embed: showcase: the sky is missing or not blue\n");
        ++failures;
    }
    if (surface_clear) {
        std::fprintf(stderr, "embed: showcase: no fog or air in front of the scene\n");
        ++failures;
    }
    if (!(max_composite_error <= 2e-3f)) {
        std::fprintf(stderr,
                     "embed: showcase: the colour is not before x T + exposure x L of the AOVs\n");
        ++failures;
    }
    return failures;
}

// The closed-form frame: a uniform fog (extinction sigma_t, albedo a, isotropic) lit only
// by the constant sky and ground luminances. Along a pixel's ray to a surface at distance
// s (the engine's own forward-Z depth, unprojected), T = exp(-sigma_t s), and the light the
// fog adds is a (L_sky + L_ground) / 2 (1 - T): half of an isotropic phase function looks
// up, half down, and the in-scatter per metre over the extinction is that constant.
int check_closed_form(const Pictures& p, const Camera& camera, const brume::FrameMedia& media,
                      float pre_exposure) {
    const double sigma_t = media.height_fog.density_per_m;
    const glm::vec3 saturated =
        media.height_fog.albedo * (media.sky_luminance + media.ground_luminance) * 0.5f;
    // Froxel columns are 8 px at Quality::high (docs/pipeline.md); the apply pass's cubic
    // B-spline spans 4 of them, so within 2 columns of the screen's edges it is clamped.
    constexpr std::uint32_t edge_px = 16;
    std::size_t surface = 0;
    double interior_tau_error = 0.0, edge_tau_error = 0.0, max_t_error = 0.0, max_l_error = 0.0;
    double max_composite_error = 0.0, near_m = INFINITY, far_m = 0.0;
    for (std::uint32_t y = 0; y < k_height; ++y)
        for (std::uint32_t x = 0; x < k_width; ++x) {
            const std::size_t i = std::size_t(y) * k_width + x;
            if (p.depth[i] == 1.0f) continue;
            ++surface;
            const double s = surface_distance_m(camera.projection, x, y, p.depth[i]);
            near_m = std::min(near_m, s);
            far_m = std::max(far_m, s);
            const bool interior =
                x >= edge_px && x < k_width - edge_px && y >= edge_px && y < k_height - edge_px;
            for (int c = 0; c < 3; ++c) {
                const double t = p.transmittance[i][c], l = p.in_scatter[i][c];
                // The optical depth's relative error, and (for the report) T's absolute one.
                const double tau_error =
                    t > 0.0 ? std::abs(-std::log(t) / (sigma_t * s) - 1.0) : INFINITY;
                (interior ? interior_tau_error : edge_tau_error) =
                    std::max(interior ? interior_tau_error : edge_tau_error, tau_error);
                max_t_error = std::max(max_t_error, std::abs(t - std::exp(-sigma_t * s)));
                max_l_error =
                    std::max(max_l_error, std::abs(l - saturated[c] * (1.0 - t)) / saturated[c]);
                const double composite = p.before[i][c] * t + l * pre_exposure;
                max_composite_error =
                    std::max(max_composite_error,
                             std::abs(p.after[i][c] - composite) / std::max(composite, 1e-6));
            }
        }
    std::printf(
        "embed: closed form: %zu surface pixels at %.1f .. %.1f m; optical depth error %.2f%% "
        "inside, "
        "%.2f%% near the edges (|T - exp(-sigma_t s)| <= %.4f); in-scatter error %.2e; composite "
        "error "
        "%.2e\n",
        surface, near_m, far_m, 100.0 * interior_tau_error, 100.0 * edge_tau_error, max_t_error,
        max_l_error, max_composite_error);
    int failures = 0;
    if (surface < k_width * k_height / 3) {
        std::fprintf(stderr, "embed: closed form: too few surface pixels\n");
        ++failures;
    }
    // Transmittance. The froxel volume integrates each froxel column along its centre ray,
    // exactly for a uniform fog at the slices' ends; the apply pass then interpolates
    // linearly in depth within a slice and with a cubic B-spline across columns. The budget
    // for the optical depth tau = sigma_t s, relative:
    //   - in depth: linear interpolation of exp(-tau) across a slice of optical thickness
    //     d overestimates T by up to d^2 / 8; the slices (64 to 10 km, k = 0.1) are
    //     0.114 (z + 10 m) thick, so d^2 / (8 tau) <= 1.1% up to 330 m (the farthest ground);
    //   - half floats: T rounded twice (integrated volume, AOV) by up to 2^-11, and sigma_t
    //     once: 2 x 4.9e-4 / tau + 0.05%, <= 0.6% for tau >= 0.18 (the nearest ground, 9 m);
    //   - across columns: the B-spline reproduces a linear change of the path's stretch
    //     1 / cos(angle to the view axis) between columns but smooths its curvature:
    //     (8 px)^2 / 6 x the second derivative, <= 0.5% at this 92 x 60 degree view.
    // The first two peak at opposite ends of the range, so the three stay below 1.7% at any
    // distance (1.7% at 330 m): 2% inside (measured: 0.83%). Within 2 columns of the edges
    // the clamped B-spline reads mostly the outermost column's ray, up to half a column
    // (4 px) inward of the pixel's, stretched up to 3.2% less (the corners: 1 / cos 1.54
    // against 1.49): 6% with the rest (measured: 3.4%, at the left and right edges).
    if (!(interior_tau_error <= 0.02) || !(edge_tau_error <= 0.06)) {
        std::fprintf(stderr,
                     "embed: closed form: the transmittance is not exp(-sigma_t distance)\n");
        ++failures;
    }
    // In-scatter. L and T are integrated and interpolated alike, so L = saturated (1 - T)
    // holds per pixel up to the half floats (rgba16f, up to 2^-11 = 4.9e-4 per rounding):
    // rounding L and T in the AOVs moves L - saturated (1 - T) by 2^-11 of saturated at
    // most, and as much in the integrated volume; the in-scatter over extinction and
    // sigma_s, sigma_t (the albedo) per froxel by 3 x 2^-11 of L: <= 2.4e-3 of saturated,
    // so 3e-3 (measured: 1.45e-3).
    if (!(max_l_error <= 3e-3)) {
        std::fprintf(
            stderr, "embed: closed form: the in-scatter is not a (L_sky + L_ground) / 2 (1 - T)\n");
        ++failures;
    }
    // The composite, as in check_showcase (measured: 9.1e-4).
    if (!(max_composite_error <= 2e-3)) {
        std::fprintf(
            stderr,
            "embed: closed form: the colour is not before x T + exposure x L of the AOVs\n");
        ++failures;
    }
    return failures;
}

}  // namespace

// world.h's comparison dump of one frame's pictures; false (with a message) if it fails.
bool write_dump(const char* path, const Pictures& p) {
    std::FILE* file = std::fopen(path, "wb");
    if (!file) {
        std::fprintf(stderr, "embed: --dump %s: cannot open for writing\n", path);
        return false;
    }
    const std::uint32_t size[2] = {k_width, k_height};
    bool ok = std::fwrite(engine::k_dump_magic, 1, 8, file) == 8 &&
              std::fwrite(size, sizeof(size), 1, file) == 1;
    for (std::size_t i = 0; ok && i < p.depth.size(); ++i) {
        const float v[engine::k_dump_floats_per_pixel] = {
            p.depth[i],           p.in_scatter[i].r,    p.in_scatter[i].g,   p.in_scatter[i].b,
            p.transmittance[i].r, p.transmittance[i].g, p.transmittance[i].b};
        ok = std::fwrite(v, sizeof(v), 1, file) == 1;
    }
    ok = std::fclose(file) == 0 && ok;
    if (!ok) std::fprintf(stderr, "embed: --dump %s: write failed\n", path);
    return ok;
}

int main(int argc, char** argv) {
    const bool validation = std::getenv("BRUME_VALIDATION") != nullptr;
    // --dump FILE [--sunless]: after its own checks, one more frame for the demo-host
    // comparison (world.h): the showcase's first, as a cut, with the sun off if asked.
    const char* dump_path = nullptr;
    bool dump_sunless = false;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--dump") == 0 && i + 1 < argc) {
            dump_path = argv[++i];
        } else if (std::strcmp(argv[i], "--sunless") == 0) {
            dump_sunless = true;
        } else {
            std::fprintf(stderr, "usage: %s [--dump FILE [--sunless]]\n", argv[0]);
            return 2;
        }
    }

    // --- The engine's instance and device -----------------------------------------------
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "brume embed example";
    app.apiVersion = VK_API_VERSION_1_3;
    const char* layer = "VK_LAYER_KHRONOS_validation";
    const char* debug_ext = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
    VkDebugUtilsMessengerCreateInfoEXT messenger_info{
        VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    messenger_info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                                     VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                                 VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT;
    messenger_info.pfnUserCallback = on_message;
    // Synchronization validation: the hazards between the engine's passes and Brume's are
    // exactly what an integration gets wrong.
    VkValidationFeatureEnableEXT sync = VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = &sync;
    messenger_info.pNext = &features;
    VkInstanceCreateInfo instance_info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    instance_info.pApplicationInfo = &app;
    if (validation) {
        instance_info.enabledLayerCount = 1;
        instance_info.ppEnabledLayerNames = &layer;
        instance_info.enabledExtensionCount = 1;
        instance_info.ppEnabledExtensionNames = &debug_ext;
        instance_info.pNext = &messenger_info;
    }
    VkInstance instance;
    check_vk(vkCreateInstance(&instance_info, nullptr, &instance), "vkCreateInstance");
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    if (validation) {
        messenger_info.pNext = nullptr;
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
        check_vk(create(instance, &messenger_info, nullptr, &messenger),
                 "vkCreateDebugUtilsMessengerEXT");
    }
    std::uint32_t count = 1;
    VkPhysicalDevice gpu = VK_NULL_HANDLE;
    vkEnumeratePhysicalDevices(instance, &count, &gpu);
    if (count == 0) {
        std::fprintf(stderr, "embed: no Vulkan device\n");
        return 1;
    }
    // One queue for everything: graphics (the engine's passes) and compute (Brume's).
    std::uint32_t family_count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(gpu, &family_count, nullptr);
    std::vector<VkQueueFamilyProperties> families(family_count);
    vkGetPhysicalDeviceQueueFamilyProperties(gpu, &family_count, families.data());
    std::uint32_t family = 0;
    while (family < family_count &&
           (families[family].queueFlags & (VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT)) !=
               (VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT))
        ++family;
    if (family == family_count) {
        std::fprintf(stderr, "embed: no queue family with graphics and compute\n");
        return 1;
    }
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue_info.queueFamilyIndex = family;
    queue_info.queueCount = 1;
    queue_info.pQueuePriorities = &priority;
    // Vulkan 1.3: synchronization2 is what Brume needs, dynamic rendering what this engine
    // draws with.
    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    f13.synchronization2 = VK_TRUE;
    f13.dynamicRendering = VK_TRUE;
    VkPhysicalDeviceFeatures2 enabled{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    enabled.pNext = &f13;
    const auto extensions = brume::gpu::required_device_extensions();
    VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    device_info.pNext = &enabled;
    device_info.queueCreateInfoCount = 1;
    device_info.pQueueCreateInfos = &queue_info;
    device_info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
    device_info.ppEnabledExtensionNames = extensions.data();
    VkDevice device;
    check_vk(vkCreateDevice(gpu, &device_info, nullptr, &device), "vkCreateDevice");
    VkQueue queue;
    vkGetDeviceQueue(device, family, 0, &queue);

    // --- The engine's images, meshes, pipelines and command buffer ------------------------
    constexpr VkImageUsageFlags depth_usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT |
                                              VK_IMAGE_USAGE_SAMPLED_BIT |
                                              VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    EngineImage depth = create_image(gpu, device, k_depth_format, k_width, k_height, 1,
                                     VK_IMAGE_VIEW_TYPE_2D, depth_usage);
    // Brume writes the composite with image stores: the colour target needs STORAGE.
    EngineImage color =
        create_image(gpu, device, k_color_format, k_width, k_height, 1, VK_IMAGE_VIEW_TYPE_2D,
                     VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_STORAGE_BIT |
                         VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    // Brume samples every cascade through one 2D array view.
    EngineImage cascades =
        create_image(gpu, device, k_depth_format, k_cascade_size, k_cascade_size, k_cascade_count,
                     VK_IMAGE_VIEW_TYPE_2D_ARRAY,
                     VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT);

    engine::Mesh mesh;
    engine::add_ground(mesh, engine::k_ground_half_m, engine::k_ground_cells,
                       engine::k_ground_albedo);
    for (const engine::Box& box : engine::k_boxes) engine::add_box(mesh, box);
    const VkDeviceSize vertex_bytes = mesh.vertices.size() * sizeof(engine::Vertex);
    const VkDeviceSize index_bytes = mesh.indices.size() * sizeof(std::uint32_t);
    HostBuffer vertices =
        create_host_buffer(gpu, device, vertex_bytes, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    HostBuffer indices =
        create_host_buffer(gpu, device, index_bytes, VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    std::memcpy(vertices.mapped, mesh.vertices.data(), vertex_bytes);
    std::memcpy(indices.mapped, mesh.indices.data(), index_bytes);
    HostBuffer readback =
        create_host_buffer(gpu, device, k_readback_bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT);

    VkPushConstantRange push_range{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                                   sizeof(engine::MeshPush)};
    VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layout_info.pushConstantRangeCount = 1;
    layout_info.pPushConstantRanges = &push_range;
    VkPipelineLayout pipeline_layout;
    check_vk(vkCreatePipelineLayout(device, &layout_info, nullptr, &pipeline_layout),
             "vkCreatePipelineLayout");
    VkShaderModule vert = engine::create_shader(device, k_mesh_vert);
    VkShaderModule frag = engine::create_shader(device, k_mesh_frag);
    VkPipeline camera_pipeline = engine::create_mesh_pipeline(device, pipeline_layout, vert, frag,
                                                              k_color_format, k_depth_format);
    VkPipeline shadow_pipeline = engine::create_mesh_pipeline(
        device, pipeline_layout, vert, VK_NULL_HANDLE, VK_FORMAT_UNDEFINED, k_depth_format);

    VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pool_info.queueFamilyIndex = family;
    VkCommandPool pool;
    check_vk(vkCreateCommandPool(device, &pool_info, nullptr, &pool), "vkCreateCommandPool");
    VkCommandBufferAllocateInfo cmd_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cmd_info.commandPool = pool;
    cmd_info.commandBufferCount = 1;
    VkCommandBuffer cmd;
    check_vk(vkAllocateCommandBuffers(device, &cmd_info, &cmd), "vkAllocateCommandBuffers");
    VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence fence;
    check_vk(vkCreateFence(device, &fence_info, nullptr, &fence), "vkCreateFence");

    int failures = 0;
    try {
        // --- Brume on the engine's device, created once ---------------------------------
        std::unique_ptr<brume::gpu::Context> brume_gpu =
            brume::gpu::Context::adopt({instance, gpu, device, family, queue});
        brume::VolumetricsDesc desc;
        desc.context = brume_gpu.get();
        desc.quality = brume::Quality::high;
        desc.width = k_width;
        desc.height = k_height;
        desc.depth_convention = brume::DepthConvention::forward_z;
        desc.depth_format = k_depth_format;
        desc.color_format = k_color_format;
        desc.color_output = brume::ColorOutput::in_place;
        std::unique_ptr<brume::VolumetricsContext> volumetrics =
            brume::VolumetricsContext::create(desc);

        // What Brume is told about each engine image: format, shape, what it may do with it.
        const brume::gpu::ImageDesc depth_desc{
            "engine depth", k_depth_format, brume::gpu::ImageKind::image2d, k_width, k_height, 1, 1,
            depth_usage};
        const brume::gpu::ImageDesc color_desc{
            "engine colour",
            k_color_format,
            brume::gpu::ImageKind::image2d,
            k_width,
            k_height,
            1,
            1,
            VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT};
        const brume::gpu::ImageDesc cascade_desc{"engine cascades",
                                                 k_depth_format,
                                                 brume::gpu::ImageKind::image2d_array,
                                                 k_cascade_size,
                                                 k_cascade_size,
                                                 1,
                                                 k_cascade_count,
                                                 VK_IMAGE_USAGE_SAMPLED_BIT};

        // --- The engine's frames ----------------------------------------------------------
        Camera previous = camera_at(0);
        const std::uint32_t frames = k_showcase_frames + 1 + (dump_path ? 1 : 0);
        for (std::uint32_t f = 0; f < frames; ++f) {
            const bool closed_form = f == k_showcase_frames;
            const bool dump_frame = f == k_showcase_frames + 1;
            const Camera camera =
                dump_frame ? camera_at(0) : camera_at(std::min(f, k_showcase_frames - 1));

            // This frame's light and media, as plain data (brume/scene.h).
            brume::SunDesc sun = engine::sun();
            if (dump_frame && dump_sunless) sun.illuminance_lux = 0.0f;
            brume::FrameMedia media;
            brume::MediumVolume volume;
            engine::showcase_media(media, volume);
            if (closed_form) {
                media = {};
                media.sky_luminance = {3000.0f, 4000.0f, 6000.0f};
                media.ground_luminance = {600.0f, 550.0f, 500.0f};
                media.height_fog.enabled = true;
                // The closed-form frame: only a uniform fog lit only by the constant sky and
                // ground (no sun, no atmosphere, no volume, no point lights), so that each
                // pixel's transmittance is exp(-sigma_t distance) and its in-scatter
                // albedo (sky + ground) / 2 (1 - transmittance) (isotropic phase).
                media.height_fog.density_per_m = 0.02f;
                media.height_fog.falloff_per_m = 0.0f;
                media.height_fog.albedo = glm::vec3(0.8f);
                sun.illuminance_lux = 0.0f;
            }
            // The colour's pre-exposure (VolumetricsFrame::exposure: radiance x exposure is
            // what the colour stores), as engines keep it: a sunny day's EV100 14, so that
            // the sun's disk and highlights stay within half floats.
            const float pre_exposure = engine::k_pre_exposure;
            engine::MeshPush camera_push;
            camera_push.world_to_clip = camera.projection * camera.view;
            camera_push.sun_direction = glm::vec4(sun.direction, 0.0f);
            camera_push.sun_radiance =
                glm::vec4(sun.color * (sun.illuminance_lux / 3.14159265f * pre_exposure), 0.0f);
            camera_push.sky_luminance = glm::vec4(media.sky_luminance * pre_exposure, 0.0f);
            camera_push.ground_luminance = glm::vec4(media.ground_luminance * pre_exposure, 0.0f);
            const CascadeSet cascade_set = fit_cascades(camera, sun.direction);

            check_vk(vkResetCommandBuffer(cmd, 0), "vkResetCommandBuffer");
            VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
            begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
            check_vk(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");

            // 1. The attachments are cleared, so their old contents go (UNDEFINED). Last
            // frame's reads (Brume's, handed back visible to the copy stage, and the copies)
            // must finish first: the source stage is COPY.
            const VkPipelineStageFlags2 after_last_frame =
                f == 0 ? VK_PIPELINE_STAGE_2_NONE : VK_PIPELINE_STAGE_2_COPY_BIT;
            constexpr VkPipelineStageFlags2 depth_tests =
                VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT |
                VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
            constexpr VkAccessFlags2 depth_rw = VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                                                VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
            image_barrier(cmd, cascades.image, VK_IMAGE_ASPECT_DEPTH_BIT, k_cascade_count,
                          VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                          after_last_frame, 0, depth_tests, depth_rw);
            image_barrier(cmd, depth.image, VK_IMAGE_ASPECT_DEPTH_BIT, 1, VK_IMAGE_LAYOUT_UNDEFINED,
                          VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, after_last_frame, 0,
                          depth_tests, depth_rw);
            image_barrier(cmd, color.image, VK_IMAGE_ASPECT_COLOR_BIT, 1, VK_IMAGE_LAYOUT_UNDEFINED,
                          VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, after_last_frame, 0,
                          VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                          VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);

            const VkDeviceSize zero = 0;
            auto draw_meshes = [&](VkPipeline pipeline, const engine::MeshPush& push,
                                   std::uint32_t w, std::uint32_t h) {
                vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
                const VkViewport viewport{0.0f, 0.0f, float(w), float(h), 0.0f, 1.0f};
                const VkRect2D scissor{{0, 0}, {w, h}};
                vkCmdSetViewport(cmd, 0, 1, &viewport);
                vkCmdSetScissor(cmd, 0, 1, &scissor);
                vkCmdBindVertexBuffers(cmd, 0, 1, &vertices.buffer, &zero);
                vkCmdBindIndexBuffer(cmd, indices.buffer, 0, VK_INDEX_TYPE_UINT32);
                vkCmdPushConstants(cmd, pipeline_layout,
                                   VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                                   sizeof(push), &push);
                vkCmdDrawIndexed(cmd, static_cast<std::uint32_t>(mesh.indices.size()), 1, 0, 0, 0);
            };
            VkRenderingAttachmentInfo depth_attachment{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
            depth_attachment.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
            depth_attachment.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
            depth_attachment.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
            depth_attachment.clearValue.depthStencil = {1.0f, 0};  // forward-Z: the far plane

            // 2. The shadow cascades, one layer at a time.
            for (std::uint32_t c = 0; c < k_cascade_count; ++c) {
                depth_attachment.imageView = cascades.layer_views[c];
                VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
                rendering.renderArea = {{0, 0}, {k_cascade_size, k_cascade_size}};
                rendering.layerCount = 1;
                rendering.pDepthAttachment = &depth_attachment;
                vkCmdBeginRendering(cmd, &rendering);
                engine::MeshPush shadow_push;
                shadow_push.world_to_clip = cascade_set.world_to_clip[c];
                draw_meshes(shadow_pipeline, shadow_push, k_cascade_size, k_cascade_size);
                vkCmdEndRendering(cmd);
            }

            // 3. The camera pass: depth and lit HDR colour. The clear colour is what sky
            // pixels hold until Brume draws the sky there.
            VkRenderingAttachmentInfo color_attachment{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
            color_attachment.imageView = color.view;
            color_attachment.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
            color_attachment.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
            color_attachment.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
            color_attachment.clearValue.color = {{0.0f, 0.0f, 0.0f, 0.0f}};
            depth_attachment.imageView = depth.view;
            VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
            rendering.renderArea = {{0, 0}, {k_width, k_height}};
            rendering.layerCount = 1;
            rendering.colorAttachmentCount = 1;
            rendering.pColorAttachments = &color_attachment;
            rendering.pDepthAttachment = &depth_attachment;
            vkCmdBeginRendering(cmd, &rendering);
            draw_meshes(camera_pipeline, camera_push, k_width, k_height);
            vkCmdEndRendering(cmd);

            // (The test's: the colour and depth as the engine made them, before Brume.)
            image_barrier(cmd, color.image, VK_IMAGE_ASPECT_COLOR_BIT, 1,
                          VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                          VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                          VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                          VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                          VK_ACCESS_2_TRANSFER_READ_BIT);
            image_barrier(cmd, depth.image, VK_IMAGE_ASPECT_DEPTH_BIT, 1,
                          VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                          VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, depth_tests,
                          VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                          VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
            copy_to_buffer(cmd, color.image, VK_IMAGE_ASPECT_COLOR_BIT,
                           VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.buffer, k_before_at);
            copy_to_buffer(cmd, depth.image, VK_IMAGE_ASPECT_DEPTH_BIT,
                           VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.buffer, k_depth_at);

            // 4. Brume. Each engine image is wrapped with the layout it is in now; Brume
            // orders its work after anything the engine did before (adopt assumes any
            // stage may have written it) and hands it back in final_layout, visible to
            // final_stages / final_access. Wrapping allocates nothing, so an engine whose
            // layouts vary from frame to frame wraps its images each frame, as here.
            brume::gpu::Image brume_depth =
                brume::gpu::Image::adopt(*brume_gpu, depth.image, depth.view, depth_desc,
                                         VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
            brume::gpu::Image brume_color =
                brume::gpu::Image::adopt(*brume_gpu, color.image, color.view, color_desc,
                                         VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
            brume::gpu::Image brume_cascades =
                brume::gpu::Image::adopt(*brume_gpu, cascades.image, cascades.view, cascade_desc,
                                         VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL);

            brume::VolumetricsFrame frame;
            frame.command_buffer = cmd;
            frame.depth = &brume_depth;
            frame.color = &brume_color;
            // GENERAL suits all three images for what comes next: copies here (a tonemapper
            // would ask SHADER_READ_ONLY_OPTIMAL and the fragment stage).
            frame.final_layout = VK_IMAGE_LAYOUT_GENERAL;
            frame.final_stages = VK_PIPELINE_STAGE_2_COPY_BIT;
            frame.final_access = VK_ACCESS_2_TRANSFER_READ_BIT;
            frame.camera = {camera.view, camera.projection, glm::vec2(0.0f)};
            frame.previous_camera = {previous.view, previous.projection, glm::vec2(0.0f)};
            // The first frame has no history; nor has the closed-form frame, whose media
            // are not the last frame's.
            frame.camera_cut = f == 0 || closed_form || dump_frame;
            // The comparison frame jitters as the demo host's first frame does (index 0).
            frame.clock = {double(f) / 30.0, 1.0f / 30.0f, dump_frame ? 0u : f, f};
            frame.exposure = frame.previous_exposure = pre_exposure;
            frame.sun = sun;
            frame.cascades.image = &brume_cascades;
            frame.cascades.count = k_cascade_count;
            frame.cascades.world_to_clip = cascade_set.world_to_clip;
            frame.cascades.end_depth_m = cascade_set.end_depth_m;
            frame.cascades.depth = brume::ShadowDepth::forward;
            frame.cascades.moon = false;
            frame.media = media;
            volumetrics->record(frame);

            // (The test's: the composite and Brume's AOVs, then all of it to the host.)
            copy_to_buffer(cmd, color.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_GENERAL,
                           readback.buffer, k_after_at);
            copy_brume_image(cmd, volumetrics->fog_in_scatter(), readback.buffer, k_in_scatter_at);
            copy_brume_image(cmd, volumetrics->fog_transmittance(), readback.buffer,
                             k_transmittance_at);
            VkMemoryBarrier2 to_host{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
            to_host.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
            to_host.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
            to_host.dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT;
            to_host.dstAccessMask = VK_ACCESS_2_HOST_READ_BIT;
            VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
            dep.memoryBarrierCount = 1;
            dep.pMemoryBarriers = &to_host;
            vkCmdPipelineBarrier2(cmd, &dep);
            check_vk(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");

            // 5. Submit, and (for the test) wait for the frame.
            VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
            submit.commandBufferCount = 1;
            submit.pCommandBuffers = &cmd;
            check_vk(vkQueueSubmit(queue, 1, &submit, fence), "vkQueueSubmit");
            check_vk(vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
            check_vk(vkResetFences(device, 1, &fence), "vkResetFences");
            previous = camera;

            const Pictures pictures = read_pictures(readback, pre_exposure);
            failures += check_finite(pictures, f);
            if (dump_frame && !write_dump(dump_path, pictures)) ++failures;
            if (f == k_showcase_frames - 1)
                failures += check_showcase(pictures, camera, pre_exposure);
            if (closed_form) failures += check_closed_form(pictures, camera, media, pre_exposure);
        }
    } catch (const brume::Error& e) {
        std::fprintf(stderr, "embed: brume::Error: %s\n", e.what());
        ++failures;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "embed: %s\n", e.what());
        ++failures;
    }

    // --- The engine tears down what it owns (Brume's context is gone already) ------------
    vkDeviceWaitIdle(device);
    vkDestroyFence(device, fence, nullptr);
    vkDestroyCommandPool(device, pool, nullptr);
    vkDestroyPipeline(device, camera_pipeline, nullptr);
    vkDestroyPipeline(device, shadow_pipeline, nullptr);
    vkDestroyShaderModule(device, vert, nullptr);
    vkDestroyShaderModule(device, frag, nullptr);
    vkDestroyPipelineLayout(device, pipeline_layout, nullptr);
    for (HostBuffer* b : {&vertices, &indices, &readback}) destroy_buffer(device, *b);
    for (EngineImage* img : {&depth, &color, &cascades}) destroy_image(device, *img);
    vkDestroyDevice(device, nullptr);
    if (messenger) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
        destroy(instance, messenger, nullptr);
    }
    vkDestroyInstance(instance, nullptr);
    if (g_validation_messages)
        std::fprintf(stderr, "embed: %d validation messages\n", g_validation_messages);
    failures += g_validation_messages;
    std::printf("embed: %s\n", failures ? "FAILED" : "OK");
    return failures ? 1 : 0;
}
