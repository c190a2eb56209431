#include "assets/fog_recipe.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>

#include "brume/error.h"
#include "core/nearest_name.h"

namespace brume::assets {

namespace {

using json = nlohmann::json;

std::string describe(const json& v) {
    if (v.is_string()) return "a string";
    if (v.is_boolean()) return "a boolean";
    if (v.is_number()) return fmt::format("{}", v.dump());
    if (v.is_array()) return "an array";
    if (v.is_object()) return "an object";
    return "null";
}

// One JSON object being read: every key must be one it knows, and each is read with its
// range, the failures naming "<file>: <pointer>: <reason>".
class Reader {
public:
    Reader(const std::string& source, const json& j, std::string ptr,
           std::vector<std::string_view> keys)
        : source_(source), j_(j), ptr_(std::move(ptr)), keys_(std::move(keys)) {
        if (!j_.is_object()) fail(ptr_, "must be an object (got " + describe(j_) + ")");
        for (const auto& [key, value] : j_.items()) {
            if (std::find(keys_.begin(), keys_.end(), key) != keys_.end()) continue;
            const auto nearest = core::nearest_name(key, keys_);
            std::string expected;
            for (std::string_view k : keys_)
                expected += (expected.empty() ? "" : ", ") + std::string(k);
            const std::string shown = key.size() > 64 ? key.substr(0, 64) + "..." : key;
            fail(child(key),
                 nearest ? fmt::format("unknown key \"{}\" (did you mean \"{}\"?)", shown, *nearest)
                         : fmt::format("unknown key \"{}\"; expected one of: {}", shown, expected));
        }
    }

    [[noreturn]] void fail(const std::string& ptr, const std::string& reason) const {
        throw Error(fmt::format("{}: {}: {}", source_, ptr.empty() ? "/" : ptr, reason));
    }
    // A key of megabytes is named in messages by its first characters.
    std::string child(std::string_view key) const {
        return ptr_ + "/" +
               (key.size() > 64 ? std::string(key.substr(0, 64)) + "..." : std::string(key));
    }
    bool has(std::string_view key) const { return j_.contains(key); }
    const json& at(std::string_view key) const {
        if (!j_.contains(key)) fail(child(key), "is required");
        return j_.at(std::string(key));
    }

