// libFuzzer target for the scene parser (src/scene/scene_file.h): any text is parsed into a
// Scene or refused with brume::Error (whose message stays readable), never a crash, a hang
// or a huge allocation. Seed corpus: fuzz/corpus/scene/ (scene files).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "brume/error.h"
#include "scene/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        // Relative paths (heightmaps, density textures) resolve in a folder that holds none.
        const brume::Scene scene = brume::scene::parse_scene(text, "fuzz.json", "/nonexistent");
        if (scene.version != 1) std::abort();
    } catch (const brume::Error& e) {
        // Keys, pointers and tokens are cut in messages: no message echoes megabytes.
        if (std::string(e.what()).size() > 16384) std::abort();
    }
    return 0;
}
