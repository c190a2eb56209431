// The "atmosphere" section: the preset "earth", or Earth's with the keys given changed.
#include "brume/scene_checks.h"
#include "brume/scene_keys.h"
#include "scene/scene_sections.h"

namespace brume::scene {

using reader::Obj;

void parse_atmosphere(const reader::Ctx& ctx, const reader::json& v, const std::string& ptr,
                      AtmosphereDesc& a) {
    a = AtmosphereDesc{};
    a.enabled = true;  // presence enables it; "earth" is every default
    if (v.is_string()) {
        reader::read_enum(ctx, v, ptr, "atmosphere preset",
                          {std::pair{std::string_view("earth"), 0}});
        return;
    }
    if (!v.is_object()) {
        ctx.fail(ptr, "must be an object, the preset \"earth\" or null (got " +
                          reader::describe(v) + ")");
    }
    const Obj o(ctx, v, ptr, sections::atmosphere);
    const auto key_of = [](std::string_view owners) {
        return "is not a key of /atmosphere; it is a key of " + std::string(owners);
    };
    o.allow({{"scattering", key_of("/atmosphere/rayleigh and /atmosphere/mie")},
             {"scale_height", key_of("/atmosphere/rayleigh and /atmosphere/mie")},
             {"extinction", key_of("/atmosphere/mie")},
             {"g", key_of("/atmosphere/mie")},
             {"absorption", key_of("/atmosphere/ozone")},
             {"peak_altitude", key_of("/atmosphere/ozone")},
             {"half_width", key_of("/atmosphere/ozone")},
             {"albedo", "is not a key of /atmosphere; the ground's is \"ground_albedo\""}});
    o.opt("bottom_radius", a.bottom_radius_m);
    o.opt("top_radius", a.top_radius_m);

    if (const reader::json* r = o.find("rayleigh")) {
        const Obj ro(ctx, *r, o.child("rayleigh"), sections::rayleigh);
        const std::string pure =
            "does not apply to Rayleigh scattering: air molecules scatter without absorbing, "
            "so its extinction is its \"scattering\"";
        ro.allow({{"extinction", pure},
                  {"absorption", pure},
                  {"g",
                   "does not apply to Rayleigh scattering: its phase function is fixed, "
                   "3 / (16 pi) (1 + cos^2 theta)"}});
        ro.opt("scattering", a.rayleigh_scattering);
        ro.opt("scale_height", a.rayleigh_scale_height_m);
    }

    if (const reader::json* m = o.find("mie")) {
        const Obj mo(ctx, *m, o.child("mie"), sections::mie);
        mo.allow({{"absorption",
                   "does not apply to Mie: give \"extinction\" (>= \"scattering\"); the "
                   "absorption is extinction - scattering"},
                  {"phase",
                   "does not apply to Mie: its phase function is Henyey-Greenstein "
                   "with asymmetry \"g\""}});
        mo.opt("scattering", a.mie_scattering);
        mo.opt("extinction", a.mie_extinction);
        mo.opt("scale_height", a.mie_scale_height_m);
        mo.opt("g", a.mie_g);
    }

    if (const reader::json* z = o.find("ozone")) {
        const Obj zo(ctx, *z, o.child("ozone"), sections::ozone);
        zo.allow({{"scattering", "does not apply to ozone: it only absorbs (\"absorption\")"}});
        zo.opt("absorption", a.ozone_absorption);
        zo.opt("peak_altitude", a.ozone_peak_altitude_m);
        zo.opt("half_width", a.ozone_half_width_m);
    }

    o.opt("ground_albedo", a.ground_albedo);
    o.opt("origin_altitude", a.origin_altitude_m);
    // The radii against each other, Mie extinction against scattering, the ozone tent and
    // the origin against the planet.
    check(a, reader::FileReport(o));
}

}  // namespace brume::scene
