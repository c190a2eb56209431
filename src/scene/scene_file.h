// Brume scene files: versioned JSON ({"brume_scene": 1, ...}) parsed into brume::Scene.
// The format, key by key, is docs/scene-format.md; docs/scene.schema.json is the same
// format as a JSON Schema for editors.
//
// Parsing is strict because a typo that silently falls back to a default costs a render:
// unknown keys, wrong types, non-finite or out-of-range numbers, duplicate keys and
// oversized arrays are all refused with a brume::Error whose message reads
//     <file>: <JSON pointer>: <reason>
// e.g. "scene.json: /lights/3/intensity: must be a finite number >= 0 (got -1)".
// Malformed JSON reads "<file>: line L, column C: invalid JSON: <parser's reason>".
// Every size limit (brume::SceneLimits) is checked before the array it bounds is walked.
#pragma once

#include <cstddef>
#include <string>

#include "brume/scene.h"
#include "brume/scene_keys.h"  // k_max_camera_keys and the format's other limits

namespace brume::scene {

// Scene files larger than this are refused before they are read: the DOM of a JSON file
// costs several times its size in memory, and no legitimate scene comes close.
inline constexpr std::size_t k_max_scene_file_bytes = 16u << 20;
// Objects and arrays nested deeper than this are refused (the format itself needs 5).
inline constexpr int k_max_json_depth = 64;
// No array may be longer than the longest the format has (a camera path's keys), and the
// whole text may hold at most k_max_json_values values: a camera path of k_max_camera_keys
// keys is 11 values a key (720,896), every other section at its limits ~150,000 more.
// Both are enforced while parsing, so the worst text under k_max_scene_file_bytes costs
// time linear in its size and a bounded DOM (measured in scene_file_test.cpp).
inline constexpr std::size_t k_max_json_array_elements = k_max_camera_keys;
inline constexpr std::size_t k_max_json_values = std::size_t{1} << 20;

// Reads and parses a scene file. Relative paths inside it (the terrain heightmap) resolve
// against the file's folder. Errors name `path` as given.
Scene load_scene_file(const std::string& path);

// Parses scene JSON text. `source_name` is used in error messages and stored in
// Scene::source; `base_dir` is stored in Scene::base_dir and is where relative paths in
// the file resolve (empty: the current directory).
Scene parse_scene(const std::string& json_text, const std::string& source_name,
                  const std::string& base_dir);

// The embedded default scene (scenes/default.json, built into the library), parsed with
// source "<default>".
Scene default_scene();

// The text of scenes/default.json as embedded at build time (src/scene/default_scene.cpp).
extern const char* const k_default_scene_json;

// Writes a scene as canonical scene-file JSON (2-space indent, every key written, floats
// in their shortest round-trip form), such that parse_scene(write_scene_json(s)) == s for
// every field the file format carries. Used to print the effective scene of a run.
std::string write_scene_json(const Scene& scene);

}  // namespace brume::scene
