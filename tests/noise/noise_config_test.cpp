// The detail noise configuration (docs/detail_noise.md): the shipped default, defaults of
// optional keys, and every refusal with its exact message (file, JSON pointer, reason).
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "assets/detail_noise.h"
#include "assets/noise_config.h"
#include "support/test_files.h"

namespace brume {
namespace {

using assets::NoiseKind;
using assets::parse_noise_config;
using test::error_message_of;

// A valid configuration with `channel0` as its first channel.
std::string with_channel0(const std::string& channel0, const std::string& top = "") {
    return "{" + top + R"("channels": [)" + channel0 + R"(,
        {"kind": "alligator", "frequency": 8},
        {"kind": "curly_alligator", "frequency": 4},
        {"kind": "curly_alligator", "frequency": 8}]})";
}

std::string refusal(const std::string& text) {
    return error_message_of([&] { parse_noise_config(text, "noise.json"); });
}

TEST(NoiseConfig, ShippedDefaultIsTheTalksTexture) {
    // 128^3, four channels: low and high frequency Alligator, low and high Curly-Alligator.
    const assets::NoiseConfig c =
        assets::load_noise_config(BRUME_SOURCE_DIR "/assets/noise/default.json");
    EXPECT_EQ(c.size, 128u);
    EXPECT_EQ(c.channels[0].kind, NoiseKind::alligator);
    EXPECT_EQ(c.channels[1].kind, NoiseKind::alligator);
    EXPECT_EQ(c.channels[2].kind, NoiseKind::curly_alligator);
    EXPECT_EQ(c.channels[3].kind, NoiseKind::curly_alligator);
    EXPECT_LT(c.channels[0].frequency, c.channels[1].frequency);
    EXPECT_LT(c.channels[2].frequency, c.channels[3].frequency);
}

TEST(NoiseConfig, OptionalKeysTakeTheirDocumentedDefaults) {
    const assets::NoiseConfig c =
        parse_noise_config(with_channel0(R"({"kind": "alligator", "frequency": 4})"), "n.json");
    EXPECT_EQ(c.size, 128u);
    EXPECT_EQ(c.seed, 0u);
    EXPECT_EQ(c.channels[0].octaves, 3u);
    EXPECT_EQ(c.channels[0].lacunarity, 2u);
    EXPECT_EQ(c.channels[0].gain, 0.5f);
    EXPECT_EQ(c.channels[0].curl_strength, 0.0f);
    EXPECT_EQ(c.channels[2].curl_strength, 1.0f);  // curly_alligator's default
    EXPECT_EQ(c.channels[0].remap_lo, 0.0f);
    EXPECT_EQ(c.channels[0].remap_hi, 1.0f);
    const assets::NoiseConfig d = parse_noise_config(
        with_channel0(R"({"kind": "curly_alligator", "frequency": 2, "octaves": 2,
                          "lacunarity": 3, "gain": 0.25, "curl_strength": 0.5,
                          "remap": [0.1, 0.6]})",
                      R"("size": 64, "seed": 4294967295, )"),
        "n.json");
    EXPECT_EQ(d.size, 64u);
    EXPECT_EQ(d.seed, 4294967295u);
    EXPECT_EQ(d.channels[0].lacunarity, 3u);
    EXPECT_EQ(d.channels[0].gain, 0.25f);
    EXPECT_EQ(d.channels[0].curl_strength, 0.5f);
    EXPECT_EQ(d.channels[0].remap_lo, 0.1f);
    EXPECT_EQ(d.channels[0].remap_hi, 0.6f);
}

TEST(NoiseConfig, RefusesUnknownKeys) {
    EXPECT_EQ(refusal(with_channel0(R"({"kind": "alligator", "frequency": 4, "octave": 2})")),
              "noise.json: /channels/0/octave: unknown key \"octave\" (did you mean \"octaves\"?)");
    EXPECT_EQ(
        refusal(with_channel0(R"({"kind": "alligator", "frequency": 4})", R"("colour": 1, )")),
        "noise.json: /colour: unknown key \"colour\"; expected one of: size, seed, channels");
    EXPECT_EQ(refusal(with_channel0(R"({"kind": "aligator", "frequency": 4})")),
              "noise.json: /channels/0/kind: unknown noise kind \"aligator\" (did you mean "
              "\"alligator\"?)");
}

