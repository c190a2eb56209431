#include "scene/json_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "brume/error.h"
#include "core/nearest_name.h"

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

std::string did_you_mean(std::string_view word, const std::vector<std::string_view>& options) {
    const auto nearest = core::nearest_name(word, options);
    return nearest ? " (did you mean " + quote(*nearest) + "?)" : "";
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
    // Each token of the pointer is cut to a readable length: a key of megabytes is named by
    // its first characters.
    constexpr std::size_t max_token = 64;
    std::string where;
    for (std::size_t at = 0; at < ptr.size();) {
        std::size_t next = ptr.find('/', at + 1);
        if (next == std::string::npos) next = ptr.size();
        const std::string_view token(ptr.data() + at, next - at);
        where += token.size() > max_token + 1 ? std::string(token.substr(0, max_token + 1)) + "..."
                                              : std::string(token);
        at = next;
    }
    throw Error(where.empty() ? source + ": " + reason : source + ": " + where + ": " + reason);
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

void check_path_length(const Ctx& ctx, const std::string& path, const std::string& ptr) {
    if (path.size() > k_max_path_bytes)
        ctx.fail(ptr, "is a path of " + std::to_string(path.size()) + " bytes; at most " +
                          std::to_string(k_max_path_bytes) + " are allowed (" + quote(path) + ")");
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
void Obj::opt(std::string_view key, std::uint64_t& out) const {
    const Key& k = key_of(key, {Kind::integer});
    if (const json* v = find(key)) out = read_integer(ctx_, *v, child(key), k.range);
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

// A message quotes at most this much of a key or of the parser's last token: a 10 MB key
// echoed whole would bury the reason.
constexpr std::size_t k_max_echoed_chars = 64;

std::string cut(std::string_view s, std::size_t max_chars) {
    if (s.size() <= max_chars) return std::string(s);
    return std::string(s.substr(0, max_chars)) + "...";
}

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

// Builds the DOM from nlohmann-json's SAX events. Its callback mode would do the same, but
// after every element it scans the parent for discarded values, so a long array costs its
// length squared (a million empty objects in a 3 MB file kept it busy for minutes). Here
// every event costs O(1) (O(log n) for a key's duplicate check), and every limit is
// enforced as the text is read: nesting, each array's length, the number of values.
class DomBuilder {
public:
    DomBuilder(const Ctx& ctx, const JsonLimits& limits) : ctx_(ctx), limits_(limits) {}

    json take() { return std::move(root_); }

    bool null() { return add(json(nullptr)); }
    bool boolean(bool v) { return add(json(v)); }
    bool number_integer(json::number_integer_t v) { return add(json(v)); }
    bool number_unsigned(json::number_unsigned_t v) { return add(json(v)); }
    bool number_float(json::number_float_t v, const json::string_t&) { return add(json(v)); }
    bool string(json::string_t& v) { return add(json(std::move(v))); }
    bool binary(json::binary_t&) {
        ctx_.fail(pointer(), "invalid JSON: binary values are not JSON");
    }
    bool start_object(std::size_t) { return open(json::object()); }
    bool start_array(std::size_t) { return open(json::array()); }
    bool key(json::string_t& k) {
        Frame& f = frames_.back();
        if (f.value->contains(k)) {
            f.key = std::move(k);
            ctx_.fail(pointer(), "duplicate key " + quote(f.key) +
                                     " (JSON parsers disagree on which one wins)");
        }
        f.key = std::move(k);
        return true;
    }
    bool end_object() { return close(); }
    bool end_array() { return close(); }
    bool parse_error(std::size_t, const std::string&, const json::exception& e) {
        // nlohmann-json reports a number beyond a double (1e400) as out_of_range 406.
        if (e.id == 406) {
            const std::string what = e.what();
            const std::size_t q = what.find('\'');
            const std::string literal =
                q == std::string::npos ? "" : " " + cut(what.substr(q), k_max_echoed_chars);
            ctx_.fail(pointer(), "number" + literal + " is out of range; must be a finite number");
        }
        const auto [where, reason] = split_parse_error(e.what());
        ctx_.fail(where, "invalid JSON: " + bounded_reason(reason));
    }

    // The pointer of the value being parsed now.
    std::string pointer() const {
        std::string out;
        for (std::size_t i = 0; i < frames_.size(); ++i) out += "/" + token(i);
        return out;
    }

private:
    struct Frame {
        json* value;
        bool is_array;
        std::string key;  // objects: the member being parsed
        const ArrayLimit* limit = nullptr;
    };

    // "... last read: '<token>'": the token can be the whole rest of the file (an
    // unterminated string).
    static std::string bounded_reason(const std::string& reason) {
        const std::size_t at = reason.find("last read: '");
        if (at == std::string::npos) return cut(reason, 4 * k_max_echoed_chars);
        const std::size_t token = at + 12;
        const std::size_t end = reason.rfind('\'');
        const std::string_view t(reason.data() + token,
                                 end > token ? end - token : reason.size() - token);
        return reason.substr(0, token) + cut(t, k_max_echoed_chars) + "'";
    }

    void count_value() {
        if (++values_ > limits_.max_values)
            ctx_.fail(pointer(), "the file holds more than " + std::to_string(limits_.max_values) +
                                     " JSON values; no scene needs as many (" +
                                     std::string(limits_.max_values_name) + ")");
        if (frames_.empty() || !frames_.back().is_array) return;
        const Frame& f = frames_.back();
        const std::size_t n = f.value->size();
        if (f.limit != nullptr && n >= f.limit->max_count)
            ctx_.fail(pointer_of_array(), "has more than " + std::to_string(f.limit->max_count) +
                                              " " + std::string(f.limit->what) + "; at most " +
                                              std::to_string(f.limit->max_count) +
                                              " are allowed (" + std::string(f.limit->limit_name) +
                                              ")");
        if (n >= limits_.max_array_elements)
            ctx_.fail(pointer_of_array(), "has more than " +
                                              std::to_string(limits_.max_array_elements) +
                                              " elements; no array of a scene file is longer (" +
                                              std::string(limits_.max_array_elements_name) + ")");
    }

    std::string pointer_of_array() const {
        std::string out;
        for (std::size_t i = 0; i + 1 < frames_.size(); ++i) out += "/" + token(i);
        return out;
    }

    // Frame i's part of a pointer. The innermost frame's array has not yet received the value
    // being parsed, so its size is that value's index; an outer array already holds the
    // container being parsed (open() inserts it first), so its index is size - 1.
    std::string token(std::size_t i) const {
        const Frame& f = frames_[i];
        if (!f.is_array) return pointer_token(f.key);
        const std::size_t n = f.value->size();
        return std::to_string(i + 1 < frames_.size() && n > 0 ? n - 1 : n);
    }

    json* insert(json&& v) {
        if (frames_.empty()) {
            root_ = std::move(v);
            return &root_;
        }
        Frame& f = frames_.back();
        if (f.is_array) {
            f.value->push_back(std::move(v));
            return &f.value->back();
        }
        return &((*f.value)[f.key] = std::move(v));
    }

    bool add(json&& v) {
        count_value();
        insert(std::move(v));
        return true;
    }

    bool open(json&& v) {
        count_value();
        if (frames_.size() >= static_cast<std::size_t>(limits_.max_depth))
            ctx_.fail(pointer(), "objects and arrays nest deeper than " +
                                     std::to_string(limits_.max_depth) + " levels");
        const bool is_array = v.is_array();
        // The limited arrays lie near the top (at most 3 tokens down): only there is the
        // pointer built and compared, so opening a value costs O(1) at any depth.
        const bool near_top = is_array && frames_.size() <= 3;
        const std::string ptr = near_top ? pointer() : std::string();
        json* at = insert(std::move(v));
        Frame f{at, is_array, {}, nullptr};
        if (near_top)
            for (const ArrayLimit& l : limits_.arrays)
                if (l.pointer == ptr) f.limit = &l;
        frames_.push_back(std::move(f));
        return true;
    }

    bool close() {
        frames_.pop_back();
        return true;
    }

    const Ctx& ctx_;
    const JsonLimits& limits_;
    json root_;
    std::vector<Frame> frames_;
    std::size_t values_ = 0;
};

}  // namespace

json parse_json(const Ctx& ctx, const std::string& text, const JsonLimits& limits) {
    // nlohmann-json takes a NUL byte for the end of the text and ignores what follows it.
    if (const std::size_t nul = text.find('\0'); nul != std::string::npos) {
        const std::size_t line = 1 + std::count(text.begin(), text.begin() + nul, '\n');
        const std::size_t line_start = text.rfind('\n', nul);
        const std::size_t column = nul - (line_start == std::string::npos ? 0 : line_start + 1) + 1;
        ctx.fail("line " + std::to_string(line) + ", column " + std::to_string(column),
                 "invalid JSON: a NUL byte (byte offset " + std::to_string(nul) +
                     "); JSON text never contains one");
    }
    DomBuilder builder(ctx, limits);
    json::sax_parse(text, &builder, json::input_format_t::json, true);
    return builder.take();
}

}  // namespace brume::scene::reader
