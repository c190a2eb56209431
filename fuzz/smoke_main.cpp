// The fuzz targets' smoke run, for the normal test suite (any compiler, no libFuzzer): feeds
// a target every file of its seed corpus, then a fixed number of deterministic mutations of
// them (bit flips, interesting bytes, insertions, deletions, copies, truncations; the same
// sequence on every run). A crash, an abort or an exception other than brume::Error fails
// the run.
//
//   fuzz_smoke_<name> CORPUS_DIR [MUTATIONS]
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

using Bytes = std::vector<std::uint8_t>;

void run_one(const Bytes& input) {
    LLVMFuzzerTestOneInput(input.data(), input.size());
}

Bytes mutate(Bytes b, std::mt19937_64& rng) {
    static constexpr std::uint8_t interesting[] = {0,   1,   2,   0x7f, 0x80, 0xff, 0xfe,
                                                   '0', '9', '-', '.',  'e',  '"',  '\\',
                                                   '[', ']', '{', '}',  ',',  ':',  ' '};
    auto pick = [&](std::size_t n) { return n == 0 ? 0 : std::size_t(rng() % n); };
    const int edits = 1 + int(rng() % 4);
    for (int e = 0; e < edits; ++e) {
        switch (rng() % 7) {
            case 0:  // flip a bit
                if (!b.empty()) b[pick(b.size())] ^= std::uint8_t(1u << (rng() % 8));
                break;
            case 1:  // an interesting byte
                if (!b.empty()) b[pick(b.size())] = interesting[pick(std::size(interesting))];
                break;
            case 2:  // insert a byte
                b.insert(b.begin() + std::ptrdiff_t(pick(b.size() + 1)), std::uint8_t(rng()));
                break;
            case 3:  // delete a run
                if (!b.empty()) {
                    const std::size_t at = pick(b.size());
                    const std::size_t n = std::min<std::size_t>(1 + pick(16), b.size() - at);
                    b.erase(b.begin() + std::ptrdiff_t(at), b.begin() + std::ptrdiff_t(at + n));
                }
                break;
            case 4:  // copy a run elsewhere
                if (!b.empty()) {
                    const std::size_t from = pick(b.size());
                    const std::size_t n = std::min<std::size_t>(1 + pick(64), b.size() - from);
                    const Bytes run(b.begin() + std::ptrdiff_t(from),
                                    b.begin() + std::ptrdiff_t(from + n));
                    b.insert(b.begin() + std::ptrdiff_t(pick(b.size() + 1)), run.begin(),
                             run.end());
                }
                break;
            case 5:  // truncate
                b.resize(pick(b.size() + 1));
                break;
            default:  // overwrite four bytes with a random 32-bit value (sizes, lengths)
                if (b.size() >= 4) {
                    const std::size_t at = pick(b.size() - 3);
                    const std::uint32_t v = std::uint32_t(rng());
                    for (int k = 0; k < 4; ++k) b[at + k] = std::uint8_t(v >> (8 * k));
                }
                break;
        }
    }
    return b;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2 || argc > 3) {
        std::fprintf(stderr, "usage: %s CORPUS_DIR [MUTATIONS]\n", argv[0]);
        return 2;
    }
    const std::filesystem::path corpus_dir = argv[1];
    const long mutations = argc == 3 ? std::strtol(argv[2], nullptr, 10) : 3000;
    if (mutations < 0 || mutations > 10000000) {
        std::fprintf(stderr, "error: MUTATIONS %s: must be in 0..10000000\n", argv[2]);
        return 2;
    }
    // A missing corpus folder is an empty corpus: the mutations start from nothing.
    std::vector<Bytes> corpus;
    std::error_code ec;
    if (std::filesystem::is_directory(corpus_dir, ec)) {
        std::vector<std::filesystem::path> files;
        for (const auto& e : std::filesystem::directory_iterator(corpus_dir))
            if (e.is_regular_file()) files.push_back(e.path());
        std::sort(files.begin(), files.end());  // the same order, so the same mutations
        for (const auto& f : files) {
            std::ifstream in(f, std::ios::binary);
            corpus.emplace_back(std::istreambuf_iterator<char>(in),
                                std::istreambuf_iterator<char>());
        }
    }
    const auto t0 = std::chrono::steady_clock::now();
    for (const Bytes& input : corpus) run_one(input);
    if (corpus.empty()) corpus.emplace_back();
    std::mt19937_64 rng(0x6272756d65ull);  // fixed: every run tries the same inputs
    for (long i = 0; i < mutations; ++i)
        run_one(mutate(corpus[std::size_t(rng() % corpus.size())], rng));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s: %zu seed inputs and %ld mutations in %.2f s, no crash\n", argv[0],
                corpus.size(), mutations, s);
    return 0;
}
