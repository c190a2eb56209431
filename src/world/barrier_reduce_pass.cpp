#include "world/barrier_passes.h"

#include <fmt/format.h>

#include "brume/error.h"

namespace brume::world {

void check_barrier_transform_images(const BarrierTransformImages& t) {
    auto check = [](const gpu::Image& image, std::uint32_t edge, VkFormat format) {
        const gpu::ImageDesc& d = image.desc();
        if (d.kind != gpu::ImageKind::image3d || d.width != edge || d.height != edge ||
            d.depth != edge || d.format != format)
            throw Error(
                fmt::format("barrier transform: image '{}' is {}x{}x{} of VkFormat {}; its "
                            "level needs a 3D {}^3 of VkFormat {}",
                            d.name, d.width, d.height, d.depth, static_cast<int>(d.format), edge,
                            static_cast<int>(format)));
    };
    check(t.classes, t.resolution, VK_FORMAT_R8_UINT);
    check(t.neighbours, t.resolution, VK_FORMAT_R32G32_UINT);
    if (t.nearest.size() != t.sites.size() + 1 || t.sites.empty())
        throw Error(fmt::format("barrier transform: {} site levels and {} nearest levels",
                                t.sites.size(), t.nearest.size()));
    for (std::uint32_t k = 0; k < t.nearest.size(); ++k) {
        const std::uint32_t edge = shd::barrier_level_edge(t.resolution, k);
        if (k > 0) check(*t.sites[k - 1], edge, VK_FORMAT_R32G32B32A32_UINT);
        check(*t.nearest[k], edge, VK_FORMAT_R32G32B32A32_UINT);
    }
}

shd::BarrierLevelParams barrier_level_params(const BarrierTransformImages& t, std::uint32_t k) {
    shd::BarrierLevelParams params{};
    params.level = glm::uvec4(k, shd::barrier_level_edge(t.resolution, k),
                              shd::barrier_level_edge(t.resolution, k + 1), t.resolution);
    params.origin = glm::ivec4(t.origin, 0);
    return params;
}

// Level 0's neighbour masks and level 1 from the classes, then each level from the one below
// (world/barrier_neighbours.comp, barrier_reduce*.comp).
void record_barrier_reduce_pass(gpu::Recorder& rec, const BarrierTransformImages& t) {
    check_barrier_transform_images(t);
    gpu::ScopedPass pass(rec, "barrier reduce");
    {
        auto& p = rec.context().pipeline("world/barrier_neighbours");
        rec.dispatch_over(p, {{"classes", &t.classes}, {"neighbours", &t.neighbours}},
                          barrier_level_params(t, 0), glm::uvec3(t.resolution));
    }
    for (std::uint32_t k = 1; k <= t.sites.size(); ++k) {
        const shd::BarrierLevelParams params = barrier_level_params(t, k);
        const glm::uvec3 extent(params.level.y);
        gpu::Image& sites = *t.sites[k - 1];
        if (k == 1) {
            auto& p = rec.context().pipeline("world/barrier_reduce_seed");
            rec.dispatch_over(p, {{"classes", &t.classes}, {"sites", &sites}}, params, extent);
        } else {
            auto& p = rec.context().pipeline("world/barrier_reduce");
            rec.dispatch_over(p, {{"finer", t.sites[k - 2]}, {"sites", &sites}}, params, extent);
        }
    }
}

}  // namespace brume::world
