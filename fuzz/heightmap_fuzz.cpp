// libFuzzer target for the PNG heightmap reader (src/scene/terrain.h): any file is read as a
// 16-bit greyscale heightfield spanning the scene's height range, or refused with
// brume::Error naming the file. Seed corpus: fuzz/corpus/heightmap/ (small PNGs).
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "brume/error.h"
#include "scene/terrain.h"

namespace {

// The reader takes a path: each input is written to a file in a folder of this process's
// own, removed at exit.
struct InputFile {
    std::filesystem::path dir;
    std::string path;
    InputFile()
        : dir(std::filesystem::temp_directory_path() /
              ("brume-fuzz-heightmap-" + std::to_string(::getpid()))),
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
    {
        std::ofstream out(input_path(), std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    }
    brume::TerrainDesc desc;
    desc.enabled = true;
    desc.heightmap = input_path();
    desc.metres_per_texel = 1.0f;
    desc.height_min_m = -2.0f;
    desc.height_max_m = 10.0f;
    try {
        const brume::scene::Heightfield hf = brume::scene::build_heightfield(desc, "", "fuzz.json");
        if (hf.width < 2 || hf.height < 2 ||
            hf.heights_m.size() != std::size_t{hf.width} * hf.height)
            std::abort();
        for (float h : hf.heights_m)
            if (!(h >= desc.height_min_m && h <= desc.height_max_m)) std::abort();
        if (!std::isfinite(hf.max_slope)) std::abort();
    } catch (const brume::Error&) {
    }
    return 0;
}
