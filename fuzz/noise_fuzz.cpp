// libFuzzer target for the KTX2 reader of the detail noise (src/voxel/ktx2.h): any input is
// either refused with brume::Error or decoded into texels that are exactly the file's level,
// sized by its header. Seed corpus: fuzz/corpus/noise/.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "brume/error.h"
#include "voxel/ktx2.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        const brume::voxel::Rgba8Volume v =
            brume::voxel::decode_ktx2(std::span<const std::uint8_t>(data, size), "input.ktx2");
        const std::size_t expected = std::size_t{v.width} * v.height * v.depth * 4;
        if (v.texels.size() != expected || v.texels.size() > size) std::abort();
        // The texels are the file's last bytes (the one level follows the metadata).
        for (std::size_t i = 0; i < v.texels.size(); ++i)
            if (v.texels[i] != data[size - v.texels.size() + i]) std::abort();
        // What was read writes and reads back the same.
        const auto again = brume::voxel::encode_ktx2(v);
        if (brume::voxel::decode_ktx2(again, "re-encoded.ktx2").texels != v.texels) std::abort();
    } catch (const brume::Error&) {
        // Refused, with a message: the expected outcome for most inputs.
    }
    return 0;
}
