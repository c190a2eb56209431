// The reading half of the scene format, independent of its sections: typed getters with
// range checks, errors as "<file>: <JSON pointer>: <reason>", "did you mean" for unknown
// keys, and Obj, which reads an object as one section of brume/scene_keys.h (the
// machine-readable description of what each section accepts, which scene_schema_test.cpp
// compares with docs/scene.schema.json).
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "brume/scene_checks.h"
#include "brume/scene_keys.h"

namespace brume::scene::reader {

using json = nlohmann::json;

// ---- Message helpers -------------------------------------------------------------------

// One JSON-pointer reference token (RFC 6901: "~" -> "~0", "/" -> "~1").
std::string pointer_token(std::string_view key);
std::string index_pointer(const std::string& ptr, std::size_t i);
// A quoted, escaped, length-limited string for messages.
std::string quote(std::string_view s);
// What a JSON value is, for "(got ...)" in messages.
std::string describe(const json& v);
// " (did you mean "camera"?)" when a candidate is within edit distance 2, else "".
std::string did_you_mean(std::string_view word, const std::vector<std::string_view>& options);
std::string join(const std::vector<std::string_view>& items);

// The keys of several sections (the shapes a primitive may be), in order, each once.
std::vector<std::string_view> key_union(std::initializer_list<const Section*> sections);

// Records which keys of which sections parsing finds in the file and reads, so that a test
// can show that every key the tables accept is read (an accepted but ignored key would
// silently do nothing). Per thread; the innermost ReadLog records.
class ReadLog {
public:
    ReadLog();
    ~ReadLog();
    ReadLog(const ReadLog&) = delete;
    ReadLog& operator=(const ReadLog&) = delete;
    // "section/key" for each key read.
    const std::set<std::string>& keys() const { return keys_; }
    static void note(const Section& section, std::string_view key);

private:
    std::set<std::string> keys_;
    ReadLog* previous_;
};

// ---- Reading values --------------------------------------------------------------------

struct Ctx {
    std::string source;

    [[noreturn]] void fail(const std::string& ptr, const std::string& reason) const;
};

double read_number(const Ctx& ctx, const json& v, const std::string& ptr, const Range& r);
std::uint64_t read_integer(const Ctx& ctx, const json& v, const std::string& ptr, const Range& r);
// A number stored as a float: a value inside an open range in double can still round to
// its bound in float (a radius of 1e-50 becomes 0), which the bound is there to exclude.
float read_float(const Ctx& ctx, const json& v, const std::string& ptr, const Range& r);
bool read_bool(const Ctx& ctx, const json& v, const std::string& ptr);
const std::string& read_string(const Ctx& ctx, const json& v, const std::string& ptr);
// A file path from the scene: at most k_max_path_bytes (Linux's PATH_MAX), so that messages
// that name the file stay readable.
inline constexpr std::size_t k_max_path_bytes = 4096;
void check_path_length(const Ctx& ctx, const std::string& path, const std::string& ptr);
glm::vec3 read_vec3(const Ctx& ctx, const json& v, const std::string& ptr, const Range& r);
// An RGB coefficient written as [r, g, b] or as one number for all three channels.
glm::vec3 read_rgb_or_scalar(const Ctx& ctx, const json& v, const std::string& ptr, const Range& r);

template <typename T>
T read_enum(const Ctx& ctx, const json& v, const std::string& ptr, std::string_view what,
            std::initializer_list<std::pair<std::string_view, T>> options) {
    std::vector<std::string_view> names;
    for (const auto& [name, value] : options) names.push_back(name);
    if (!v.is_string()) {
        ctx.fail(ptr, "must be a string, one of: " + join(names) + " (got " + describe(v) + ")");
    }
    const std::string& s = v.get_ref<const std::string&>();
    for (const auto& [name, value] : options) {
        if (s == name) return value;
    }
    const std::string hint = did_you_mean(s, names);
    ctx.fail(ptr, "unknown " + std::string(what) + " " + quote(s) + hint +
                      (hint.empty() ? "; expected one of: " + join(names) : ""));
}

// Checks an array's type and size (at most `key`'s range) before anything walks it.
void check_array(const Ctx& ctx, const json& v, const std::string& ptr, std::string_view what,
                 const Key& key, std::string_view limit_name);

// A JSON object being read as one section: checks its keys against the section's and reads
// optional and required members, with their ranges from the section, by their JSON pointers.
class Obj {
public:
    Obj(const Ctx& ctx, const json& j, std::string ptr, const Section& section);

