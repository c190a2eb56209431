// Detail noise generation on the CPU (src/assets/detail_noise.h): the shipped configuration
// (assets/noise/default.json, four channels of 3-octave Alligator / Curly-Alligator) at 64^3
// (the smallest its finest octave allows) and at its 128^3, on all cores (TBB). Reported, never
// asserted; part of `make bench`.
#include <benchmark/benchmark.h>

#include "assets/detail_noise.h"
#include "assets/noise_config.h"

namespace {

void BM_DetailNoiseGenerate(benchmark::State& state) {
    brume::assets::NoiseConfig config = brume::assets::load_noise_config(BRUME_NOISE_CONFIG);
    config.size = static_cast<std::uint32_t>(state.range(0));
    for (auto _ : state) {
        const auto volume = brume::assets::generate_detail_noise(config, {});
        benchmark::DoNotOptimize(volume.rgba.data());
    }
    const double texels = double(config.size) * config.size * config.size;
    state.counters["Mtexel/s"] =
        benchmark::Counter(texels * 1e-6 * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DetailNoiseGenerate)
    ->Arg(64)
    ->Arg(128)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// One texel-channel of each kind, on one core: the per-point cost of the shared maths.
void BM_DetailNoiseTexel(benchmark::State& state) {
    const brume::assets::NoiseConfig config = brume::assets::load_noise_config(BRUME_NOISE_CONFIG);
    const auto channel = static_cast<std::uint32_t>(state.range(0));
    int i = 0;
    for (auto _ : state) {
        const glm::ivec3 t(i & 127, (i >> 7) & 127, (i >> 14) & 127);
        benchmark::DoNotOptimize(brume::assets::detail_noise_texel(config, channel, t));
        ++i;
    }
    state.SetLabel(brume::assets::noise_kind_name(config.channels[channel].kind));
}
BENCHMARK(BM_DetailNoiseTexel)->Arg(0)->Arg(2)->Unit(benchmark::kNanosecond);

}  // namespace
