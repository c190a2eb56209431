#include "scene/scene_file.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <set>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "brume/error.h"
#include "scene/density_texture.h"
#include "scene/terrain.h"

namespace brume::scene {
namespace {

using json = nlohmann::json;

// ---- Limits of the format that brume::SceneLimits does not carry ---------------------
// Each bounds a physical quantity well past anything real, so that a unit mistake
// (a colour written as 0..255, a magnitude in the wrong unit) or a runaway exporter is caught
// instead of producing a white or black frame (docs/scene-format.md, "Limits").
constexpr double k_max_coord = SceneLimits::max_coordinate_m;
constexpr double k_max_illuminance_lux = 1.0e6;  // direct sun is ~1.2e5 lux
constexpr double k_max_sky_luminance = 1.0e6;    // clear daytime sky is ~1e4 cd/m^2
constexpr double k_max_intensity_cd = 1.0e9;     // a stadium floodlight is ~1e6 cd
constexpr double k_max_tint = 16.0;              // tints are ~1; magnitude goes elsewhere
constexpr double k_min_exposure_ev100 = -20.0;
constexpr double k_max_exposure_ev100 = 30.0;
constexpr double k_max_near_m = 1000.0;
constexpr double k_max_fps = 1000.0;
constexpr double k_max_time_s = 1.0e6;
constexpr double k_max_rotation_deg = 360.0;
constexpr double k_min_metres_per_texel = 1.0e-3;
constexpr double k_max_metres_per_texel = 1000.0;
// Participating media: a scattering, absorption or extinction coefficient of 1e3 /m is a
// mean free path of 1 mm (thick fog is ~0.1 /m, a dense smoke plume ~10 /m).
constexpr double k_max_medium_coefficient_per_m = 1.0e3;
constexpr double k_max_fog_falloff_per_m = 1.0e3;  // density 1/e over 1 mm of height
constexpr double k_max_emission = 1.0e6;           // cd/m^2, as the sky; a flame is ~1e4
// Position and target closer than this give a view direction too noisy to normalise.
constexpr double k_min_view_distance_m = 1.0e-4;
// Sun and moon: the apparent radius of the disk. The sun is 0.2679 deg from the Earth,
// 0.03 deg from Saturn; a 5 deg disk (20 times the sun's) is already a close giant star.
constexpr double k_max_angular_radius_deg = 5.0;
// The full moon gives about 0.25 lux; 1e3 lux is a moon brighter than an overcast day.
constexpr double k_max_moon_illuminance_lux = 1.0e3;
// Atmosphere (docs/scene-format.md, "atmosphere"). Radii up to 1e9 m: Jupiter is 7e7 m,
// the sun 7e8 m. The atmosphere's thickness (top - bottom) is bounded relative to the
// planet: at least 1e-4 of bottom_radius, so that the top and the ground stay distinct
// as 32-bit floats (which resolve ~6e-8 relative) with room for the LUT parameterisation,
// and at most bottom_radius (Earth's is 0.009 of its radius, Titan's a few tenths).
constexpr double k_min_planet_radius_m = 1.0;
constexpr double k_max_planet_radius_m = 1.0e9;
constexpr double k_min_atmosphere_thickness_ratio = 1.0e-4;
constexpr double k_max_atmosphere_thickness_ratio = 1.0;
// Scattering, extinction and absorption of an atmosphere: Earth's are ~1e-5 /m; 1 /m is a
// 1 m mean free path, a dense fog, not an atmosphere.
constexpr double k_max_atmosphere_coefficient_per_m = 1.0;
// Scale heights, ozone altitudes and widths: as the radii.
constexpr double k_max_atmosphere_length_m = k_max_planet_radius_m;
// The scene's origin above (or below) the ground: 1e8 m is 15 Earth radii out; the
// renderer handles an observer underground or in space, this only catches absurd values.
constexpr double k_max_origin_altitude_m = 1.0e8;

// ---- Message helpers -----------------------------------------------------------------

// One JSON-pointer reference token (RFC 6901: "~" -> "~0", "/" -> "~1").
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

// A number as a person would write it: integers without exponent, others in %g form.
std::string format_number(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buf[64];
    if (v == std::floor(v) && std::fabs(v) < 1e15) {
        std::snprintf(buf, sizeof buf, "%.0f", v);
    } else {
        std::snprintf(buf, sizeof buf, "%.9g", v);
    }
    return buf;
}

// The shortest decimal that reads back as the same float, as a double: 0.3f is written
// (and shown in messages) "0.3", not "0.30000001192092896".
double shortest(float f) {
    char buf[64];
    const auto end = std::to_chars(buf, buf + sizeof buf, f).ptr;
    double d = 0.0;
    std::from_chars(buf, end, d);
    return d;
}

// A quoted, escaped, length-limited string for messages.
std::string quote(std::string_view s) {
    constexpr std::size_t max_chars = 64;
    const bool cut = s.size() > max_chars;
    std::string text = json(std::string(s.substr(0, max_chars)))
                           .dump(-1, ' ', false, json::error_handler_t::replace);
    if (cut) text.insert(text.size() - 1, "...");
    return text;
}

// What a JSON value is, for "(got ...)" in messages.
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

// " (did you mean "camera"?)" when a candidate is within edit distance 2, else "".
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

// ---- Reading values ------------------------------------------------------------------

struct Ctx {
    std::string source;

