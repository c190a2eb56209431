// Hostile scene text: the worst files under the size limit parse or are refused in time
// linear in their size, and every message stays readable.
#include <chrono>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scene/scene_file.h"
#include "support/test_files.h"

namespace brume::scene {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string parse_error(const std::string& json) {
    return test::error_message_of([&] { parse_scene(json, "scene.json", ""); });
}

// Repeats `item` (comma-separated) inside `open` ... `close` until the text is as long as
// the size limit allows.
std::string fill(const std::string& open, const std::string& item, const std::string& close) {
    std::string s = open;
    const std::size_t room = k_max_scene_file_bytes - close.size();
    bool first = true;
    while (s.size() + item.size() + 1 <= room) {
        if (!first) s += ',';
        s += item;
        first = false;
    }
    return s + close;
}

// Arrays of at most k_max_json_array_elements elements each, nested one level, so that no
// single array passes its limit and only the count of values stops the parser.
std::string nested(const std::string& item) {
    std::string inner = "[" + item;
    for (std::size_t i = 1; i < k_max_json_array_elements; ++i) inner += "," + item;
    inner += "]";
    return fill(R"({"brume_scene": 1, "x": [)", inner, "]}");
}

struct Worst {
    const char* name;
    std::string text;
    const char* expect;  // part of the message
};

std::vector<Worst> worst_cases() {
    std::string key_object = R"({"brume_scene": 1, "x": {)";
    for (std::size_t i = 0; key_object.size() < k_max_scene_file_bytes - 32; ++i)
        key_object += (i ? ",\"" : "\"") + std::to_string(i) + "\":0";
    key_object += "}}";
    return {
        {"a million empty objects in one array", fill(R"({"brume_scene": 1, "x": [)", "{}", "]}"),
         "/x: has more than 65536 elements"},
        {"empty objects in arrays of arrays", nested("{}"), "more than 1048576 JSON values"},
        {"empty arrays in arrays of arrays", nested("[]"), "more than 1048576 JSON values"},
        {"numbers in arrays of arrays", nested("0"), "more than 1048576 JSON values"},
        {"an object of a million keys", key_object, "more than 1048576 JSON values"},
        {"200,000 lights",
         fill(R"({"brume_scene": 1, "lights": [)", R"({"type": "point", "position": [0, 1, 0]})",
              "]}"),
         "/lights: has more than 1024 lights"},
        {"a 16 MB string",
         R"({"brume_scene": 1, "x": ")" + std::string(k_max_scene_file_bytes - 32, 'a') + "\"}",
         "/x: unknown key"},
        {"nesting at the limit, repeated",
         fill(R"({"brume_scene": 1, "x": [)", std::string(60, '[') + std::string(60, ']'), "]}"),
         "more than 1048576 JSON values"},
    };
}

// Each worst case under k_max_scene_file_bytes is refused, with the reason, within 5 s.
// Measured on the 2-core machine (Release, shared with other builds): 0.003-0.53 s each,
// the slowest the object of a million keys (a map insertion per key); before the parser
// was linear a million empty objects took over 90 s. 5 s is ~10x the slowest: room for a
// loaded machine and a sanitizer build, and still seconds, not minutes.
TEST(SceneHostile, WorstFilesUnderTheSizeLimitAreRefusedInSeconds) {
    for (const Worst& w : worst_cases()) {
        ASSERT_LE(w.text.size(), k_max_scene_file_bytes) << w.name;
        const auto t0 = std::chrono::steady_clock::now();
        const std::string message = parse_error(w.text);
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        EXPECT_THAT(message, HasSubstr(w.expect)) << w.name;
        EXPECT_LT(message.size(), 600u) << w.name;
        EXPECT_LT(s, 5.0) << w.name;
        std::printf("%-40s %8.1f MB  %6.3f s\n", w.name, double(w.text.size()) / 1e6, s);
    }
}

