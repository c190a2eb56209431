// CPU benchmarks of hostile input and outputs (Google Benchmark, the "cpu" group of
// brume_bench): the parse time of the worst scene text under the size limit and of the
// largest legitimate one, and what writing files whole or not at all (io/atomic_file.h)
// costs against writing them in place.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <benchmark/benchmark.h>

#include "brume/error.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "scene/scene_file.h"

namespace {

namespace fs = std::filesystem;

// Arrays of 65536 empty objects inside one array, to the size limit: no single array passes
// its limit, so only the count of values (k_max_json_values) stops the parser.
const std::string& worst_scene_text() {
    static const std::string text = [] {
        std::string inner = "[{}";
        for (std::size_t i = 1; i < brume::scene::k_max_json_array_elements; ++i) inner += ",{}";
        inner += "]";
        std::string s = R"({"brume_scene": 1, "x": [)";
        while (s.size() + inner.size() + 3 <= brume::scene::k_max_scene_file_bytes)
            s += (s.back() == '[' ? "" : ",") + inner;
        return s + "]}";
    }();
    return text;
}

// The largest legitimate scene: a camera path of k_max_camera_keys keys.
const std::string& longest_camera_path() {
    static const std::string text = [] {
        std::string s = R"({"brume_scene": 1, "camera": {"path": [)";
        for (std::size_t i = 0; i < brume::scene::k_max_camera_keys; ++i)
            s += std::string(i ? "," : "") + R"({"time": )" + std::to_string(i) +
                 R"(, "position": [0, 1, 2], "target": [0, 1, -10], "fov": 60})";
        return s + "]}}";
    }();
    return text;
}

void BM_ParseWorstSceneUnderTheSizeLimit(benchmark::State& state) {
    const std::string& text = worst_scene_text();
    for (auto _ : state) {
        try {
            brume::scene::parse_scene(text, "worst.json", "");
        } catch (const brume::Error&) {
            // Refused: more values than any scene has.
        }
    }
    state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(text.size()));
}
BENCHMARK(BM_ParseWorstSceneUnderTheSizeLimit)->Unit(benchmark::kMillisecond);

void BM_ParseLongestCameraPath(benchmark::State& state) {
    const std::string& text = longest_camera_path();
    for (auto _ : state) benchmark::DoNotOptimize(brume::scene::parse_scene(text, "p.json", ""));
    state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(text.size()));
}
BENCHMARK(BM_ParseLongestCameraPath)->Unit(benchmark::kMillisecond);

fs::path bench_dir() {
    static const fs::path dir = [] {
        const fs::path d =
            fs::temp_directory_path() / ("brume-bench-" + std::to_string(::getpid()));
        fs::create_directories(d);
        return d;
    }();
    return dir;
}

// A text file of range(0) bytes: in place (truncate and write) against whole-or-nothing
// (a temporary, then rename).
void BM_WriteTextInPlace(benchmark::State& state) {
    const std::string text(std::size_t(state.range(0)), 'x');
    const std::string path = (bench_dir() / "in_place.txt").string();
    for (auto _ : state) {
        std::ofstream os(path, std::ios::binary | std::ios::trunc);
        os.write(text.data(), std::streamsize(text.size()));
    }
}
BENCHMARK(BM_WriteTextInPlace)->Arg(1 << 10)->Arg(1 << 20)->Unit(benchmark::kMicrosecond);

void BM_WriteTextAtomically(benchmark::State& state) {
    const std::string text(std::size_t(state.range(0)), 'x');
    const std::string path = (bench_dir() / "atomic.txt").string();
    for (auto _ : state) brume::io::write_text_file(path, text);
}
BENCHMARK(BM_WriteTextAtomically)->Arg(1 << 10)->Arg(1 << 20)->Unit(benchmark::kMicrosecond);

// The render's own outputs at 480x270, written whole or not at all.
void BM_WriteBeautyPng(benchmark::State& state) {
    brume::io::ImageRGBA8 image;
    image.width = 480;
    image.height = 270;
    image.pixels.resize(std::size_t(480) * 270 * 4);
    for (std::size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = std::uint8_t(i * 7);
    const std::string path = (bench_dir() / "beauty.png").string();
    for (auto _ : state) brume::io::write_png(path, image);
}
BENCHMARK(BM_WriteBeautyPng)->Unit(benchmark::kMicrosecond);

void BM_WriteBeautyExr(benchmark::State& state) {
    brume::io::ImageRGBA32F image;
    image.width = 480;
    image.height = 270;
    image.pixels.resize(std::size_t(480) * 270 * 4);
    for (std::size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = float(i % 97) * 0.1f;
    const std::string path = (bench_dir() / "beauty.exr").string();
    for (auto _ : state)
        brume::io::write_exr(path, image, brume::io::ExrChannels::rgb,
                             brume::io::ExrPixelType::float32);
}
BENCHMARK(BM_WriteBeautyExr)->Unit(benchmark::kMicrosecond);

}  // namespace