    [[noreturn]] void fail(const std::string& ptr, const std::string& reason) const {
        throw Error(ptr.empty() ? source + ": " + reason : source + ": " + ptr + ": " + reason);
    }
};

// An inclusive or exclusive numeric interval.
struct Range {
    double lo, hi;
    bool lo_open = false, hi_open = false;
};
constexpr Range closed(double lo, double hi) {
    return {lo, hi, false, false};
}
constexpr Range open_closed(double lo, double hi) {
    return {lo, hi, true, false};
}
constexpr Range open(double lo, double hi) {
    return {lo, hi, true, true};
}

std::string range_text(const Range& r) {
    return std::string(r.lo_open ? "(" : "[") + format_number(r.lo) + ", " + format_number(r.hi) +
           (r.hi_open ? ")" : "]");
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

std::uint64_t read_integer(const Ctx& ctx, const json& v, const std::string& ptr, std::uint64_t lo,
                           std::uint64_t hi) {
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

// A number stored as a float: a value inside an open range in double can still round to
// its bound in float (a radius of 1e-50 becomes 0), which the bound is there to exclude.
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

// A JSON object being read: checks its keys against the allowed ones and reads optional
// and required members with their JSON pointers.
class Obj {
public:
    Obj(const Ctx& ctx, const json& j, std::string ptr) : ctx_(ctx), j_(j), ptr_(std::move(ptr)) {
        if (!j_.is_object()) ctx_.fail(ptr_, "must be an object (got " + describe(j_) + ")");
    }

    const Ctx& ctx() const { return ctx_; }
    const std::string& ptr() const { return ptr_; }

    // Refuses every key that is not in `allowed`. A key in `misplaced` is a key of the
    // format that does not belong here; it is refused with the reason given.
    void allow(const std::vector<std::string_view>& allowed,
               const std::vector<std::pair<std::string_view, std::string>>& misplaced = {}) const {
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

    bool has(std::string_view key) const { return j_.contains(key); }
    const json* find(std::string_view key) const {
        const auto it = j_.find(key);
        return it == j_.end() ? nullptr : &*it;
    }
    const json& require(std::string_view key, const std::string& what = "") const {
        const json* v = find(key);
        if (v == nullptr) {
            ctx_.fail(child(key), "required key is missing" + (what.empty() ? "" : ": " + what));
        }
        return *v;
    }
    std::string child(std::string_view key) const { return ptr_ + "/" + pointer_token(key); }

    void opt(std::string_view key, float& out, const Range& r) const {
        if (const json* v = find(key)) out = read_float(ctx_, *v, child(key), r);
    }
    void opt(std::string_view key, double& out, const Range& r) const {
        if (const json* v = find(key)) out = read_number(ctx_, *v, child(key), r);
    }
    void opt(std::string_view key, glm::vec3& out, const Range& r) const {
        if (const json* v = find(key)) out = read_vec3(ctx_, *v, child(key), r);
    }
    void opt(std::string_view key, bool& out) const {
        if (const json* v = find(key)) out = read_bool(ctx_, *v, child(key));
    }
    void opt_uint(std::string_view key, std::uint32_t& out, std::uint64_t lo,
                  std::uint64_t hi) const {
        if (const json* v = find(key)) {
            out = static_cast<std::uint32_t>(read_integer(ctx_, *v, child(key), lo, hi));
        }
    }
    float req_float(std::string_view key, const Range& r) const {
        return read_float(ctx_, require(key), child(key), r);
    }
    double req_double(std::string_view key, const Range& r) const {
        return read_number(ctx_, require(key), child(key), r);
    }
    glm::vec3 req_vec3(std::string_view key, const Range& r) const {
        return read_vec3(ctx_, require(key), child(key), r);
    }

private:
    const Ctx& ctx_;
    const json& j_;
    std::string ptr_;
};

// Checks an array's type and size before anything walks it.
void check_array(const Ctx& ctx, const json& v, const std::string& ptr, std::string_view what,
                 std::size_t max_count, std::string_view limit_name) {
    if (!v.is_array()) {
        ctx.fail(ptr, "must be an array of " + std::string(what) + " (got " + describe(v) + ")");
    }
    if (v.size() > max_count) {
        ctx.fail(ptr, "has " + std::to_string(v.size()) + " " + std::string(what) + "; at most " +
                          std::to_string(max_count) + " are allowed (" + std::string(limit_name) +
                          ")");
    }
}

constexpr Range k_coord = closed(-k_max_coord, k_max_coord);
constexpr Range k_tint = closed(0.0, k_max_tint);
constexpr Range k_albedo = closed(0.0, 1.0);
constexpr Range k_fov = open(0.0, 179.0);
constexpr Range k_rotation = closed(-k_max_rotation_deg, k_max_rotation_deg);
constexpr Range k_size = open_closed(0.0, k_max_coord);  // half extents, radii
constexpr Range k_coefficient = closed(0.0, k_max_medium_coefficient_per_m);
constexpr Range k_hg_g = open(-1.0, 1.0);

// ---- Sections ------------------------------------------------------------------------

// A view needs a direction. Vertical views are fine: make_camera() then puts -Z (north) at
// the top of the image.
void check_view(const Ctx& ctx, const std::string& target_ptr, glm::vec3 position,
                glm::vec3 target) {
    const glm::dvec3 d = glm::dvec3(target) - glm::dvec3(position);
    const double len = glm::length(d);
    if (!(len >= k_min_view_distance_m)) {
        ctx.fail(target_ptr,
                 "must differ from the camera position (the view direction is "
                 "target - position; they are " +
                     format_number(len) + " m apart)");
    }
}

void parse_camera(const Obj& o, CameraDesc& c) {
    const Ctx& ctx = o.ctx();
    o.allow({"position", "target", "fov", "near", "exposure", "jitter", "fps", "path"});
    o.opt("fov", c.fov_y_deg, k_fov);
    o.opt("near", c.near_m, open_closed(0.0, k_max_near_m));
    o.opt("exposure", c.exposure_ev100, closed(k_min_exposure_ev100, k_max_exposure_ev100));
    o.opt("jitter", c.jitter);
    o.opt("fps", c.fps, open_closed(0.0, k_max_fps));

    const json* path = o.find("path");
    if (path == nullptr) {
        o.opt("position", c.position, k_coord);
        o.opt("target", c.target, k_coord);
        check_view(ctx, o.child("target"), c.position, c.target);
        return;
    }
    // Both would be ambiguous: the path's keys set the pose of every frame.
    for (std::string_view key : {"position", "target"}) {
        if (o.has(key)) {
            ctx.fail(o.child(key), "not allowed together with " + o.child("path") +
                                       ": the path's keys set the camera " + std::string(key));
        }
    }
    const std::string path_ptr = o.child("path");
    check_array(ctx, *path, path_ptr, "camera keys", k_max_camera_keys, "k_max_camera_keys");
    if (path->empty()) {
        ctx.fail(path_ptr, "must hold at least 1 key (leave \"path\" out for a static camera)");
    }
    c.path.reserve(path->size());
    for (std::size_t i = 0; i < path->size(); ++i) {
        const Obj k(ctx, (*path)[i], index_pointer(path_ptr, i));
        k.allow({"time", "position", "target", "fov"});
        CameraKey key;
        key.time_s = k.req_double("time", closed(0.0, k_max_time_s));
        key.position = k.req_vec3("position", k_coord);
        key.target = k.req_vec3("target", k_coord);
        key.fov_y_deg = c.fov_y_deg;  // /camera/fov is the default of every key
        k.opt("fov", key.fov_y_deg, k_fov);
        if (i > 0 && !(key.time_s > c.path.back().time_s)) {
            ctx.fail(k.child("time"), "must be greater than the previous key's time (" +
                                          format_number(c.path.back().time_s) +
                                          "): keys are sorted by strictly increasing time "
                                          "(got " +
                                          format_number(key.time_s) + ")");
        }
        check_view(ctx, k.child("target"), key.position, key.target);
        c.path.push_back(key);
    }
}

// A direction towards a light (`what`: "the sun"), normalised; refuses a zero vector.
glm::vec3 read_light_direction(const Obj& o, std::string_view key, std::string_view what) {
    const glm::dvec3 d = glm::dvec3(o.req_vec3(key, k_coord));
    const double len = glm::length(d);
    if (!(len > 1.0e-9)) {
        o.ctx().fail(o.child(key), "must be a non-zero vector (it points from the ground towards " +
                                       std::string(what) + " and is normalised on load)");
    }
    // A vector already unit to float precision is kept as written, so that a written
    // scene reads back bit for bit.
    return std::fabs(len - 1.0) <= 1.0e-6 ? glm::vec3(d) : glm::vec3(d / len);
}

constexpr Range k_angular_radius = open_closed(0.0, k_max_angular_radius_deg);

void parse_sun(const Obj& o, SunDesc& sun) {
    o.allow({"direction", "illuminance", "color", "angular_radius"});
    if (o.has("direction")) sun.direction = read_light_direction(o, "direction", "the sun");
    o.opt("illuminance", sun.illuminance_lux, closed(0.0, k_max_illuminance_lux));
    o.opt("color", sun.color, k_tint);
    o.opt("angular_radius", sun.angular_radius_deg, k_angular_radius);
}

void parse_moon(const Obj& o, MoonDesc& moon) {
    o.allow({"direction", "illuminance", "color", "angular_radius"});
    moon.enabled = true;  // the object's presence enables the moon
    if (o.has("direction")) moon.direction = read_light_direction(o, "direction", "the moon");
    o.opt("illuminance", moon.illuminance_lux, closed(0.0, k_max_moon_illuminance_lux));
    o.opt("color", moon.color, k_tint);
    o.opt("angular_radius", moon.angular_radius_deg, k_angular_radius);
}

// ---- Atmosphere ----------------------------------------------------------------------

constexpr Range k_planet_radius = closed(k_min_planet_radius_m, k_max_planet_radius_m);
constexpr Range k_atmosphere_coefficient = closed(0.0, k_max_atmosphere_coefficient_per_m);
constexpr Range k_scale_height = open_closed(0.0, k_max_atmosphere_length_m);

// An RGB coefficient written as [r, g, b] or as one number for all three channels.
glm::vec3 read_rgb_or_scalar(const Ctx& ctx, const json& v, const std::string& ptr,
                             const Range& r) {
    if (v.is_number()) return glm::vec3(read_float(ctx, v, ptr, r));
    if (!v.is_array() || v.size() != 3) {
        ctx.fail(ptr, "must be a number or an array of 3 numbers (got " + describe(v) + ")");
    }
    return read_vec3(ctx, v, ptr, r);
}

// "top_radius (6420000 m)", or "top_radius (6420000 m, the default)" when not in the file.
std::string stated(const Obj& o, std::string_view key, double value) {
    return std::string(key) + " (" + format_number(value) + " m" +
           (o.has(key) ? "" : ", the default") + ")";
}

void parse_atmosphere(const Ctx& ctx, const json& v, const std::string& ptr, AtmosphereDesc& a) {
    a = AtmosphereDesc{};
    a.enabled = true;  // presence enables it; "earth" is every default
    if (v.is_string()) {
        read_enum(ctx, v, ptr, "atmosphere preset", {std::pair{std::string_view("earth"), 0}});
        return;
    }
    if (!v.is_object()) {
        ctx.fail(ptr, "must be an object, the preset \"earth\" or null (got " + describe(v) + ")");
    }
    const Obj o(ctx, v, ptr);
    const auto key_of = [](std::string_view owners) {
        return "is not a key of /atmosphere; it is a key of " + std::string(owners);
    };
    o.allow({"bottom_radius", "top_radius", "rayleigh", "mie", "ozone", "ground_albedo",
             "origin_altitude"},
            {{"scattering", key_of("/atmosphere/rayleigh and /atmosphere/mie")},
             {"scale_height", key_of("/atmosphere/rayleigh and /atmosphere/mie")},
             {"extinction", key_of("/atmosphere/mie")},
             {"g", key_of("/atmosphere/mie")},
             {"absorption", key_of("/atmosphere/ozone")},
             {"peak_altitude", key_of("/atmosphere/ozone")},
             {"half_width", key_of("/atmosphere/ozone")},
             {"albedo", "is not a key of /atmosphere; the ground's is \"ground_albedo\""}});

    // The planet: a sphere of bottom_radius (the ground) inside one of top_radius.
    o.opt("bottom_radius", a.bottom_radius_m, k_planet_radius);
    o.opt("top_radius", a.top_radius_m, k_planet_radius);
    const double bottom = a.bottom_radius_m;
    const double top = a.top_radius_m;
    const double thickness = top - bottom;
    const std::string radius_ptr = o.child(o.has("top_radius") ? "top_radius" : "bottom_radius");
    const std::string radii =
        stated(o, "top_radius", top) + " and " + stated(o, "bottom_radius", bottom);
    if (!(thickness > 0.0)) {
        ctx.fail(radius_ptr,
                 "the top of the atmosphere must be above the ground: top_radius must be greater "
                 "than bottom_radius (got " +
                     radii + ")");
    }
    if (thickness < k_min_atmosphere_thickness_ratio * bottom) {
        ctx.fail(
            radius_ptr,
            "the atmosphere (top_radius - bottom_radius = " + format_number(thickness) +
                " m) must be at least " + format_number(k_min_atmosphere_thickness_ratio) +
                " x bottom_radius = " + format_number(k_min_atmosphere_thickness_ratio * bottom) +
                " m thick, so that its top and the ground stay distinct as 32-bit floats "
                "(got " +
                radii + ")");
    }
    if (thickness > k_max_atmosphere_thickness_ratio * bottom) {
        ctx.fail(radius_ptr,
                 "the atmosphere (top_radius - bottom_radius = " + format_number(thickness) +
                     " m) must be at most bottom_radius = " + format_number(bottom) +
                     " m thick, i.e. top_radius <= 2 x bottom_radius (Earth's is under 1 % of "
                     "its radius; got " +
                     radii + ")");
    }

    if (const json* r = o.find("rayleigh")) {
        const Obj ro(ctx, *r, o.child("rayleigh"));
        const std::string pure =
            "does not apply to Rayleigh scattering: air molecules scatter without absorbing, "
            "so its extinction is its \"scattering\"";
        ro.allow({"scattering", "scale_height"},
                 {{"extinction", pure},
                  {"absorption", pure},
                  {"g",
                   "does not apply to Rayleigh scattering: its phase function is fixed, "
                   "3 / (16 pi) (1 + cos^2 theta)"}});
        ro.opt("scattering", a.rayleigh_scattering, k_atmosphere_coefficient);
        ro.opt("scale_height", a.rayleigh_scale_height_m, k_scale_height);
    }

    if (const json* m = o.find("mie")) {
        const Obj mo(ctx, *m, o.child("mie"));
        mo.allow({"scattering", "extinction", "scale_height", "g"},
                 {{"absorption",
                   "does not apply to Mie: give \"extinction\" (>= \"scattering\"); the "
                   "absorption is extinction - scattering"},
                  {"phase",
                   "does not apply to Mie: its phase function is Henyey-Greenstein "
                   "with asymmetry \"g\""}});
        if (const json* sv = mo.find("scattering")) {
            a.mie_scattering =
                read_rgb_or_scalar(ctx, *sv, mo.child("scattering"), k_atmosphere_coefficient);
        }
        if (const json* ev = mo.find("extinction")) {
            a.mie_extinction =
                read_rgb_or_scalar(ctx, *ev, mo.child("extinction"), k_atmosphere_coefficient);
        }
        mo.opt("scale_height", a.mie_scale_height_m, k_scale_height);
        // |g| = 1 is a delta lobe that HG cannot normalise.
        mo.opt("g", a.mie_g, k_hg_g);
        for (int i = 0; i < 3; ++i) {
            if (a.mie_extinction[i] >= a.mie_scattering[i]) continue;
            static constexpr const char* channel[] = {"red", "green", "blue"};
            // The key the file gave (an array element where it is an array).
            const json* ev = mo.find("extinction");
            const std::string key = ev != nullptr ? "extinction" : "scattering";
            const json* kv = ev != nullptr ? ev : mo.find("scattering");
            const std::string where =
                kv->is_array() ? index_pointer(mo.child(key), static_cast<std::size_t>(i))
                               : mo.child(key);
            ctx.fail(where,
                     "Mie extinction must be >= Mie scattering in every channel (the "
                     "difference is absorption); in the " +
                         std::string(channel[i]) + " channel extinction is " +
                         format_number(shortest(a.mie_extinction[i])) +
                         (ev != nullptr ? "" : " (the default)") + " and scattering " +
                         format_number(shortest(a.mie_scattering[i])));
        }
    }

    if (const json* z = o.find("ozone")) {
        const Obj zo(ctx, *z, o.child("ozone"));
        zo.allow({"absorption", "peak_altitude", "half_width"},
                 {{"scattering", "does not apply to ozone: it only absorbs (\"absorption\")"}});
        zo.opt("absorption", a.ozone_absorption, k_atmosphere_coefficient);
        zo.opt("peak_altitude", a.ozone_peak_altitude_m, closed(0.0, k_max_atmosphere_length_m));
        zo.opt("half_width", a.ozone_half_width_m, k_scale_height);
    }
    // The tent must lie within the atmosphere; without ozone its placement does not matter.
    const bool has_ozone =
        a.ozone_absorption.x > 0.0f || a.ozone_absorption.y > 0.0f || a.ozone_absorption.z > 0.0f;
    const double tent_lo = double{a.ozone_peak_altitude_m} - double{a.ozone_half_width_m};
    const double tent_hi = double{a.ozone_peak_altitude_m} + double{a.ozone_half_width_m};
    if (has_ozone && (tent_lo < 0.0 || tent_hi > thickness)) {
        std::string where = radius_ptr;
        if (const json* z = o.find("ozone")) {
            const Obj zo(ctx, *z, o.child("ozone"));
            if (zo.has("peak_altitude")) {
                where = zo.child("peak_altitude");
            } else if (zo.has("half_width")) {
                where = zo.child("half_width");
            }
        }
        ctx.fail(where,
                 "the ozone layer must lie within the atmosphere: peak_altitude +- "
                 "half_width spans " +
                     format_number(tent_lo) + " m to " + format_number(tent_hi) +
                     " m, which must lie between 0 m (the ground) and " + format_number(thickness) +
                     " m (the top, top_radius - bottom_radius); give ozone absorption "
                     "[0, 0, 0] for an atmosphere without ozone");
    }

    o.opt("ground_albedo", a.ground_albedo, k_albedo);
    o.opt("origin_altitude", a.origin_altitude_m,
          closed(-k_max_origin_altitude_m, k_max_origin_altitude_m));
    if (!(double{a.origin_altitude_m} > -bottom)) {
        ctx.fail(o.child("origin_altitude"),
                 "must be above the planet's centre, > -bottom_radius = " + format_number(-bottom) +
                     " m (got " + format_number(shortest(a.origin_altitude_m)) + ")");
    }
}

void parse_lights(const Ctx& ctx, const json& v, const std::string& ptr,
                  std::vector<PointLight>& lights) {
    check_array(ctx, v, ptr, "lights", SceneLimits::max_point_lights,
                "SceneLimits::max_point_lights");
    lights.reserve(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
        const Obj o(ctx, v[i], index_pointer(ptr, i));
        const std::vector<std::string_view> keys = {"type",      "position", "color",
                                                    "intensity", "range",    "shadows"};
        // The type before the keys, so that another light type's keys are not reported as
        // unknown; but a misspelt "type" is reported as the typo, not as missing.
        if (!o.has("type")) o.allow(keys);
        enum class LightType { point };
        read_enum(ctx, o.require("type", "one of: point"), o.child("type"), "light type",
                  {std::pair{std::string_view("point"), LightType::point}});
        o.allow(keys);
        PointLight light;
        light.position = o.req_vec3("position", k_coord);
        o.opt("color", light.color, k_tint);
        o.opt("intensity", light.intensity_cd, closed(0.0, k_max_intensity_cd));
        o.opt("range", light.range_m, open_closed(0.0, k_max_coord));
        o.opt("shadows", light.shadows);
        lights.push_back(light);
    }
}

void parse_terrain(const Obj& o, TerrainDesc& t, const std::string& base_dir) {
    const Ctx& ctx = o.ctx();
    t.enabled = true;
    const std::vector<std::string_view> common = {"metres_per_texel", "height_min", "height_max",
                                                  "albedo"};
    std::vector<std::string_view> allowed = common;
    if (o.has("heightmap")) {
        const std::string why =
            "applies to procedural terrain only; this terrain reads its "
            "heights from \"heightmap\"";
        allowed.push_back("heightmap");
        o.allow(allowed,
                {{"seed", why}, {"resolution", why}, {"octaves", why}, {"feature_size", why}});
        const std::string ptr = o.child("heightmap");
        t.heightmap = read_string(ctx, o.require("heightmap"), ptr);
        if (t.heightmap.empty()) ctx.fail(ptr, "must be a non-empty path to a 16-bit PNG");
        // Checked here so that the error names the key; the PNG itself is read (and its
        // format and size checked) by build_heightfield().
        const std::string resolved = resolve_scene_path(base_dir, t.heightmap);
        std::error_code ec;
        const std::filesystem::file_status status = std::filesystem::status(resolved, ec);
        if (!std::filesystem::exists(status)) {
            ctx.fail(ptr, "heightmap file not found: " + resolved);
        }
        if (!std::filesystem::is_regular_file(status)) {
            ctx.fail(ptr, "heightmap is not a regular file: " + resolved);
        }
    } else {
        allowed.insert(allowed.end(), {"seed", "resolution", "octaves", "feature_size"});
        o.allow(allowed);
        t.heightmap.clear();
        o.opt_uint("seed", t.seed, 0, std::numeric_limits<std::uint32_t>::max());
        o.opt_uint("resolution", t.resolution, 2, SceneLimits::max_terrain_resolution);
        std::uint32_t octaves = static_cast<std::uint32_t>(t.octaves);
        o.opt_uint("octaves", octaves, 1, k_max_terrain_octaves);
        t.octaves = static_cast<int>(octaves);
        o.opt("feature_size", t.feature_size_m, open_closed(0.0, k_max_coord));
    }
    o.opt("metres_per_texel", t.metres_per_texel,
          closed(k_min_metres_per_texel, k_max_metres_per_texel));
    o.opt("height_min", t.height_min_m, k_coord);
    o.opt("height_max", t.height_max_m, k_coord);
    o.opt("albedo", t.albedo, k_albedo);
    if (!(t.height_max_m > t.height_min_m)) {
        ctx.fail(o.child(o.has("height_max") ? "height_max" : "height_min"),
                 "height_max (" + format_number(t.height_max_m) +
                     ") must be greater than height_min (" + format_number(t.height_min_m) + ")");
    }
    if (t.heightmap.empty()) {
        const double half_extent = 0.5 * (t.resolution - 1.0) * t.metres_per_texel;
        if (half_extent > k_max_coord) {
            ctx.fail(
                o.child("metres_per_texel"),
                "the terrain reaches " + format_number(half_extent) +
                    " m from the origin ((resolution - 1) x metres_per_texel / 2); coordinates "
                    "are limited to " +
                    format_number(k_max_coord) + " m");
        }
    }
}

std::string_view shape_name(SdfShape s) {
    switch (s) {
        case SdfShape::box:
            return "box";
        case SdfShape::sphere:
            return "sphere";
        case SdfShape::capsule:
            return "capsule";
    }
    return "?";
}

void parse_primitive(const Obj& o, SdfPrimitive& p) {
    const Ctx& ctx = o.ctx();
    // A misspelt "shape" is reported as the typo, not as missing.
    if (!o.has("shape")) {
        o.allow(
            {"shape", "op", "albedo", "center", "half_extents", "rotation_y", "radius", "a", "b"});
    }
    p.shape = read_enum(ctx, o.require("shape", "one of: box, sphere, capsule"), o.child("shape"),
                        "shape",
                        {std::pair{std::string_view("box"), SdfShape::box},
                         std::pair{std::string_view("sphere"), SdfShape::sphere},
                         std::pair{std::string_view("capsule"), SdfShape::capsule}});
    const std::string_view shape = shape_name(p.shape);
    // Keys of other shapes are refused with that reason rather than as unknown, so that
    // a sphere given "half_extents" says why.
    const auto not_for = [&](std::string_view key, std::string_view owners) {
        return std::pair{key, std::string("does not apply to a ") + std::string(shape) +
                                  " (it is a key of: " + std::string(owners) + ")"};
    };
    switch (p.shape) {
        case SdfShape::box:
            o.allow({"shape", "op", "albedo", "center", "half_extents", "rotation_y", "radius"},
                    {not_for("a", "capsule"), not_for("b", "capsule")});
            break;
        case SdfShape::sphere:
            o.allow({"shape", "op", "albedo", "center", "radius"},
                    {not_for("half_extents", "box"), not_for("rotation_y", "box"),
                     not_for("a", "capsule"), not_for("b", "capsule")});
            break;
        case SdfShape::capsule:
            o.allow({"shape", "op", "albedo", "a", "b", "radius"},
                    {not_for("center", "box, sphere"), not_for("half_extents", "box"),
                     not_for("rotation_y", "box")});
            break;
    }
    if (const json* op = o.find("op")) {
        p.op = read_enum(ctx, *op, o.child("op"), "op",
                         {std::pair{std::string_view("union"), SdfOp::union_},
                          std::pair{std::string_view("subtract"), SdfOp::subtract}});
    }
    o.opt("albedo", p.albedo, k_albedo);
    switch (p.shape) {
        case SdfShape::box: {
            p.center = o.req_vec3("center", k_coord);
            p.half_extents = o.req_vec3("half_extents", k_size);
            o.opt("rotation_y", p.rotation_y_deg, k_rotation);
            // For a box the radius rounds the edges inside its extents; none unless asked.
            const float smallest = std::min({p.half_extents.x, p.half_extents.y, p.half_extents.z});
            p.radius_m = 0.0f;
            o.opt("radius", p.radius_m, closed(0.0, smallest));
            break;
        }
        case SdfShape::sphere:
            p.center = o.req_vec3("center", k_coord);
            p.radius_m = o.req_float("radius", k_size);
            break;
        case SdfShape::capsule:
            p.a = o.req_vec3("a", k_coord);
            p.b = o.req_vec3("b", k_coord);
            p.radius_m = o.req_float("radius", k_size);
            break;
    }
}

void parse_geometry(const Obj& o, GeometryDesc& g, const std::string& base_dir) {
    const Ctx& ctx = o.ctx();
    o.allow({"terrain", "primitives"});
    const json* terrain = o.find("terrain");
    if (terrain == nullptr || terrain->is_null()) {
        g.terrain.enabled = false;
    } else {
        parse_terrain(Obj(ctx, *terrain, o.child("terrain")), g.terrain, base_dir);
    }
    if (const json* prims = o.find("primitives")) {
        const std::string ptr = o.child("primitives");
        check_array(ctx, *prims, ptr, "primitives", SceneLimits::max_primitives,
                    "SceneLimits::max_primitives");
        g.primitives.reserve(prims->size());
        for (std::size_t i = 0; i < prims->size(); ++i) {
            SdfPrimitive p;
            parse_primitive(Obj(ctx, (*prims)[i], index_pointer(ptr, i)), p);
            g.primitives.push_back(p);
        }
    }
}

// {"g0": ..., "g1": ..., "w": ...}: mix(HG(g0), HG(g1), w); every key optional.
void parse_phase(const Obj& o, PhaseDesc& p) {
    o.allow({"g0", "g1", "w"});
    // |g| = 1 is a delta lobe that HG cannot normalise; the open range also refuses a
    // value such as 0.99999999 that rounds to 1 as a float.
    o.opt("g0", p.g0, k_hg_g);
    o.opt("g1", p.g1, k_hg_g);
    o.opt("w", p.w, closed(0.0, 1.0));
}

void parse_height_fog(const Obj& o, HeightFogDesc& f) {
    const std::string why =
        "applies to media volumes; height fog is given by \"density\" (its extinction "
        "at base_height) and \"albedo\"";
    o.allow({"density", "falloff", "base_height", "albedo", "phase"},
            {{"scattering", why}, {"absorption", why}, {"emission", why}});
    f.enabled = true;  // the object's presence enables the fog
    // Required: a fog without a density would silently be no fog at all.
    f.density_per_m = o.req_float("density", k_coefficient);
    o.opt("falloff", f.falloff_per_m, closed(0.0, k_max_fog_falloff_per_m));
    o.opt("base_height", f.base_height_m, k_coord);
    o.opt("albedo", f.albedo, k_albedo);
    if (const json* v = o.find("phase")) parse_phase(Obj(o.ctx(), *v, o.child("phase")), f.phase);
}

std::string_view volume_shape_name(VolumeShape s) {
    switch (s) {
        case VolumeShape::box:
            return "box";
        case VolumeShape::sphere:
            return "sphere";
    }
    return "?";
}

void parse_medium_volume(const Obj& o, MediumVolume& m, const std::string& base_dir) {
    const Ctx& ctx = o.ctx();
    const std::vector<std::string_view> common = {"shape", "center",  "scattering", "absorption",     "emission",
                                                  "phase", "density", "falloff",    "density_texture"};
    // Keys of surfaces or of the fog that people reach for: refused with the reason.
    const std::string coefficients =
        "does not apply to a medium volume: give \"scattering\" (sigma_s) and "
        "\"absorption\" (sigma_a) in 1/m";
    std::vector<std::pair<std::string_view, std::string>> misplaced = {
        {"albedo", coefficients + "; its albedo is scattering / (scattering + absorption)"},
        {"op", "does not apply to a medium volume: overlapping media add their coefficients"},
    };
    std::vector<std::string_view> allowed = common;
    // A misspelt "shape" is reported as the typo, not as missing.
    if (!o.has("shape")) {
        allowed.insert(allowed.end(), {"half_extents", "rotation_y", "rotation", "radius"});
        o.allow(allowed, misplaced);
        allowed = common;
    }
    m.shape = read_enum(ctx, o.require("shape", "one of: box, sphere"), o.child("shape"), "shape",
                        {std::pair{std::string_view("box"), VolumeShape::box},
                         std::pair{std::string_view("sphere"), VolumeShape::sphere}});
    const std::string_view shape = volume_shape_name(m.shape);
    // Keys of the other shape are refused with that reason rather than as unknown.
    const auto not_for = [&](std::string_view key, std::string_view owners) {
        return std::pair{key, std::string("does not apply to a ") + std::string(shape) +
                                  " (it is a key of: " + std::string(owners) + ")"};
    };
    switch (m.shape) {
        case VolumeShape::box:
            allowed.insert(allowed.end(), {"half_extents", "rotation_y", "rotation"});
            misplaced.push_back(not_for("radius", "sphere"));
            break;
        case VolumeShape::sphere:
            allowed.push_back("radius");
            misplaced.push_back(not_for("half_extents", "box"));
            misplaced.push_back(not_for("rotation_y", "box"));
            misplaced.push_back(not_for("rotation", "box"));
            break;
    }
    o.allow(allowed, misplaced);
    m.center = o.req_vec3("center", k_coord);
    switch (m.shape) {
        case VolumeShape::box:
            m.half_extents = o.req_vec3("half_extents", k_size);
            if (o.has("rotation") && o.has("rotation_y"))
                ctx.fail(o.child("rotation_y"), "give either \"rotation\" ([x, y, z] degrees) or \"rotation_y\", "
                                                 "not both");
            o.opt("rotation_y", m.rotation_y_deg, k_rotation);
            if (o.has("rotation")) {
                glm::vec3 r(0.0f);
                o.opt("rotation", r, k_rotation);
                m.rotation_x_deg = r.x;
                m.rotation_y_deg = r.y;
                m.rotation_z_deg = r.z;
            }
            break;
        case VolumeShape::sphere:
            m.radius_m = o.req_float("radius", k_size);
            break;
    }
    o.opt("density", m.density, closed(0.0, 1000.0));
    o.opt("falloff", m.falloff_m, closed(0.0, k_max_coord));
    if (!o.has("scattering") && !o.has("absorption")) {
        ctx.fail(o.child("scattering"),
                 "required key is missing: a medium volume needs \"scattering\" and/or "
                 "\"absorption\" (both default to 0, which would leave it without effect)");
    }
    o.opt("scattering", m.sigma_s, k_coefficient);
    o.opt("absorption", m.sigma_a, k_coefficient);
    o.opt("emission", m.emission, closed(0.0, k_max_emission));
    if (const json* t = o.find("density_texture"); t != nullptr && !t->is_null()) {
        const Obj d(ctx, *t, o.child("density_texture"));
        d.allow({"file", "slices", "scale", "offset", "scroll"});
        const std::string file_ptr = d.child("file");
        m.density_texture.file = read_string(ctx, d.require("file", "a greyscale PNG"), file_ptr);
        if (m.density_texture.file.empty()) ctx.fail(file_ptr, "must be a non-empty path to a greyscale PNG");
        d.opt_uint("slices", m.density_texture.slices, 2, SceneLimits::max_density_texture_side);
        if (!d.has("slices")) ctx.fail(d.child("slices"), "required key is missing: the number of z-slices stacked "
                                                       "top to bottom in the PNG");
        d.opt("scale", m.density_texture.scale, closed(-1e6, 1e6));
        d.opt("offset", m.density_texture.offset, closed(-1e6, 1e6));
        d.opt("scroll", m.density_texture.scroll, closed(-1e6, 1e6));
        const std::string resolved = resolve_scene_path(base_dir, m.density_texture.file);
        m.density_texture.texture = load_density_texture(resolved, m.density_texture.slices, ctx.source + ": " + file_ptr);
    }
    // The medium emits sigma_a * L_e per metre: L_e where sigma_a is 0 adds nothing, so it
    // is a mistake (emission meant as a coefficient, or the absorption forgotten).
    for (int i = 0; i < 3; ++i) {
        if (m.emission[i] > 0.0f && m.sigma_a[i] == 0.0f) {
            static constexpr const char* channel[] = {"red", "green", "blue"};
            ctx.fail(index_pointer(o.child("emission"), static_cast<std::size_t>(i)),
                     "must be 0 where absorption is 0 (the " + std::string(channel[i]) +
                         " channel of absorption is 0): a medium emits absorption x emission "
                         "per metre, so this emission would add no light; give that channel "
                         "an absorption > 0 or an emission of 0 (got " +
                         format_number(m.emission[i]) + ")");
        }
    }
    if (const json* v = o.find("phase")) parse_phase(Obj(ctx, *v, o.child("phase")), m.phase);
}

void parse_media(const Obj& o, MediaDesc& media, const std::string& base_dir) {
    const Ctx& ctx = o.ctx();
    o.allow({"height_fog", "volumes"});
    const json* fog = o.find("height_fog");
    if (fog == nullptr || fog->is_null()) {
        media.height_fog.enabled = false;
    } else {
        parse_height_fog(Obj(ctx, *fog, o.child("height_fog")), media.height_fog);
    }
    if (const json* volumes = o.find("volumes")) {
        const std::string ptr = o.child("volumes");
        check_array(ctx, *volumes, ptr, "medium volumes", SceneLimits::max_medium_volumes,
                    "SceneLimits::max_medium_volumes");
        media.volumes.reserve(volumes->size());
        for (std::size_t i = 0; i < volumes->size(); ++i) {
            MediumVolume m;
            parse_medium_volume(Obj(ctx, (*volumes)[i], index_pointer(ptr, i)), m, base_dir);
            media.volumes.push_back(m);
        }
        std::uint64_t texels = 0;
        for (std::size_t i = 0; i < media.volumes.size(); ++i) {
            if (!media.volumes[i].density_texture.texture) continue;
            texels += media.volumes[i].density_texture.texture->texels.size();
            if (texels > SceneLimits::max_density_texels)
                ctx.fail(index_pointer(ptr, i) + "/density_texture",
                         "the density textures hold more than " + std::to_string(SceneLimits::max_density_texels) +
                             " texels in all (SceneLimits::max_density_texels)");
        }
    }
}

void parse_output(const Obj& o, OutputDesc& out) {
    o.allow({"width", "height", "frames"});
    o.opt_uint("width", out.width, 1, SceneLimits::max_width);
    o.opt_uint("height", out.height, 1, SceneLimits::max_height);
    o.opt_uint("frames", out.frames, 1, SceneLimits::max_frames);
    const std::uint64_t pixels = std::uint64_t{out.width} * out.height;
    if (pixels > SceneLimits::max_pixels) {
        o.ctx().fail(o.ptr(), "width x height = " + std::to_string(out.width) + " x " +
                                  std::to_string(out.height) + " = " + std::to_string(pixels) +
                                  " pixels; at most " + std::to_string(SceneLimits::max_pixels) +
                                  " (8192 x 8192) are allowed (SceneLimits::max_pixels)");
    }
}

Scene parse_document(const Ctx& ctx, const json& root, const std::string& base_dir) {
    if (!root.is_object()) {
        ctx.fail("", "a scene file must be a JSON object {\"brume_scene\": 1, ...} (got " +
                         describe(root) + ")");
    }
    // The version first: a newer file's keys must not be reported as unknown.
    const auto version = root.find("brume_scene");
    if (version == root.end()) {
        ctx.fail("/brume_scene",
                 "required key is missing: a Brume scene file is a JSON object that starts "
                 "with \"brume_scene\": 1 (the format version)");
    }
    if (!version->is_number_integer()) {
        ctx.fail("/brume_scene",
                 "must be the integer format version 1 (got " + describe(*version) + ")");
    }
    if (*version != 1) {
        ctx.fail("/brume_scene", "scene format version " + version->dump() +
                                     " is not supported; this build of Brume reads version 1");
    }

    Scene scene;
    scene.version = 1;
    scene.source = ctx.source;
    scene.base_dir = base_dir;
    // A file without "geometry" or "terrain" has no terrain (TerrainDesc defaults it on).
    scene.geometry.terrain.enabled = false;

    const Obj o(ctx, root, "");
    o.allow({"$schema", "brume_scene", "camera", "sun", "moon", "atmosphere", "sky", "lights",
             "geometry", "media", "quality", "output"});
    // "$schema" lets editors find docs/scene.schema.json; Brume only checks its type.
    if (const json* schema = o.find("$schema")) read_string(ctx, *schema, o.child("$schema"));
    if (const json* v = o.find("camera")) parse_camera(Obj(ctx, *v, "/camera"), scene.camera);
    // SunDesc's default direction is not unit length; the scene's always is.
    scene.sun.direction = glm::normalize(scene.sun.direction);
    if (const json* v = o.find("sun")) parse_sun(Obj(ctx, *v, "/sun"), scene.sun);
    scene.moon.direction = glm::normalize(scene.moon.direction);
    if (const json* v = o.find("moon"); v != nullptr && !v->is_null()) {
        parse_moon(Obj(ctx, *v, "/moon"), scene.moon);
    }
    if (const json* v = o.find("atmosphere"); v != nullptr && !v->is_null()) {
        parse_atmosphere(ctx, *v, "/atmosphere", scene.atmosphere);
    }
    if (const json* v = o.find("sky")) {
        const Obj sky(ctx, *v, "/sky");
        sky.allow({"luminance", "ground_luminance"});
        sky.opt("luminance", scene.sky_luminance, closed(0.0, k_max_sky_luminance));
        sky.opt("ground_luminance", scene.ground_luminance, closed(0.0, k_max_sky_luminance));
    }
    if (const json* v = o.find("lights")) parse_lights(ctx, *v, "/lights", scene.lights);
    if (const json* v = o.find("geometry")) {
        parse_geometry(Obj(ctx, *v, "/geometry"), scene.geometry, base_dir);
    }
    if (const json* v = o.find("media")) parse_media(Obj(ctx, *v, "/media"), scene.media, base_dir);
    if (const json* v = o.find("quality")) {
        scene.quality = read_enum(ctx, *v, "/quality", "quality",
                                  {std::pair{std::string_view("low"), Quality::low},
                                   std::pair{std::string_view("medium"), Quality::medium},
                                   std::pair{std::string_view("high"), Quality::high},
                                   std::pair{std::string_view("ultra"), Quality::ultra}});
    }
    if (const json* v = o.find("output")) parse_output(Obj(ctx, *v, "/output"), scene.output);
    return scene;
}

// ---- JSON text -> DOM, with the checks the DOM cannot make afterwards -----------------

// Follows the parser's position as a JSON pointer, so that errors the DOM cannot show
// (duplicate keys: the DOM keeps only the last; a number that overflows a double: the
// parser throws without a position) still name the key.
class PathTracker {
public:
    explicit PathTracker(const Ctx& ctx) : ctx_(ctx) {}

    bool on_event(json::parse_event_t event, const json& parsed) {
        switch (event) {
            case json::parse_event_t::object_start:
            case json::parse_event_t::array_start:
                if (frames_.size() >= static_cast<std::size_t>(k_max_json_depth)) {
                    ctx_.fail(pointer(), "objects and arrays nest deeper than " +
                                             std::to_string(k_max_json_depth) + " levels");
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

json parse_json(const Ctx& ctx, const std::string& text) {
    PathTracker tracker(ctx);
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

}  // namespace

Scene parse_scene(const std::string& json_text, const std::string& source_name,
                  const std::string& base_dir) {
    const Ctx ctx{source_name};
    if (json_text.size() > k_max_scene_file_bytes) {
        ctx.fail("", "scene text is " + std::to_string(json_text.size()) + " bytes; at most " +
                         std::to_string(k_max_scene_file_bytes) +
                         " are allowed (k_max_scene_file_bytes)");
    }
    const json root = parse_json(ctx, json_text);
    try {
        return parse_document(ctx, root, base_dir);
    } catch (const json::exception& e) {
        // Every access is type-checked first; this is a safety net, not a code path.
        ctx.fail("", std::string("internal error while reading the scene: ") + e.what());
    }
}

Scene load_scene_file(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (status.type() == fs::file_type::not_found) throw Error(path + ": scene file not found");
    if (ec) throw Error(path + ": cannot access scene file: " + ec.message());
    if (fs::is_directory(status)) throw Error(path + ": is a directory, not a scene file");
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > k_max_scene_file_bytes) {
        throw Error(path + ": scene file is " + std::to_string(size) + " bytes; at most " +
                    std::to_string(k_max_scene_file_bytes) +
                    " are allowed (k_max_scene_file_bytes)");
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open scene file: " + std::strerror(errno));
    // Read in chunks up to the limit: a pipe or device has no size to check up front.
    std::string text;
    char chunk[1 << 16];
    while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
        text.append(chunk, static_cast<std::size_t>(in.gcount()));
        if (text.size() > k_max_scene_file_bytes) {
            throw Error(path + ": scene file is larger than " +
                        std::to_string(k_max_scene_file_bytes) + " bytes (k_max_scene_file_bytes)");
        }
    }
    if (in.bad()) throw Error(path + ": cannot read scene file: " + std::strerror(errno));
    std::string base_dir = fs::path(path).parent_path().string();
    if (base_dir.empty()) base_dir = ".";
    return parse_scene(text, path, base_dir);
}

Scene default_scene() {
    return parse_scene(k_default_scene_json, "<default>", "");
}

// ---- Writing -------------------------------------------------------------------------

namespace {

using ojson = nlohmann::ordered_json;

ojson vec(glm::vec3 v) {
    return ojson::array({shortest(v.x), shortest(v.y), shortest(v.z)});
}

// Like dump(2), but arrays of plain values stay on one line: "[0.0, 2.0, 10.0]".
void write_pretty(const ojson& j, int indent, std::string& out) {
    const std::string pad(static_cast<std::size_t>(indent) + 2, ' ');
    const std::string close_pad(static_cast<std::size_t>(indent), ' ');
    if (j.is_object() && !j.empty()) {
        out += "{\n";
        bool first = true;
        for (auto it = j.begin(); it != j.end(); ++it) {
            if (!first) out += ",\n";
            first = false;
            out += pad + ojson(it.key()).dump() + ": ";
            write_pretty(it.value(), indent + 2, out);
        }
        out += "\n" + close_pad + "}";
    } else if (j.is_array() && !j.empty() &&
               std::any_of(j.begin(), j.end(), [](const ojson& e) { return e.is_structured(); })) {
        out += "[\n";
        for (std::size_t i = 0; i < j.size(); ++i) {
            if (i > 0) out += ",\n";
            out += pad;
            write_pretty(j[i], indent + 2, out);
        }
        out += "\n" + close_pad + "]";
    } else if (j.is_array()) {
        out += "[";
        for (std::size_t i = 0; i < j.size(); ++i) out += (i > 0 ? ", " : "") + j[i].dump();
        out += "]";
    } else {
        out += j.dump();
    }
}

}  // namespace

std::string write_scene_json(const Scene& scene) {
    ojson root;
    root["brume_scene"] = 1;

    const CameraDesc& c = scene.camera;
    ojson& cam = root["camera"];
    if (c.path.empty()) {
        cam["position"] = vec(c.position);
        cam["target"] = vec(c.target);
    }
    cam["fov"] = shortest(c.fov_y_deg);
    cam["near"] = shortest(c.near_m);
    cam["exposure"] = shortest(c.exposure_ev100);
    cam["jitter"] = c.jitter;
    cam["fps"] = shortest(c.fps);
    if (!c.path.empty()) {
        ojson& keys = cam["path"] = ojson::array();
        for (const CameraKey& k : c.path) {
            keys.push_back({{"time", k.time_s},
                            {"position", vec(k.position)},
                            {"target", vec(k.target)},
                            {"fov", shortest(k.fov_y_deg)}});
        }
    }

    root["sun"] = {{"direction", vec(scene.sun.direction)},
                   {"illuminance", shortest(scene.sun.illuminance_lux)},
                   {"color", vec(scene.sun.color)},
                   {"angular_radius", shortest(scene.sun.angular_radius_deg)}};
    const MoonDesc& moon = scene.moon;
    if (!moon.enabled) {
        root["moon"] = nullptr;
    } else {
        root["moon"] = {{"direction", vec(moon.direction)},
                        {"illuminance", shortest(moon.illuminance_lux)},
                        {"color", vec(moon.color)},
                        {"angular_radius", shortest(moon.angular_radius_deg)}};
    }
    const AtmosphereDesc& a = scene.atmosphere;
    if (!a.enabled) {
        root["atmosphere"] = nullptr;
    } else {
        ojson& atm = root["atmosphere"];
        atm["bottom_radius"] = a.bottom_radius_m;
        atm["top_radius"] = a.top_radius_m;
        atm["rayleigh"] = {{"scattering", vec(a.rayleigh_scattering)},
                           {"scale_height", shortest(a.rayleigh_scale_height_m)}};
        atm["mie"] = {{"scattering", vec(a.mie_scattering)},
                      {"extinction", vec(a.mie_extinction)},
                      {"scale_height", shortest(a.mie_scale_height_m)},
                      {"g", shortest(a.mie_g)}};
        atm["ozone"] = {{"absorption", vec(a.ozone_absorption)},
                        {"peak_altitude", shortest(a.ozone_peak_altitude_m)},
                        {"half_width", shortest(a.ozone_half_width_m)}};
        atm["ground_albedo"] = vec(a.ground_albedo);
        atm["origin_altitude"] = shortest(a.origin_altitude_m);
    }
    root["sky"] = {{"luminance", vec(scene.sky_luminance)},
                   {"ground_luminance", vec(scene.ground_luminance)}};

    ojson& lights = root["lights"] = ojson::array();
    for (const PointLight& l : scene.lights) {
        lights.push_back({{"type", "point"},
                          {"position", vec(l.position)},
                          {"color", vec(l.color)},
                          {"intensity", shortest(l.intensity_cd)},
                          {"range", shortest(l.range_m)},
                          {"shadows", l.shadows}});
    }

    ojson& geometry = root["geometry"];
    const TerrainDesc& t = scene.geometry.terrain;
    if (!t.enabled) {
        geometry["terrain"] = nullptr;
    } else {
        ojson& terrain = geometry["terrain"];
        if (!t.heightmap.empty()) {
            terrain["heightmap"] = t.heightmap;
        } else {
            terrain["seed"] = t.seed;
            terrain["resolution"] = t.resolution;
            terrain["octaves"] = t.octaves;
            terrain["feature_size"] = shortest(t.feature_size_m);
        }
        terrain["metres_per_texel"] = shortest(t.metres_per_texel);
        terrain["height_min"] = shortest(t.height_min_m);
        terrain["height_max"] = shortest(t.height_max_m);
        terrain["albedo"] = vec(t.albedo);
    }
    ojson& prims = geometry["primitives"] = ojson::array();
    for (const SdfPrimitive& p : scene.geometry.primitives) {
        ojson j;
        j["shape"] = std::string(shape_name(p.shape));
        j["op"] = p.op == SdfOp::subtract ? "subtract" : "union";
        switch (p.shape) {
            case SdfShape::box:
                j["center"] = vec(p.center);
                j["half_extents"] = vec(p.half_extents);
                j["rotation_y"] = shortest(p.rotation_y_deg);
                j["radius"] = shortest(p.radius_m);
                break;
            case SdfShape::sphere:
                j["center"] = vec(p.center);
                j["radius"] = shortest(p.radius_m);
                break;
            case SdfShape::capsule:
                j["a"] = vec(p.a);
                j["b"] = vec(p.b);
                j["radius"] = shortest(p.radius_m);
                break;
        }
        j["albedo"] = vec(p.albedo);
        prims.push_back(std::move(j));
    }

    const auto phase = [](const PhaseDesc& p) {
        return ojson{{"g0", shortest(p.g0)}, {"g1", shortest(p.g1)}, {"w", shortest(p.w)}};
    };
    ojson& media = root["media"];
    const HeightFogDesc& fog = scene.media.height_fog;
    if (!fog.enabled) {
        media["height_fog"] = nullptr;
    } else {
        media["height_fog"] = {{"density", shortest(fog.density_per_m)},
                               {"falloff", shortest(fog.falloff_per_m)},
                               {"base_height", shortest(fog.base_height_m)},
                               {"albedo", vec(fog.albedo)},
                               {"phase", phase(fog.phase)}};
    }
    ojson& volumes = media["volumes"] = ojson::array();
    for (const MediumVolume& m : scene.media.volumes) {
        ojson j;
        j["shape"] = std::string(volume_shape_name(m.shape));
        j["center"] = vec(m.center);
        switch (m.shape) {
            case VolumeShape::box:
                j["half_extents"] = vec(m.half_extents);
                if (m.rotation_x_deg != 0.0f || m.rotation_z_deg != 0.0f)
                    j["rotation"] = vec(glm::vec3(m.rotation_x_deg, m.rotation_y_deg, m.rotation_z_deg));
                else
                    j["rotation_y"] = shortest(m.rotation_y_deg);
                break;
            case VolumeShape::sphere:
                j["radius"] = shortest(m.radius_m);
                break;
        }
        j["density"] = shortest(m.density);
        j["falloff"] = shortest(m.falloff_m);
        j["scattering"] = vec(m.sigma_s);
        j["absorption"] = vec(m.sigma_a);
        j["emission"] = vec(m.emission);
        j["phase"] = phase(m.phase);
        if (m.density_texture.texture && !m.density_texture.file.empty())
            j["density_texture"] = {{"file", m.density_texture.file},
                                    {"slices", m.density_texture.slices},
                                    {"scale", vec(m.density_texture.scale)},
                                    {"offset", vec(m.density_texture.offset)},
                                    {"scroll", vec(m.density_texture.scroll)}};
        volumes.push_back(std::move(j));
    }

    static constexpr const char* quality_names[] = {"low", "medium", "high", "ultra"};
    root["quality"] = quality_names[std::min(static_cast<std::uint32_t>(scene.quality), 3u)];
    root["output"] = {{"width", scene.output.width},
                      {"height", scene.output.height},
                      {"frames", scene.output.frames}};
    std::string out;
    write_pretty(root, 0, out);
    return out + "\n";
}

}  // namespace brume::scene