// The largest legitimate file, a camera path of k_max_camera_keys keys, parses within 5 s
// (measured 0.28-0.6 s) and is accepted.
TEST(SceneHostile, TheLongestCameraPathParses) {
    std::string json = R"({"brume_scene": 1, "camera": {"path": [)";
    for (std::size_t i = 0; i < k_max_camera_keys; ++i)
        json += std::string(i ? "," : "") + R"({"time": )" + std::to_string(i) +
                R"(, "position": [0, 1, 2], "target": [0, 1, -10], "fov": 60})";
    json += "]}}";
    ASSERT_LE(json.size(), k_max_scene_file_bytes);
    const auto t0 = std::chrono::steady_clock::now();
    const Scene scene = parse_scene(json, "path.json", "");
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(scene.camera.path.size(), k_max_camera_keys);
    EXPECT_LT(s, 5.0);
    std::printf("camera path of %zu keys, %.1f MB: %.3f s\n", k_max_camera_keys,
                double(json.size()) / 1e6, s);
}

TEST(SceneHostile, TrailingBytesAfterANulAreRefused) {
    std::string json = R"({"brume_scene": 1})";
    json += '\0';
    json += "anything";
    EXPECT_EQ(parse_error(json),
              "scene.json: line 1, column 19: invalid JSON: a NUL byte (byte offset 18); JSON "
              "text never contains one");
    EXPECT_THAT(parse_error(R"({"brume_scene": 1} ])"),
                AllOf(StartsWith("scene.json: line 1, column 20: invalid JSON: syntax error"),
                      HasSubstr("expected end of input")));
}

// Keys, pointers and the parser's last token are cut to 64 characters in messages.
TEST(SceneHostile, MessagesStayReadable) {
    const std::string key(10u << 20, 'k');
    const std::string cut = std::string(64, 'k') + "...";
    EXPECT_THAT(parse_error(R"({"brume_scene": 1, ")" + key + R"(": 1})"),
                AllOf(StartsWith("scene.json: /" + cut + ": unknown key \"" + cut + "\";"),
                      HasSubstr("expected one of: $schema, brume_scene")));
    EXPECT_LT(parse_error(R"({"brume_scene": 1, ")" + key + R"(": 1})").size(), 400u);
    // An unterminated string: the parser's "last read" is the rest of the file.
    const std::string open = parse_error(R"({"brume_scene": 1, "x": ")" + key);
    EXPECT_THAT(open, AllOf(StartsWith("scene.json: line 1, column "),
                            HasSubstr("missing closing quote; last read: '\"" +
                                      std::string(63, 'k') + "...'")));
    EXPECT_LT(open.size(), 400u);
    // A duplicate key of megabytes.
    EXPECT_LT(parse_error(R"({"brume_scene": 1, ")" + key + R"(": 1, ")" + key + R"(": 2})").size(),
              400u);
    // A path of megabytes.
    const std::string path_error = parse_error(
        R"({"brume_scene": 1, "geometry": {"terrain": {"heightmap": ")" + key + R"("}}})");
    EXPECT_THAT(path_error,
                StartsWith("scene.json: /geometry/terrain/heightmap: is a path of 10485760 bytes; "
                           "at most 4096 are allowed (\"" +
                           std::string(64, 'k') + "...\")"));
}

}  // namespace
}  // namespace brume::scene

namespace brume::scene {
namespace {

// Pointers inside arrays name the element being parsed: in an outer array that is the one
// holding the container being read, in the innermost the value itself.
TEST(SceneHostile, PointersInsideArraysNameTheElement) {
    const auto error = [](const std::string& json) {
        return test::error_message_of([&] { parse_scene(json, "scene.json", ""); });
    };
    EXPECT_THAT(error(R"({"brume_scene": 1, "lights": [{"type": "point"}, {"a": 1, "a": 2}]})"),
                ::testing::HasSubstr("scene.json: /lights/1/a: duplicate key"));
    EXPECT_THAT(error(R"({"brume_scene": 1, "x": [0, [1e400]]})"),
                ::testing::HasSubstr("scene.json: /x/1/0: number"));
    EXPECT_THAT(error(R"({"brume_scene": 1, "x": [[0], [1, 2, 1e400]]})"),
                ::testing::HasSubstr("scene.json: /x/1/2: number"));
}

}  // namespace
}  // namespace brume::scene