    // The same object read as another section (a primitive once its shape is known).
    Obj as(const Section& other) const { return Obj(ctx_, j_, ptr_, other); }

    const Ctx& ctx() const { return ctx_; }
    const std::string& ptr() const { return ptr_; }
    const json& value() const { return j_; }
    const Section& section() const { return *section_; }

    // Refuses every key that is not the section's (or in `allowed`, when given). A key in
    // `misplaced` is a key of the format that does not belong here; it is refused with the
    // reason given.
    void allow(const std::vector<std::pair<std::string_view, std::string>>& misplaced = {}) const;
    void allow_keys(
        const std::vector<std::string_view>& allowed,
        const std::vector<std::pair<std::string_view, std::string>>& misplaced = {}) const;

    bool has(std::string_view key) const { return j_.contains(key); }
    // The member `key` (a key of the section), or null when absent.
    const json* find(std::string_view key) const;
    // The member `key` (a required key of the section); refused when missing.
    const json& require(std::string_view key, const std::string& what = "") const;
    std::string child(std::string_view key) const { return ptr_ + "/" + pointer_token(key); }

    void opt(std::string_view key, float& out) const;
    void opt(std::string_view key, double& out) const;
    void opt(std::string_view key, glm::vec3& out) const;
    void opt(std::string_view key, bool& out) const;
    void opt(std::string_view key, std::uint32_t& out) const;
    void opt(std::string_view key, std::uint64_t& out) const;
    float req_float(std::string_view key) const;
    double req_double(std::string_view key) const;
    glm::vec3 req_vec3(std::string_view key) const;

    // A choice key: `options` must be the section's choices, in order, with their values.
    template <typename T>
    void opt(std::string_view key, T& out, std::string_view what,
             std::initializer_list<std::pair<std::string_view, T>> options) const {
        names_of_choices(key, options);
        if (const json* v = find(key)) out = read_enum(ctx_, *v, child(key), what, options);
    }
    template <typename T>
    T req_choice(std::string_view key, std::string_view what,
                 std::initializer_list<std::pair<std::string_view, T>> options) const {
        const std::vector<std::string_view> names = names_of_choices(key, options);
        return read_enum(ctx_, require(key, "one of: " + join(names)), child(key), what, options);
    }

private:
    template <typename T>
    std::vector<std::string_view> names_of_choices(
        std::string_view key, std::initializer_list<std::pair<std::string_view, T>> options) const {
        std::vector<std::string_view> names;
        for (const auto& [name, value] : options) names.push_back(name);
        check_choices(key, names);
        return names;
    }
    void check_choices(std::string_view key, const std::vector<std::string_view>& names) const;
    const Key& key_of(std::string_view key, std::initializer_list<Kind> kinds) const;

    const Ctx& ctx_;
    const json& j_;
    std::string ptr_;
    const Section* section_;
};

// Where a check (brume/scene_checks.h) of what an Obj was read into reports: "<file>: <pointer of
// the key below the object>: <reason>"; an element index below a value that the file wrote
// as one number names that number. A key is given when the object holds it.
class FileReport : public Report {
public:
    explicit FileReport(const Obj& o) : o_(o) {}
    [[noreturn]] void fail(const KeyPath& path, const std::string& reason) const override;
    bool given(const KeyPath& path) const override;

private:
    // The value at `path` (null when absent) and its pointer.
    std::pair<const json*, std::string> locate(const KeyPath& path) const;

    const Obj& o_;
};

// An array whose length is limited while the text is parsed, before the DOM holds it.
struct ArrayLimit {
    std::string_view pointer;  // e.g. "/lights"
    std::size_t max_count;
    std::string_view what;        // "lights"
    std::string_view limit_name;  // "SceneLimits::max_point_lights"
};

struct JsonLimits {
    int max_depth = 64;
    std::size_t max_array_elements = 65536;  // any array
    std::string_view max_array_elements_name;
    std::size_t max_values = std::size_t{1} << 20;  // values in the whole text
    std::string_view max_values_name;
    std::span<const ArrayLimit> arrays;
};

// Parses JSON text in time linear in its length, refusing NUL bytes, trailing text,
// duplicate keys, numbers beyond a double and whatever exceeds `limits`, each with the
// pointer of the value (or the line and column).
json parse_json(const Ctx& ctx, const std::string& text, const JsonLimits& limits);

}  // namespace brume::scene::reader
