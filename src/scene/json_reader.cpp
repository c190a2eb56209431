#include "scene/json_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "brume/error.h"

namespace brume::scene::reader {

// ---- Message helpers -----------------------------------------------------------------

std::string pointer_token(std::string_view key) {
    std::string out;
    for (char c : key) {
        if (c == '~') {
            out += "~0";
        } else if (c == '/') {
            out += "~1";
        } else {
            out += c;
        }
    }
    return out;
}

std::string index_pointer(const std::string& ptr, std::size_t i) {
    return ptr + "/" + std::to_string(i);
}

std::string quote(std::string_view s) {
    constexpr std::size_t max_chars = 64;
    const bool cut = s.size() > max_chars;
    std::string text = json(std::string(s.substr(0, max_chars)))
                           .dump(-1, ' ', false, json::error_handler_t::replace);
    if (cut) text.insert(text.size() - 1, "...");
    return text;
}

std::string describe(const json& v) {
    switch (v.type()) {
        case json::value_t::null:
            return "null";
        case json::value_t::boolean:
            return v.get<bool>() ? "true" : "false";
        case json::value_t::number_float: {
            const double d = v.get<double>();
            return std::isfinite(d) ? v.dump() : format_number(d);
        }
        case json::value_t::number_integer:
        case json::value_t::number_unsigned:
            return v.dump();
        case json::value_t::string:
            return "string " + quote(v.get_ref<const std::string&>());
        case json::value_t::array:
            return "an array of " + std::to_string(v.size()) +
                   (v.size() == 1 ? " element" : " elements");
        case json::value_t::object:
            return "an object";
        default:
            return v.type_name();
    }
}

namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diag = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
            diag = up;
        }
    }
    return row[b.size()];
}

}  // namespace

std::string did_you_mean(std::string_view word, const std::vector<std::string_view>& options) {
    if (word.size() > 64) return "";
    std::size_t best = 3;
    std::string_view best_option;
    for (std::string_view option : options) {
        const std::size_t d = edit_distance(word, option);
        if (d < best) {
            best = d;
            best_option = option;
        }
    }
    return best <= 2 ? " (did you mean " + quote(best_option) + "?)" : "";
}

std::string join(const std::vector<std::string_view>& items) {
    std::string out;
    for (std::string_view item : items) {
        if (!out.empty()) out += ", ";
        out += item;
    }
    return out;
}

// ---- Sections and the read log ----------------------------------------------------------

std::vector<std::string_view> key_union(std::initializer_list<const Section*> sections) {
    std::vector<std::string_view> out;
    for (const Section* s : sections) {
        for (const Key& k : s->keys) {
            if (std::find(out.begin(), out.end(), k.name) == out.end()) out.push_back(k.name);
        }
    }
    return out;
}

namespace {
thread_local ReadLog* t_read_log = nullptr;
}  // namespace

ReadLog::ReadLog() : previous_(t_read_log) {
    t_read_log = this;
}

ReadLog::~ReadLog() {
    t_read_log = previous_;
}

void ReadLog::note(const Section& section, std::string_view key) {
    if (t_read_log != nullptr)
        t_read_log->keys_.insert(std::string(section.name) + "/" + std::string(key));
}

// ---- Reading values ------------------------------------------------------------------

void Ctx::fail(const std::string& ptr, const std::string& reason) const {
    throw Error(ptr.empty() ? source + ": " + reason : source + ": " + ptr + ": " + reason);
}

double read_number(const Ctx& ctx, const json& v, const std::string& ptr, const Range& r) {
    if (!v.is_number()) ctx.fail(ptr, "must be a number (got " + describe(v) + ")");
    const double x = v.get<double>();
    const std::string got = " (got " + describe(v) + ")";
    if (!std::isfinite(x)) ctx.fail(ptr, "must be a finite number in " + range_text(r) + got);
    if (x < r.lo || (r.lo_open && x == r.lo)) {
        ctx.fail(ptr, "must be a finite number " + std::string(r.lo_open ? "> " : ">= ") +
                          format_number(r.lo) + got);
    }
    if (x > r.hi || (r.hi_open && x == r.hi)) {
        ctx.fail(ptr, "must be a finite number " + std::string(r.hi_open ? "< " : "<= ") +
                          format_number(r.hi) + got);
    }
    return x;
}

