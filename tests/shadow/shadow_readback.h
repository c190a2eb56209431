// The shadow volume's optical depth read back, one float per voxel, x fastest.
#pragma once

#include <vector>

#include "gpu/context_state.h"
#include "io/gpu_readback.h"

namespace brume::test {

inline std::vector<float> read_optical_depths(gpu::Context& ctx, gpu::Image& image) {
    const std::size_t n =
        std::size_t(image.desc().width) * image.desc().height * image.desc().depth;
    const std::vector<float> rgba =
        io::decode_texels(image.desc().format, gpu::readback_image(ctx, image), n);
    std::vector<float> r(n);
    for (std::size_t i = 0; i < n; ++i) r[i] = rgba[i * 4];
    return r;
}

}  // namespace brume::test
