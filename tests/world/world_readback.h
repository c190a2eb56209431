// The world volume's layers read back from a WorldAtlas and decoded, as the CPU's field
// (world/world_volume_field.h): what the tests compare the GPU's readers against.
#pragma once

#include <cstring>
#include <vector>

#include "gpu/recorder.h"
#include "support/gpu_fixture.h"
#include "world/world_atlas.h"
#include "world/world_volume_field.h"

namespace brume::test {

// The blocks of a BC image, read back whole.
inline std::vector<std::uint8_t> read_blocks(gpu::Context& ctx, gpu::Image& image,
                                             std::uint32_t bytes_per_block) {
    const auto& d = image.desc();
    const std::uint64_t bytes =
        std::uint64_t(d.width / 4) * (d.height / 4) * d.depth * bytes_per_block;
    gpu::Buffer out =
        gpu::Buffer::create(ctx, "world blocks readback", bytes, 0, gpu::MemoryUse::readback);
    submit_and_wait([&](VkCommandBuffer cmd) {
        gpu::Recorder rec(ctx, cmd);
        rec.copy_image_to_buffer(image, out);
        rec.make_host_visible(out);
    });
    std::vector<std::uint8_t> v(bytes);
    std::memcpy(v.data(), out.mapped(), bytes);
    return v;
}

// The field the atlas holds now, through `indirection` (the CPU side's, one texel a cell).
inline world::WorldVolumeField read_world_field(gpu::Context& ctx, world::WorldAtlas& atlas,
                                                std::vector<std::uint16_t> indirection) {
    return world::WorldVolumeField(
        atlas.constants(), std::move(indirection),
        world::decode_world_layers(atlas.atlas_tiles(), read_blocks(ctx, atlas.distance_layer(), 8),
                                   read_blocks(ctx, atlas.density_layer(), 16),
                                   read_blocks(ctx, atlas.material_layer(), 16)));
}

}  // namespace brume::test
