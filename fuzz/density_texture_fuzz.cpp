// libFuzzer target for fog volumes' density textures (src/scene/density_texture.h, over the
// PNG reader of src/io/image_io.h): any file is read as a flipbook of greyscale slices or
// refused with brume::Error naming the file. The first byte picks the slice count; the rest
// is the file. Seed corpus: fuzz/corpus/density_texture/ (a slice-count byte, then a PNG).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "brume/error.h"
#include "brume/scene.h"
#include "scene/density_texture.h"

namespace {

// A folder of this process's own, removed at exit.
struct InputFile {
    std::filesystem::path dir;
    std::string path;
    InputFile()
        : dir(std::filesystem::temp_directory_path() /
              ("brume-fuzz-density-" + std::to_string(::getpid()))),
          path((dir / "input.png").string()) {
        std::filesystem::create_directories(dir);
    }
    ~InputFile() {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
    }
};

const std::string& input_path() {
    static const InputFile file;
    return file.path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::uint32_t slices = data[0];
    {
        std::ofstream out(input_path(), std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
    }
    try {
        const auto t =
            brume::scene::load_density_texture(input_path(), slices, "fuzz.json: /media/volumes/0");
        const std::uint32_t side = brume::SceneLimits::max_density_texture_side;
        if (t->dims.z != slices || t->dims.x < 2 || t->dims.y < 2 || t->dims.x > side ||
            t->dims.y > side || t->texels.size() != std::size_t{t->dims.x} * t->dims.y * t->dims.z)
            std::abort();
    } catch (const brume::Error&) {
    }
    return 0;
}
