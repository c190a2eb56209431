// libFuzzer target for fog volumes' density textures (src/scene/density_texture.h, over the
// PNG reader of src/io/image_io.h): any file is read as a flipbook of greyscale slices or
// refused with brume::Error naming the file. The first byte picks the slice count; the rest
// is the file. Seed corpus: fuzz/corpus/density_texture/ (a slice-count byte, then a PNG).

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "brume/error.h"
#include "fuzz_input_file.h"
#include "brume/scene.h"
#include "scene/density_texture.h"

namespace {

const brume::fuzz::InputFile& input() {
    static const brume::fuzz::InputFile file("density", "input.png");
    return file;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::uint32_t slices = data[0];
    const std::string& path = input().write(data + 1, size - 1);
    try {
        const auto t =
            brume::scene::load_density_texture(path, slices, "fuzz.json: /media/volumes/0");
        const std::uint32_t side = brume::SceneLimits::max_density_texture_side;
        if (t->dims.z != slices || t->dims.x < 2 || t->dims.y < 2 || t->dims.x > side ||
            t->dims.y > side || t->texels.size() != std::size_t{t->dims.x} * t->dims.y * t->dims.z)
            std::abort();
    } catch (const brume::Error&) {
    }
    return 0;
}