TEST(NoiseConfig, RefusesOutOfRangeValues) {
    EXPECT_EQ(
        refusal(with_channel0(R"({"kind": "alligator", "frequency": 4})", R"("size": 512, )")),
        "noise.json: /size: must be an integer <= 256 (got 512)");
    EXPECT_EQ(refusal(with_channel0(R"({"kind": "alligator", "frequency": 4})", R"("size": 2, )")),
              "noise.json: /size: must be an integer >= 4 (got 2)");
    EXPECT_EQ(refusal(with_channel0(R"({"kind": "alligator", "frequency": 4})", R"("seed": -1, )")),
              "noise.json: /seed: must be an integer >= 0 (got -1)");
    EXPECT_EQ(refusal(with_channel0(R"({"kind": "alligator", "frequency": 4.5})")),
              "noise.json: /channels/0/frequency: must be an integer (got 4.5)");
    EXPECT_EQ(refusal(with_channel0(R"({"kind": "alligator", "frequency": 0})")),
              "noise.json: /channels/0/frequency: must be an integer >= 1 (got 0)");
    EXPECT_EQ(refusal(with_channel0(R"({"kind": "alligator", "frequency": 4, "octaves": 9})")),
              "noise.json: /channels/0/octaves: must be an integer <= 8 (got 9)");
    EXPECT_EQ(refusal(with_channel0(R"({"kind": "alligator", "frequency": 4, "lacunarity": 1})")),
              "noise.json: /channels/0/lacunarity: must be an integer >= 2 (got 1)");
    EXPECT_EQ(refusal(with_channel0(R"({"kind": "alligator", "frequency": 4, "gain": 0})")),
              "noise.json: /channels/0/gain: must be a number > 0 (got 0)");
    EXPECT_EQ(refusal(with_channel0(R"({"kind": "alligator", "frequency": 4, "gain": 1.5})")),
              "noise.json: /channels/0/gain: must be a number <= 1 (got 1.5)");
    EXPECT_EQ(refusal(with_channel0(R"({"kind": "curly_alligator", "frequency": 4,
                                        "curl_strength": 5})")),
              "noise.json: /channels/0/curl_strength: must be a number <= 4 (got 5)");
    EXPECT_EQ(refusal(with_channel0(R"({"kind": "alligator", "frequency": 4,
                                        "remap": [0.5, 0.5]})")),
              "noise.json: /channels/0/remap: hi (0.5) must exceed lo (0.5) by at least 1/1024");
    EXPECT_EQ(refusal(with_channel0(R"({"kind": "alligator", "frequency": 4, "remap": [0, 2]})")),
              "noise.json: /channels/0/remap/1: must be a number <= 1 (got 2)");
    EXPECT_EQ(refusal(with_channel0(R"({"kind": "alligator", "frequency": 4, "remap": 1})")),
              "noise.json: /channels/0/remap: must be an array of 2 numbers [lo, hi] (got 1)");
}

TEST(NoiseConfig, RefusesInconsistentChannels) {
    // The finest octave must keep two texels per cell.
    EXPECT_EQ(refusal(with_channel0(R"({"kind": "alligator", "frequency": 8, "octaves": 4})",
                                    R"("size": 64, )")),
              "noise.json: /channels/0/octaves: the finest octave has 8 x 2^3 = 64 cells per "
              "period, more than size / 2 = 32 (a cell under 2 texels aliases)");
    EXPECT_EQ(refusal(with_channel0(R"({"kind": "alligator", "frequency": 4,
                                        "curl_strength": 1})")),
              "noise.json: /channels/0/curl_strength: only a curly_alligator channel is "
              "curl-warped (this one is alligator)");
}

TEST(NoiseConfig, RefusesMalformedDocuments) {
    EXPECT_EQ(refusal(R"({"channels": []})"),
              "noise.json: /channels: must be an array of 4 channel objects (R, G, B, A) (got an "
              "array of 0 elements)");
    EXPECT_EQ(refusal(R"({"size": 64})"),
              "noise.json: /channels: required key is missing: an array of 4 channel objects "
              "(R, G, B, A)");
    EXPECT_EQ(refusal(with_channel0(R"({"frequency": 4})")),
              "noise.json: /channels/0/kind: required key is missing: alligator or "
              "curly_alligator");
    EXPECT_EQ(refusal(with_channel0(R"({"kind": "alligator"})")),
              "noise.json: /channels/0/frequency: required key is missing: cells per period, an "
              "integer");
    EXPECT_EQ(refusal(with_channel0(R"({"kind": "alligator", "frequency": 4, "frequency": 5})")),
              "noise.json: /channels/0/frequency: duplicate key \"frequency\"");
    EXPECT_EQ(refusal("{\"size\": 64,\n \"seed\" 1}"),
              "noise.json: line 2, column 9: invalid JSON: syntax error while parsing object "
              "separator - unexpected number literal; expected ':'");
    EXPECT_EQ(refusal("[1, 2]"), "noise.json: must be an object (got an array of 2 elements)");
    EXPECT_EQ(refusal(with_channel0("7")), "noise.json: /channels/0: must be an object (got 7)");
}

TEST(NoiseConfig, ConfigurationsBuiltInCodeAreCheckedToo) {
    // The generator checks what it is given by the same rules as the file (no NaN from zero
    // octaves, no huge allocation from a huge size).
    assets::NoiseConfig c;
    c.channels[2].octaves = 0;
    EXPECT_EQ(error_message_of([&] { assets::generate_detail_noise(c, {}); }),
              "detail noise: channels[2].octaves: 0 is outside [1, 8]");
    c = {};
    c.size = 100000;
    EXPECT_EQ(error_message_of([&] { assets::generate_detail_noise(c, {}); }),
              "detail noise: size: 100000 is outside [4, 256]");
    c = {};
    c.channels[1].gain = 0.0f;
    EXPECT_EQ(error_message_of([&] { assets::validate_noise_config(c); }),
              "detail noise: channels[1].gain: 0 is outside (0, 1]");
    c = {};
    c.channels[3].frequency = 64;
    EXPECT_EQ(error_message_of([&] { assets::validate_noise_config(c); }),
              "detail noise: channels[3].octaves: the finest octave has 256 cells per period, "
              "more than size / 2 = 64");
    EXPECT_NO_THROW(assets::validate_noise_config(assets::NoiseConfig{}));
}

TEST(NoiseConfig, RefusesMissingAndOversizedFiles) {
    test::TempDir dir("noise_config");
    EXPECT_EQ(error_message_of([&] { assets::load_noise_config(dir.file("none.json")); }),
              dir.file("none.json") + ": no such file (a detail noise configuration, JSON)");
    const std::string big = dir.file("big.json");
    std::ofstream(big) << std::string(assets::NoiseLimits::max_file_bytes + 1, ' ');
    EXPECT_EQ(error_message_of([&] { assets::load_noise_config(big); }),
              big + ": 1048577 bytes; a noise configuration is at most 1048576 bytes");
}

}  // namespace
}  // namespace brume