std::uint64_t read_integer(const Ctx& ctx, const json& v, const std::string& ptr, const Range& r) {
    const auto lo = static_cast<std::uint64_t>(r.lo);
    const auto hi = static_cast<std::uint64_t>(r.hi);
    // 960.0 is refused too: a fractional-looking size or count is more likely a mistake
    // (a computed value pasted in) than an intent.
    if (!v.is_number_integer()) ctx.fail(ptr, "must be an integer (got " + describe(v) + ")");
    const std::string got = " (got " + describe(v) + ")";
    if (!v.is_number_unsigned() && v.get<std::int64_t>() < 0) {
        ctx.fail(ptr, "must be an integer >= " + std::to_string(lo) + got);
    }
    const std::uint64_t x = v.get<std::uint64_t>();
    if (x < lo) ctx.fail(ptr, "must be an integer >= " + std::to_string(lo) + got);
    if (x > hi) ctx.fail(ptr, "must be an integer <= " + std::to_string(hi) + got);
    return x;
}

float read_float(const Ctx& ctx, const json& v, const std::string& ptr, const Range& r) {
    const float f = static_cast<float>(read_number(ctx, v, ptr, r));
    if ((r.lo_open && !(f > r.lo)) || (r.hi_open && !(f < r.hi))) {
        ctx.fail(ptr, "must be a finite number in " + range_text(r) + " as a 32-bit float (got " +
                          describe(v) + ")");
    }
    return f;
}

bool read_bool(const Ctx& ctx, const json& v, const std::string& ptr) {
    if (!v.is_boolean()) ctx.fail(ptr, "must be true or false (got " + describe(v) + ")");
    return v.get<bool>();
}

const std::string& read_string(const Ctx& ctx, const json& v, const std::string& ptr) {
    if (!v.is_string()) ctx.fail(ptr, "must be a string (got " + describe(v) + ")");
    return v.get_ref<const std::string&>();
}

glm::vec3 read_vec3(const Ctx& ctx, const json& v, const std::string& ptr, const Range& r) {
    if (!v.is_array() || v.size() != 3) {
        ctx.fail(ptr, "must be an array of 3 numbers (got " + describe(v) + ")");
    }
    glm::vec3 out;
    for (int i = 0; i < 3; ++i) {
        out[i] = read_float(ctx, v[i], index_pointer(ptr, i), r);
    }
    return out;
}

glm::vec3 read_rgb_or_scalar(const Ctx& ctx, const json& v, const std::string& ptr,
                             const Range& r) {
    if (v.is_number()) return glm::vec3(read_float(ctx, v, ptr, r));
    if (!v.is_array() || v.size() != 3) {
        ctx.fail(ptr, "must be a number or an array of 3 numbers (got " + describe(v) + ")");
    }
    return read_vec3(ctx, v, ptr, r);
}

void check_array(const Ctx& ctx, const json& v, const std::string& ptr, std::string_view what,
                 const Key& key, std::string_view limit_name) {
    if (!v.is_array()) {
        ctx.fail(ptr, "must be an array of " + std::string(what) + " (got " + describe(v) + ")");
    }
    const auto max_count = static_cast<std::size_t>(key.range.hi);
    if (v.size() > max_count) {
        ctx.fail(ptr, "has " + std::to_string(v.size()) + " " + std::string(what) + "; at most " +
                          std::to_string(max_count) + " are allowed (" + std::string(limit_name) +
                          ")");
    }
}

// ---- Obj -------------------------------------------------------------------------------

Obj::Obj(const Ctx& ctx, const json& j, std::string ptr, const Section& section)
    : ctx_(ctx), j_(j), ptr_(std::move(ptr)), section_(&section) {
    if (!j_.is_object()) ctx_.fail(ptr_, "must be an object (got " + describe(j_) + ")");
}

void Obj::allow(const std::vector<std::pair<std::string_view, std::string>>& misplaced) const {
    allow_keys(section_->names(), misplaced);
}

