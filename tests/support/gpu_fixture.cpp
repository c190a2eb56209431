#include "io/gpu_readback.h"
#include "support/gpu_fixture.h"

#include <memory>

#include "gpu/context_state.h"

namespace brume::test {

gpu::Context& gpu_context() {
    static std::unique_ptr<gpu::Context> context = [] {
        gpu::ContextOptions options;
        options.validation = true;
        return gpu::Context::create(options);
    }();
    return *context;
}

void submit_and_wait(const std::function<void(VkCommandBuffer)>& record) {
    gpu_context().state().immediate(record);
}

std::string test_scene_path(const std::string& name) {
    return std::string(BRUME_TEST_SCENES) + "/" + name;
}

}  // namespace brume::test

namespace brume::test {

io::ImageRGBA32F read_radiance(HostScene& host) {
    io::ImageRGBA32F image = io::read_image_rgba(gpu_context(), host.color());
    const float scale = 1.0f / host.exposure();
    for (std::size_t i = 0; i < image.pixels.size(); ++i)
        if (i % 4 != 3) image.pixels[i] *= scale;
    return image;
}

}  // namespace brume::test
