// The light sections: "sun", "moon", the "sky" ambient and the point "lights".
#include <cmath>

#include "brume/scene_checks.h"
#include "brume/scene_keys.h"
#include "scene/scene_sections.h"

namespace brume::scene {

using reader::Obj;

namespace {

// A direction towards a light, normalised; one already unit to float precision is kept as
// written, so that a written scene reads back bit for bit.
glm::vec3 normalised(glm::vec3 v) {
    const glm::dvec3 d(v);
    const double len = glm::length(d);
    return std::fabs(len - 1.0) <= 1.0e-6 ? v : glm::vec3(d / len);
}

}  // namespace

void parse_sun(const Obj& o, SunDesc& sun) {
    o.allow();
    o.opt("direction", sun.direction);
    o.opt("illuminance", sun.illuminance_lux);
    o.opt("color", sun.color);
    o.opt("angular_radius", sun.angular_radius_deg);
    // Checked as written: a zero direction has no normalised form to check.
    check(sun, reader::FileReport(o));
    if (o.has("direction")) sun.direction = normalised(sun.direction);
}

void parse_moon(const Obj& o, MoonDesc& moon) {
    o.allow();
    moon.enabled = true;  // the object's presence enables the moon
    o.opt("direction", moon.direction);
    o.opt("illuminance", moon.illuminance_lux);
    o.opt("color", moon.color);
    o.opt("angular_radius", moon.angular_radius_deg);
    check(moon, reader::FileReport(o));
    if (o.has("direction")) moon.direction = normalised(moon.direction);
}

void parse_sky(const Obj& o, glm::vec3& sky_luminance, glm::vec3& ground_luminance) {
    o.allow();
    o.opt("luminance", sky_luminance);
    o.opt("ground_luminance", ground_luminance);
}

void parse_lights(const reader::Ctx& ctx, const reader::json& v, const std::string& ptr,
                  std::vector<PointLight>& lights) {
    reader::check_array(ctx, v, ptr, "lights", sections::scene.key("lights"),
                        "SceneLimits::max_point_lights");
    lights.reserve(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
        const Obj o(ctx, v[i], reader::index_pointer(ptr, i), sections::point_light);
        // The type before the keys, so that another light type's keys are not reported as
        // unknown; but a misspelt "type" is reported as the typo, not as missing.
        if (!o.has("type")) o.allow();
        enum class LightType { point };
        o.req_choice("type", "light type",
                     {std::pair{std::string_view("point"), LightType::point}});
        o.allow();
        PointLight light;
        light.position = o.req_vec3("position");
        o.opt("color", light.color);
        o.opt("intensity", light.intensity_cd);
        o.opt("range", light.range_m);
        o.opt("shadows", light.shadows);
        check(light, reader::FileReport(o));
        lights.push_back(light);
    }
}

}  // namespace brume::scene