void Obj::allow_keys(const std::vector<std::string_view>& allowed,
                     const std::vector<std::pair<std::string_view, std::string>>& misplaced) const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
        const std::string& key = it.key();
        if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
        for (const auto& [name, reason] : misplaced) {
            if (name == key) ctx_.fail(child(key), reason);
        }
        const std::string hint = did_you_mean(key, allowed);
        ctx_.fail(child(key), "unknown key " + quote(key) + hint +
                                  (hint.empty() ? "; expected one of: " + join(allowed) : ""));
    }
}

const Key& Obj::key_of(std::string_view key, std::initializer_list<Kind> kinds) const {
    const Key& k = section_->key(key);
    if (kinds.size() > 0 && std::find(kinds.begin(), kinds.end(), k.kind) == kinds.end()) {
        ctx_.fail(child(key),
                  "internal error: the parser reads this key as another kind than "
                  "src/scene/scene_keys.cpp gives it");
    }
    return k;
}

void Obj::check_choices(std::string_view key, const std::vector<std::string_view>& names) const {
    std::string spelled;
    for (std::string_view name : names) spelled += (spelled.empty() ? "" : " ") + std::string(name);
    if (spelled != key_of(key, {Kind::choice}).choices) {
        ctx_.fail(child(key),
                  "internal error: the parser's choices are not those of src/scene/scene_keys.cpp");
    }
}

const json* Obj::find(std::string_view key) const {
    key_of(key, {});
    const auto it = j_.find(key);
    if (it == j_.end()) return nullptr;
    ReadLog::note(*section_, key);
    return &*it;
}

const json& Obj::require(std::string_view key, const std::string& what) const {
    if (!key_of(key, {}).required) {
        ctx_.fail(child(key),
                  "internal error: read as required, but src/scene/scene_keys.cpp has it "
                  "optional");
    }
    const json* v = find(key);
    if (v == nullptr)
        ctx_.fail(child(key), "required key is missing" + (what.empty() ? "" : ": " + what));
    return *v;
}

void Obj::opt(std::string_view key, float& out) const {
    const Key& k = key_of(key, {Kind::number});
    if (const json* v = find(key)) out = read_float(ctx_, *v, child(key), k.range);
}
void Obj::opt(std::string_view key, double& out) const {
    const Key& k = key_of(key, {Kind::number});
    if (const json* v = find(key)) out = read_number(ctx_, *v, child(key), k.range);
}
void Obj::opt(std::string_view key, glm::vec3& out) const {
    const Key& k = key_of(key, {Kind::vec3, Kind::number_or_vec3});
    if (const json* v = find(key)) {
        out = k.kind == Kind::vec3 ? read_vec3(ctx_, *v, child(key), k.range)
                                   : read_rgb_or_scalar(ctx_, *v, child(key), k.range);
    }
}
void Obj::opt(std::string_view key, bool& out) const {
    key_of(key, {Kind::boolean});
    if (const json* v = find(key)) out = read_bool(ctx_, *v, child(key));
}
void Obj::opt(std::string_view key, std::uint32_t& out) const {
    const Key& k = key_of(key, {Kind::integer});
    if (const json* v = find(key))
        out = static_cast<std::uint32_t>(read_integer(ctx_, *v, child(key), k.range));
}
float Obj::req_float(std::string_view key) const {
    return read_float(ctx_, require(key), child(key), key_of(key, {Kind::number}).range);
}
double Obj::req_double(std::string_view key) const {
    return read_number(ctx_, require(key), child(key), key_of(key, {Kind::number}).range);
}
glm::vec3 Obj::req_vec3(std::string_view key) const {
    return read_vec3(ctx_, require(key), child(key), key_of(key, {Kind::vec3}).range);
}

// ---- FileReport ------------------------------------------------------------------------

std::pair<const json*, std::string> FileReport::locate(const KeyPath& path) const {
    const json* at = &o_.value();
    std::string ptr = o_.ptr();
    for (const KeyToken& t : path) {
        if (t.is_index()) {
            // One number written for all elements: the number is what to change.
            if (at != nullptr && !at->is_array()) break;
            ptr = index_pointer(ptr, t.index);
            at = at != nullptr && t.index < at->size() ? &(*at)[t.index] : nullptr;
        } else {
            ptr += "/" + pointer_token(t.name);
            if (at != nullptr && at->is_object()) {
                const auto it = at->find(t.name);
                at = it == at->end() ? nullptr : &*it;
            } else {
                at = nullptr;
            }
        }
    }
    return {at, ptr};
}

