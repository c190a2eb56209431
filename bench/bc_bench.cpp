// Brume's block encoders against stb_dxt (Debian's libstb-dev, linked here as a baseline
// only, never in the library), side by side on the same data, one thread: encode speed
// (pixels/s, reported by Google Benchmark as items_per_second) and error (PSNR and the
// largest error, in 8-bit units for BC1 on RGB, BC3 on RGBA and BC4 / BC5 on [0,1] data x 255).
//
// Data: the fixed corpus of tests/compress/bc_corpus.h (8 photo-like 256x256 images for
// BC1; 64^3 noisy density and a sphere's signed distance, all slices, for BC4 / BC5), so the
// numbers here are the tests' numbers on more blocks.
//
//   brume_bc_bench [benchmark flags]   e.g. --benchmark_min_time=0.5
#include <cmath>
#include <cstring>
#include <vector>

#include <benchmark/benchmark.h>

#include "assets/block_encode.h"
#include "compress/bc_corpus.h"
#include "voxel/block_decode.h"

#define STB_DXT_IMPLEMENTATION
#define STB_DXT_STATIC
#include <stb/stb_dxt.h>

namespace {

using namespace brume;

// All 4x4 blocks of the images, RGBA8, 64 bytes each.
const std::vector<std::array<std::uint8_t, 64>>& image_blocks() {
    static const auto blocks = [] {
        std::vector<std::array<std::uint8_t, 64>> out;
        const int size = 256;
        for (int index = 0; index < test::corpus_image_count; ++index) {
            const auto image = test::photo_like_image(index, size, size);
            for (int by = 0; by < size / 4; ++by)
                for (int bx = 0; bx < size / 4; ++bx) {
                    std::array<std::uint8_t, 64> b;
                    for (int i = 0; i < 16; ++i)
                        std::memcpy(b.data() + 4 * i,
                                    image.data() + (std::size_t(by * 4 + i / 4) * size +
                                                    std::size_t(bx * 4 + i % 4)) *
                                                       4,
                                    4);
                    out.push_back(b);
                }
        }
        return out;
    }();
    return blocks;
}

// All 4x4 blocks of a volume's slices, quantised to 8 bits (stb_dxt's input): as floats in
// [0,1] and as bytes.
struct ScalarBlocks {
    std::vector<std::array<float, 16>> unit;
    std::vector<std::array<std::uint8_t, 16>> bytes;
};

const ScalarBlocks& volume_blocks(test::CorpusVolume kind) {
    static ScalarBlocks cache[3];
    ScalarBlocks& out = cache[int(kind)];
    if (!out.unit.empty()) return out;
    const int n = 64;
    const auto vol = test::corpus_volume(kind, n);
    for (int z = 0; z < n; ++z)
        for (int by = 0; by < n / 4; ++by)
            for (int bx = 0; bx < n / 4; ++bx) {
                std::array<float, 16> u;
                std::array<std::uint8_t, 16> b;
                test::corpus_block(vol.data() + std::size_t(z) * n * n, n, bx, by, u.data());
                for (int i = 0; i < 16; ++i) {
                    b[std::size_t(i)] = std::uint8_t(std::lround(u[std::size_t(i)] * 255.0f));
                    u[std::size_t(i)] = float(b[std::size_t(i)]) / 255.0f;
                }
                out.unit.push_back(u);
                out.bytes.push_back(b);
            }
    return out;
}

struct Error {
    double sum_sq = 0.0, max_abs = 0.0;
    std::uint64_t count = 0;
    void add(double d) {
        sum_sq += d * d;
        max_abs = std::max(max_abs, std::abs(d));
        ++count;
    }
    void report(benchmark::State& state) const {
        state.counters["PSNR_dB"] = 10.0 * std::log10(255.0 * 255.0 / (sum_sq / double(count)));
        state.counters["max_err"] = max_abs;
    }
};

// Encodes `count` blocks (encode(k) gives block k) for as long as the benchmark runs, 16
// texels each, and returns the last run's blocks for the error measurement.
template <class Block, class Encode>
std::vector<Block> timed_encode(benchmark::State& state, std::size_t count, const Encode& encode) {
    std::vector<Block> out(count);
    for (auto _ : state) {
        for (std::size_t k = 0; k < count; ++k) out[k] = encode(k);
        benchmark::DoNotOptimize(out.data());
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(count) * 16);
    return out;
}

// --- BC1 ---------------------------------------------------------------------------------

template <class Encode>
void bc1(benchmark::State& state, const Encode& encode) {
    const auto& blocks = image_blocks();
    const auto out = timed_encode<bc::Block8>(
        state, blocks.size(), [&](std::size_t k) { return encode(blocks[k].data()); });
    Error e;
    for (std::size_t k = 0; k < blocks.size(); ++k) {
        std::uint8_t d[64];
        bc::decode_bc1(out[k], d);
        for (int i = 0; i < 16; ++i)
            for (int c = 0; c < 3; ++c)
                e.add(double(d[4 * i + c]) - double(blocks[k][std::size_t(4 * i + c)]));
    }
    e.report(state);
}

void BM_Bc1_Brume(benchmark::State& state) {
    bc1(state, [](const std::uint8_t* rgba) { return bc::encode_bc1(rgba); });
}
void BM_Bc1_StbDxtHighQual(benchmark::State& state) {
    bc1(state, [](const std::uint8_t* rgba) {
        bc::Block8 b;
        stb_compress_dxt_block(b.data(), rgba, 0, STB_DXT_HIGHQUAL);
        return b;
    });
}
void BM_Bc1_StbDxtNormal(benchmark::State& state) {
    bc1(state, [](const std::uint8_t* rgba) {
        bc::Block8 b;
        stb_compress_dxt_block(b.data(), rgba, 0, STB_DXT_NORMAL);
        return b;
    });
}

// --- BC3: the images with an alpha channel (their green, smoothed: a mask-like ramp) -------

template <class Encode>
void bc3(benchmark::State& state, const Encode& encode) {
    static const auto blocks = [] {
        auto b = image_blocks();
        for (auto& block : b)
            for (int i = 0; i < 16; ++i) {
                const int x = i % 4, y = i / 4;
                block[std::size_t(4 * i + 3)] =
                    std::uint8_t((block[1] * (6 - x - y) + block[61] * (x + y)) / 6);
            }
        return b;
    }();
    const auto out = timed_encode<bc::Block16>(
        state, blocks.size(), [&](std::size_t k) { return encode(blocks[k].data()); });
    Error e;
    for (std::size_t k = 0; k < blocks.size(); ++k) {
        std::uint8_t d[64];
        bc::decode_bc3(out[k], d);
        for (int i = 0; i < 64; ++i) e.add(double(d[i]) - double(blocks[k][std::size_t(i)]));
    }
    e.report(state);
}

void BM_Bc3_Brume(benchmark::State& state) {
    bc3(state, [](const std::uint8_t* rgba) { return bc::encode_bc3(rgba); });
}
void BM_Bc3_StbDxtHighQual(benchmark::State& state) {
    bc3(state, [](const std::uint8_t* rgba) {
        bc::Block16 b;
        stb_compress_dxt_block(b.data(), rgba, 1, STB_DXT_HIGHQUAL);
        return b;
    });
}

// --- BC4 / BC5 ---------------------------------------------------------------------------

template <class Encode>
void bc4(benchmark::State& state, test::CorpusVolume kind, const Encode& encode) {
    const auto& blocks = volume_blocks(kind);
    const auto out = timed_encode<bc::Block8>(state, blocks.unit.size(),
                                              [&](std::size_t k) { return encode(blocks, k); });
    Error e;
    for (std::size_t k = 0; k < out.size(); ++k) {
        float d[16];
        bc::decode_bc4(out[k], d);
        for (int i = 0; i < 16; ++i)
            e.add((double(d[i]) - double(blocks.unit[k][std::size_t(i)])) * 255.0);
    }
    e.report(state);
}

bc::Block8 brume_bc4(const ScalarBlocks& b, std::size_t k) {
    return bc::encode_bc4(b.unit[k].data());
}
bc::Block8 brume_bc4_fast(const ScalarBlocks& b, std::size_t k) {
    return bc::encode_bc4(b.unit[k].data(), bc::Effort::fast);
}
bc::Block8 stb_bc4(const ScalarBlocks& b, std::size_t k) {
    bc::Block8 out;
    stb_compress_bc4_block(out.data(), b.bytes[k].data());
    return out;
}

void BM_Bc4_Brume_Density(benchmark::State& state) {
    bc4(state, test::CorpusVolume::noisy_density, brume_bc4);
}
void BM_Bc4_BrumeFast_Density(benchmark::State& state) {
    bc4(state, test::CorpusVolume::noisy_density, brume_bc4_fast);
}
void BM_Bc4_BrumeFast_Sdf(benchmark::State& state) {
    bc4(state, test::CorpusVolume::sphere_sdf, brume_bc4_fast);
}
void BM_Bc4_StbDxt_Density(benchmark::State& state) {
    bc4(state, test::CorpusVolume::noisy_density, stb_bc4);
}
void BM_Bc4_Brume_Sdf(benchmark::State& state) {
    bc4(state, test::CorpusVolume::sphere_sdf, brume_bc4);
}
void BM_Bc4_StbDxt_Sdf(benchmark::State& state) {
    bc4(state, test::CorpusVolume::sphere_sdf, stb_bc4);
}

// BC5: density in red, the sphere's distance in green.
template <class Encode>
void bc5(benchmark::State& state, const Encode& encode) {
    const auto& r = volume_blocks(test::CorpusVolume::noisy_density);
    const auto& g = volume_blocks(test::CorpusVolume::sphere_sdf);
    const auto out = timed_encode<bc::Block16>(state, r.unit.size(),
                                               [&](std::size_t k) { return encode(r, g, k); });
    Error e;
    for (std::size_t k = 0; k < out.size(); ++k) {
        float dr[16], dg[16];
        bc::decode_bc5(out[k], dr, dg);
        for (int i = 0; i < 16; ++i) {
            e.add((double(dr[i]) - double(r.unit[k][std::size_t(i)])) * 255.0);
            e.add((double(dg[i]) - double(g.unit[k][std::size_t(i)])) * 255.0);
        }
    }
    e.report(state);
}

void BM_Bc5_Brume(benchmark::State& state) {
    bc5(state, [](const ScalarBlocks& r, const ScalarBlocks& g, std::size_t k) {
        return bc::encode_bc5(r.unit[k].data(), g.unit[k].data());
    });
}
void BM_Bc5_BrumeFast(benchmark::State& state) {
    bc5(state, [](const ScalarBlocks& r, const ScalarBlocks& g, std::size_t k) {
        return bc::encode_bc5(r.unit[k].data(), g.unit[k].data(), bc::Effort::fast);
    });
}
void BM_Bc5_StbDxt(benchmark::State& state) {
    bc5(state, [](const ScalarBlocks& r, const ScalarBlocks& g, std::size_t k) {
        std::uint8_t rg[32];
        for (int i = 0; i < 16; ++i) {
            rg[2 * i] = r.bytes[k][std::size_t(i)];
            rg[2 * i + 1] = g.bytes[k][std::size_t(i)];
        }
        bc::Block16 out;
        stb_compress_bc5_block(out.data(), rg);
        return out;
    });
}

// --- BC1 scalar encoding (no stb_dxt counterpart) ---------------------------------------

void BM_Bc1Scalar_Brume_Sdf(benchmark::State& state) {
    const auto& blocks = volume_blocks(test::CorpusVolume::sphere_sdf);
    const bc::ScalarBound bound =
        state.range(0) != 0 ? bc::ScalarBound::at_most : bc::ScalarBound::nearest;
    // the scalar encoder is the slow one: a quarter of the slices keeps a run short
    const std::size_t count = blocks.unit.size() / 4;
    const auto out = timed_encode<bc::Block8>(state, count, [&](std::size_t k) {
        return bc::encode_bc1_scalar(blocks.unit[k].data(), bound);
    });
    double sum_sq = 0.0, max_abs = 0.0;
    for (std::size_t k = 0; k < count; ++k) {
        float d[16];
        bc::decode_bc1_scalar(out[k], d);
        for (int i = 0; i < 16; ++i) {
            const double diff = double(d[i]) - double(blocks.unit[k][std::size_t(i)]);
            sum_sq += diff * diff;
            max_abs = std::max(max_abs, std::abs(diff));
        }
    }
    state.counters["rms_unit"] = std::sqrt(sum_sq / double(count * 16));  // in units of [0,1]
    state.counters["max_unit"] = max_abs;
}

BENCHMARK(BM_Bc1_Brume)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Bc1_StbDxtHighQual)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Bc1_StbDxtNormal)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Bc3_Brume)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Bc3_StbDxtHighQual)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Bc4_Brume_Density)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Bc4_BrumeFast_Density)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Bc4_StbDxt_Density)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Bc4_Brume_Sdf)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Bc4_BrumeFast_Sdf)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Bc4_StbDxt_Sdf)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Bc5_Brume)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Bc5_BrumeFast)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Bc5_StbDxt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Bc1Scalar_Brume_Sdf)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