    // A number in [lo, hi] (or (lo, hi] when open_low).
    double number(std::string_view key, double lo, double hi, bool open_low = false) const {
        return number_at(at(key), child(key), lo, hi, open_low);
    }
    double number_or(std::string_view key, double fallback, double lo, double hi,
                     bool open_low = false) const {
        return has(key) ? number(key, lo, hi, open_low) : fallback;
    }
    double number_at(const json& v, const std::string& ptr, double lo, double hi,
                     bool open_low) const {
        if (!v.is_number()) fail(ptr, "must be a number (got " + describe(v) + ")");
        const double x = v.get<double>();
        if (!std::isfinite(x) || (open_low ? !(x > lo) : !(x >= lo)) || !(x <= hi))
            fail(ptr, fmt::format("must be in {}{}, {}] (got {})", open_low ? "(" : "[", lo, hi,
                                  v.dump()));
        return x;
    }
    std::uint32_t integer(std::string_view key, std::uint32_t fallback, std::uint32_t lo,
                          std::uint32_t hi) const {
        if (!has(key)) return fallback;
        const json& v = at(key);
        if (!v.is_number_integer() || v.get<std::int64_t>() < lo || v.get<std::int64_t>() > hi)
            fail(child(key), fmt::format("must be an integer in [{}, {}] (got {})", lo, hi,
                                         v.is_number() ? v.dump() : describe(v)));
        return std::uint32_t(v.get<std::int64_t>());
    }
    glm::dvec3 vec3(std::string_view key, double lo, double hi, bool open_low = false) const {
        const json& v = at(key);
        if (!v.is_array() || v.size() != 3)
            fail(child(key), "must be an array of 3 numbers (got " + describe(v) + ")");
        glm::dvec3 out;
        for (int i = 0; i < 3; ++i)
            out[i] = number_at(v[std::size_t(i)], child(key) + "/" + std::to_string(i), lo, hi,
                               open_low);
        return out;
    }
    std::string choice(std::string_view key, std::vector<std::string_view> options,
                       std::string_view fallback) const {
        if (!has(key)) {
            if (fallback.empty()) at(key);
            return std::string(fallback);
        }
        const json& v = at(key);
        std::string list;
        for (auto o : options) list += (list.empty() ? "" : ", ") + std::string(o);
        if (!v.is_string())
            fail(child(key), "must be one of: " + list + " (got " + describe(v) + ")");
        const auto& s = v.get_ref<const std::string&>();
        if (std::find(options.begin(), options.end(), s) == options.end())
            fail(child(key), fmt::format("unknown value \"{}\"; expected one of: {}", s, list));
        return s;
    }
    const json& value() const { return j_; }
    const std::string& ptr() const { return ptr_; }

private:
    const std::string& source_;
    const json& j_;
    std::string ptr_;
    std::vector<std::string_view> keys_;
};

constexpr double big = RecipeLimits::max_coordinate;

RecipeShape read_shape(const std::string& source, const json& j, const std::string& ptr) {
    // The type decides the keys, so it is read first.
    if (!j.is_object())
        throw Error(fmt::format("{}: {}: must be an object (got {})", source, ptr, describe(j)));
    RecipeShape s;
    const std::vector<std::string_view> types = {"sphere", "box", "torus", "capsule"};
    if (!j.contains("type"))
        throw Error(fmt::format("{}: {}/type: is required, one of: sphere, box, torus, capsule",
                                source, ptr));
    const json& type = j.at("type");
    const std::string t = type.is_string() ? type.get<std::string>() : std::string();
    if (std::find(types.begin(), types.end(), t) == types.end())
        throw Error(
            fmt::format("{}: {}/type: unknown shape {}; expected one of: sphere, box, "
                        "torus, capsule",
                        source, ptr, type.is_string() ? "\"" + t + "\"" : describe(type)));
    std::vector<std::string_view> keys = {"type", "op", "blend"};
    if (t == "sphere") keys.insert(keys.end(), {"center", "radius"});
    if (t == "box") keys.insert(keys.end(), {"center", "half_size", "rounding"});
    if (t == "torus") keys.insert(keys.end(), {"center", "major_radius", "minor_radius", "axis"});
    if (t == "capsule") keys.insert(keys.end(), {"a", "b", "radius"});
    const Reader r(source, j, ptr, keys);
    s.op = r.choice("op", {"union", "subtract"}, "union") == "union" ? RecipeShape::Op::add
                                                                     : RecipeShape::Op::subtract;
    s.blend = r.number_or("blend", 0.0, 0.0, big);
    if (t == "sphere") {
        s.type = RecipeShape::Type::sphere;
        s.center = r.vec3("center", -big, big);
        s.radius = r.number("radius", 0.0, big, true);
    } else if (t == "box") {
        s.type = RecipeShape::Type::box;
        s.center = r.vec3("center", -big, big);
        s.half_size = r.vec3("half_size", 0.0, big, true);
        const double smallest = std::min({s.half_size.x, s.half_size.y, s.half_size.z});
        s.rounding = r.number_or("rounding", 0.0, 0.0, smallest);
    } else if (t == "torus") {
        s.type = RecipeShape::Type::torus;
        s.center = r.vec3("center", -big, big);
        s.major_radius = r.number("major_radius", 0.0, big, true);
        s.radius = r.number("minor_radius", 0.0, big, true);
        const std::string axis = r.choice("axis", {"x", "y", "z"}, "y");
        s.axis = axis[0] - 'x';
    } else {
        s.type = RecipeShape::Type::capsule;
        s.a = r.vec3("a", -big, big);
        s.b = r.vec3("b", -big, big);
        s.radius = r.number("radius", 0.0, big, true);
    }
    return s;
}

double shape_distance(const RecipeShape& s, glm::dvec3 p) {
    switch (s.type) {
        case RecipeShape::Type::sphere:
            return glm::length(p - s.center) - s.radius;
        case RecipeShape::Type::box: {
            const glm::dvec3 q = glm::abs(p - s.center) - (s.half_size - s.rounding);
            return glm::length(glm::max(q, 0.0)) + std::min(std::max({q.x, q.y, q.z}), 0.0) -
                   s.rounding;
        }
        case RecipeShape::Type::torus: {
            const glm::dvec3 q = p - s.center;
            const double along = q[s.axis];
            const double across = std::sqrt(std::max(glm::dot(q, q) - along * along, 0.0));
            return std::hypot(across - s.major_radius, along) - s.radius;
        }
        case RecipeShape::Type::capsule: {
            const glm::dvec3 ab = s.b - s.a, ap = p - s.a;
            const double len2 = glm::dot(ab, ab);
            const double h = len2 > 0.0 ? std::clamp(glm::dot(ap, ab) / len2, 0.0, 1.0) : 0.0;
            return glm::length(ap - ab * h) - s.radius;
        }
    }
    return 0.0;
}

// Quilez's polynomial smooth minimum: min(a, b) less at most k / 4 where they are within k.
double smooth_min(double a, double b, double k) {
    if (k <= 0.0) return std::min(a, b);
    const double h = std::max(k - std::fabs(a - b), 0.0) / k;
    return std::min(a, b) - h * h * k * 0.25;
}

std::uint32_t hash3(std::int64_t x, std::int64_t y, std::int64_t z, std::uint32_t seed) {
    std::uint64_t h = std::uint64_t(x) * 0x9E3779B97F4A7C15ull ^
                      std::uint64_t(y) * 0xC2B2AE3D27D4EB4Full ^
                      std::uint64_t(z) * 0x165667B19E3779F9ull ^ (std::uint64_t(seed) << 32 | seed);
    h ^= h >> 33;
    h *= 0xFF51AFD7ED558CCDull;
    h ^= h >> 33;
    h *= 0xC4CEB9FE1A85EC53ull;
    h ^= h >> 33;
    return std::uint32_t(h);
}

// Value noise in [-1, 1]: random values at integer points, blended with a smoothstep.
double value_noise(glm::dvec3 p, std::uint32_t seed) {
    const glm::dvec3 f = glm::floor(p), t = p - f;
    const glm::dvec3 w = t * t * (3.0 - 2.0 * t);
    double sum = 0.0;
    for (int c = 0; c < 8; ++c) {
        const int ox = c & 1, oy = (c >> 1) & 1, oz = (c >> 2) & 1;
        const double v =
            hash3(std::int64_t(f.x) + ox, std::int64_t(f.y) + oy, std::int64_t(f.z) + oz, seed) /
                double(0xFFFFFFFFu) * 2.0 -
            1.0;
        sum += v * (ox ? w.x : 1 - w.x) * (oy ? w.y : 1 - w.y) * (oz ? w.z : 1 - w.z);
    }
    return sum;
}

}  // namespace

Recipe parse_recipe(const std::string& text, const std::string& source) {
    json j;
    // Each object's keys once, and no deeper nesting than a recipe has (a recipe is 4 deep).
    std::vector<std::vector<std::string>> keys;
    auto check = [&](int depth, json::parse_event_t event, json& parsed) {
        if (depth > 16)
            throw Error(fmt::format("{}: nested deeper than 16 levels: not a recipe", source));
        if (event == json::parse_event_t::object_start) keys.emplace_back();
        if (event == json::parse_event_t::object_end && !keys.empty()) keys.pop_back();
        if (event == json::parse_event_t::key && !keys.empty()) {
            const std::string key = parsed.get<std::string>();
            if (std::find(keys.back().begin(), keys.back().end(), key) != keys.back().end())
                throw Error(fmt::format("{}: duplicate key \"{}\" (each key once per object)",
                                        source, key));
            keys.back().push_back(key);
        }
        return true;
    };
    try {
        j = json::parse(text, check);
    } catch (const json::parse_error& e) {
        throw Error(fmt::format("{}: not valid JSON at byte {}: {}", source, e.byte, e.what()));
    }
    Recipe recipe;
    recipe.source = source;
    const Reader r(
        source, j, "",
        {"version", "voxel_size", "sample_spacing", "density", "falloff", "edge_noise", "shapes"});
    const json& version = r.at("version");
    if (!version.is_number_integer() || version.get<std::int64_t>() != 1)
        r.fail("/version", "must be 1, the recipe format this build reads (got " +
                               (version.is_number() ? version.dump() : describe(version)) + ")");
    if (r.has("voxel_size")) recipe.voxel_size = r.number("voxel_size", 0.0, big, true);
    if (r.has("sample_spacing")) recipe.sample_spacing = r.number("sample_spacing", 0.0, big, true);
    recipe.density = r.number_or("density", 1.0, 0.0, 1e6, true);
    recipe.falloff = r.number_or("falloff", 0.0, 0.0, big);
    if (r.has("edge_noise")) {
        const Reader n(source, r.at("edge_noise"), "/edge_noise",
                       {"amplitude", "wavelength", "octaves", "seed"});
        recipe.noise_amplitude = n.number("amplitude", 0.0, big);
        recipe.noise_wavelength = n.number("wavelength", 0.0, big, true);
        recipe.noise_octaves = n.integer("octaves", 1, 1, RecipeLimits::max_octaves);
        recipe.noise_seed = n.integer("seed", 0, 0, 0xFFFFFFFFu);
    }
    const json& shapes = r.at("shapes");
    if (!shapes.is_array() || shapes.empty() || shapes.size() > RecipeLimits::max_shapes)
        r.fail("/shapes",
               fmt::format("must be an array of 1 to {} shapes (got {})", RecipeLimits::max_shapes,
                           shapes.is_array() ? std::to_string(shapes.size()) + " shapes"
                                             : describe(shapes)));
    for (std::size_t i = 0; i < shapes.size(); ++i)
        recipe.shapes.push_back(read_shape(source, shapes[i], "/shapes/" + std::to_string(i)));
    if (recipe.shapes[0].op != RecipeShape::Op::add)
        r.fail("/shapes/0/op",
               "the first shape must be a union: there is nothing to subtract from");
    return recipe;
}

Recipe load_recipe(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(fmt::format("{}: cannot open the recipe", path));
    std::ostringstream ss;
    ss << in.rdbuf();
    return parse_recipe(ss.str(), path);
}

double recipe_distance(const Recipe& recipe, glm::dvec3 p) {
    double d = std::numeric_limits<double>::infinity();
    for (const RecipeShape& s : recipe.shapes) {
        const double e = shape_distance(s, p);
        d = s.op == RecipeShape::Op::add ? (std::isinf(d) ? e : smooth_min(d, e, s.blend))
                                         : -smooth_min(-d, e, s.blend);
    }
    if (recipe.noise_amplitude > 0.0) {
        double sum = 0.0, weight = 0.0, amp = 1.0;
        glm::dvec3 q = p / recipe.noise_wavelength;
        for (std::uint32_t o = 0; o < recipe.noise_octaves; ++o) {
            sum += amp * value_noise(q, recipe.noise_seed + o);
            weight += amp;
            amp *= 0.5;
            q *= 2.0;
        }
        d += recipe.noise_amplitude * sum / weight;
    }
    return d;
}

double recipe_density(const Recipe& recipe, glm::dvec3 p) {
    const double d = recipe_distance(recipe, p);
    if (recipe.falloff > 0.0) return recipe.density * std::clamp(-d / recipe.falloff, 0.0, 1.0);
    return d < 0.0 ? recipe.density : 0.0;
}

FineVolume recipe_volume(const Recipe& recipe, double voxel_size) {
    const double f = recipe.sample_spacing.value_or(voxel_size / 4.0);
    // Bounds: the union shapes' boxes, grown by what blending (k / 4 each) and noise add.
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
    double grow = recipe.noise_amplitude + f;
    for (const RecipeShape& s : recipe.shapes) {
        grow += s.blend * 0.25;
        if (s.op != RecipeShape::Op::add) continue;
        glm::dvec3 a, b;
        switch (s.type) {
            case RecipeShape::Type::sphere:
                a = s.center - s.radius, b = s.center + s.radius;
                break;
            case RecipeShape::Type::box:
                a = s.center - s.half_size, b = s.center + s.half_size;
                break;
            case RecipeShape::Type::torus:
                a = s.center - (s.major_radius + s.radius),
                b = s.center + (s.major_radius + s.radius);
                a[s.axis] = s.center[s.axis] - s.radius, b[s.axis] = s.center[s.axis] + s.radius;
                break;
            case RecipeShape::Type::capsule:
                a = glm::min(s.a, s.b) - s.radius, b = glm::max(s.a, s.b) + s.radius;
                break;
        }
        lo = glm::min(lo, a), hi = glm::max(hi, b);
    }
    lo -= grow, hi += grow;
    // Samples on a grid of spacing f aligned to whole multiples of f.
    const glm::dvec3 start = glm::floor(lo / f) * f;
    const glm::dvec3 count = glm::ceil((hi - start) / f);
    const double total = count.x * count.y * count.z;
    if (!(total <= double(RecipeLimits::max_samples)))
        throw Error(
            fmt::format("{}: /sample_spacing: the recipe at {} m samples needs {:.0f} x "
                        "{:.0f} x {:.0f} samples, above the limit of {}",
                        recipe.source, f, count.x, count.y, count.z, RecipeLimits::max_samples));
    FineVolume v;
    v.voxel_size = f;
    v.lo = start;
    v.hi = start + count * f;
    v.description = fmt::format("recipe of {} shapes sampled every {} m ({:.0f} x {:.0f} x {:.0f})",
                                recipe.shapes.size(), f, count.x, count.y, count.z);
    const glm::uvec3 n(count);
    v.visit = [recipe, f, start, n](const FineBoxSink& sink) {
        std::vector<float> slice(std::size_t(n.x) * n.y);
        std::vector<FineBox> boxes;
        for (std::uint32_t z = 0; z < n.z; ++z) {
            tbb::parallel_for(std::uint32_t(0), n.y, [&](std::uint32_t y) {
                for (std::uint32_t x = 0; x < n.x; ++x) {
                    const glm::dvec3 c = start + (glm::dvec3(x, y, z) + 0.5) * f;
                    slice[std::size_t(y) * n.x + x] = float(recipe_density(recipe, c));
                }
            });
            boxes.clear();
            for (std::uint32_t y = 0; y < n.y; ++y)
                for (std::uint32_t x = 0; x < n.x; ++x) {
                    const float d = slice[std::size_t(y) * n.x + x];
                    if (!(d > 0.0f)) continue;
                    const glm::dvec3 a = start + glm::dvec3(x, y, z) * f;
                    boxes.push_back({a, a + f, d});
                }
            if (!boxes.empty()) sink(boxes.data(), boxes.size());
        }
    };
    return v;
}

}  // namespace brume::assets
