// libFuzzer target for the PNG heightmap reader (src/scene/terrain.h): any file is read as a
// 16-bit greyscale heightfield spanning the scene's height range, or refused with
// brume::Error naming the file. Seed corpus: fuzz/corpus/heightmap/ (small PNGs).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "brume/error.h"
#include "fuzz_input_file.h"
#include "scene/terrain.h"

namespace {

const brume::fuzz::InputFile& input() {
    static const brume::fuzz::InputFile file("heightmap", "input.png");
    return file;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    brume::TerrainDesc desc;
    desc.enabled = true;
    desc.heightmap = input().write(data, size);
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
