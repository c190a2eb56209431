// libFuzzer target for the .brumefog reader (src/voxel/fog_model_file.h): any bytes must be
// read or refused with brume::Error, never crash, hang or allocate hugely. A valid file
// also decodes: its field is built and sampled.
#include <cstddef>
#include <cstdint>
#include <string>

#include "brume/error.h"
#include "voxel/fog_model_field.h"
#include "voxel/fog_model_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        auto file = brume::voxel::FogModelFile::from_bytes(
            "fuzz.brumefog", std::string(reinterpret_cast<const char*>(data), size));
        const brume::voxel::FogModelField field(file);
        (void)field.sample_lattice(glm::dvec3(7.5));
    } catch (const brume::Error&) {
    }
    return 0;
}