void FileReport::fail(const KeyPath& path, const std::string& reason) const {
    o_.ctx().fail(locate(path).second, reason);
}

bool FileReport::given(const KeyPath& path) const {
    return locate(path).first != nullptr;
}

// ---- JSON text -> DOM, with the checks the DOM cannot make afterwards -----------------

namespace {

// Follows the parser's position as a JSON pointer, so that errors the DOM cannot show
// (duplicate keys: the DOM keeps only the last; a number that overflows a double: the
// parser throws without a position) still name the key.
class PathTracker {
public:
    PathTracker(const Ctx& ctx, int max_depth) : ctx_(ctx), max_depth_(max_depth) {}

    bool on_event(json::parse_event_t event, const json& parsed) {
        switch (event) {
            case json::parse_event_t::object_start:
            case json::parse_event_t::array_start:
                if (frames_.size() >= static_cast<std::size_t>(max_depth_)) {
                    ctx_.fail(pointer(), "objects and arrays nest deeper than " +
                                             std::to_string(max_depth_) + " levels");
                }
                frames_.push_back({event == json::parse_event_t::array_start, 0, {}, {}});
                break;
            case json::parse_event_t::key: {
                Frame& f = frames_.back();
                f.key = parsed.get<std::string>();
                if (!f.keys.insert(f.key).second) {
                    ctx_.fail(pointer(), "duplicate key " + quote(f.key) +
                                             " (JSON parsers disagree on which one wins)");
                }
                break;
            }
            case json::parse_event_t::value:
                next_element();
                break;
            case json::parse_event_t::object_end:
            case json::parse_event_t::array_end:
                frames_.pop_back();
                next_element();
                break;
        }
        return true;
    }

    // The pointer of the value being parsed now.
    std::string pointer() const {
        std::string out;
        for (const Frame& f : frames_) {
            out += "/" + (f.is_array ? std::to_string(f.index) : pointer_token(f.key));
        }
        return out;
    }

private:
    struct Frame {
        bool is_array;
        std::size_t index;  // arrays: the element being parsed
        std::string key;    // objects: the member being parsed
        std::set<std::string> keys;
    };

    void next_element() {
        if (!frames_.empty() && frames_.back().is_array) ++frames_.back().index;
    }

    const Ctx& ctx_;
    int max_depth_;
    std::vector<Frame> frames_;
};

// "[json.exception.parse_error.101] parse error at line 3, column 5: syntax error ..."
// -> "line 3, column 5" and "syntax error ...".
std::pair<std::string, std::string> split_parse_error(const std::string& what) {
    const std::size_t line = what.find("line ");
    if (line != std::string::npos) {
        const std::size_t colon = what.find(": ", line);
        if (colon != std::string::npos) {
            return {what.substr(line, colon - line), what.substr(colon + 2)};
        }
    }
    const std::size_t bracket = what.find("] ");
    return {"", bracket == std::string::npos ? what : what.substr(bracket + 2)};
}

}  // namespace

json parse_json(const Ctx& ctx, const std::string& text, int max_depth) {
    PathTracker tracker(ctx, max_depth);
    try {
        return json::parse(text, [&tracker](int, json::parse_event_t event, json& parsed) {
            return tracker.on_event(event, parsed);
        });
    } catch (const json::parse_error& e) {
        const auto [where, reason] = split_parse_error(e.what());
        ctx.fail(where, "invalid JSON: " + reason);
    } catch (const json::out_of_range& e) {
        // nlohmann-json refuses numbers beyond a double (1e400) here, without a position.
        const std::string what = e.what();
        const std::size_t quote_at = what.find('\'');
        const std::string literal =
            quote_at == std::string::npos ? "" : " " + what.substr(quote_at);
        ctx.fail(tracker.pointer(),
                 "number" + literal + " is out of range; must be a finite number");
    }
}

}  // namespace brume::scene::reader
