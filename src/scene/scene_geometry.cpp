// The "geometry" section: the terrain heightfield and the signed-distance primitives.
#include <filesystem>
#include <system_error>

#include "brume/scene_checks.h"
#include "brume/scene_keys.h"
#include "scene/scene_sections.h"
#include "scene/terrain.h"

namespace brume::scene {

using reader::Obj;

namespace {

void parse_terrain(const Obj& any, TerrainDesc& t, const std::string& base_dir) {
    const reader::Ctx& ctx = any.ctx();
    t.enabled = true;
    if (any.has("heightmap")) {
        const Obj o = any.as(sections::heightmap_terrain);
        const std::string why =
            "applies to procedural terrain only; this terrain reads its "
            "heights from \"heightmap\"";
        o.allow({{"seed", why}, {"resolution", why}, {"octaves", why}, {"feature_size", why}});
        const std::string ptr = o.child("heightmap");
        t.heightmap = reader::read_string(ctx, o.require("heightmap"), ptr);
        if (t.heightmap.empty()) ctx.fail(ptr, "must be a non-empty path to a 16-bit PNG");
        reader::check_path_length(ctx, t.heightmap, ptr);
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
        o.opt("metres_per_texel", t.metres_per_texel);
        o.opt("height_min", t.height_min_m);
        o.opt("height_max", t.height_max_m);
        o.opt("albedo", t.albedo);
        check(t, reader::FileReport(o));
        return;
    }
    const Obj o = any.as(sections::procedural_terrain);
    o.allow();
    t.heightmap.clear();
    o.opt("seed", t.seed);
    o.opt("resolution", t.resolution);
    std::uint32_t octaves = static_cast<std::uint32_t>(t.octaves);
    o.opt("octaves", octaves);
    t.octaves = static_cast<int>(octaves);
    o.opt("feature_size", t.feature_size_m);
    o.opt("metres_per_texel", t.metres_per_texel);
    o.opt("height_min", t.height_min_m);
    o.opt("height_max", t.height_max_m);
    o.opt("albedo", t.albedo);
    check(t, reader::FileReport(o));
}

void parse_primitive(const Obj& any, SdfPrimitive& p) {
    // A misspelt "shape" is reported as the typo, not as missing.
    if (!any.has("shape"))
        any.allow_keys(reader::key_union({&sections::box, &sections::sphere, &sections::capsule}));
    p.shape = reader::read_enum(any.ctx(), any.require("shape", "one of: box, sphere, capsule"),
                                any.child("shape"), "shape",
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
    const Section* section = &sections::box;
    std::vector<std::pair<std::string_view, std::string>> misplaced;
    switch (p.shape) {
        case SdfShape::box:
            misplaced = {not_for("a", "capsule"), not_for("b", "capsule")};
            break;
        case SdfShape::sphere:
            section = &sections::sphere;
            misplaced = {not_for("half_extents", "box"), not_for("rotation_y", "box"),
                         not_for("a", "capsule"), not_for("b", "capsule")};
            break;
        case SdfShape::capsule:
            section = &sections::capsule;
            misplaced = {not_for("center", "box, sphere"), not_for("half_extents", "box"),
                         not_for("rotation_y", "box")};
            break;
    }
    const Obj o = any.as(*section);
    reader::ReadLog::note(*section, "shape");  // the shape read above chose this section
    o.allow(misplaced);
    o.opt("op", p.op, "op",
          {std::pair{std::string_view("union"), SdfOp::union_},
           std::pair{std::string_view("subtract"), SdfOp::subtract}});
    o.opt("albedo", p.albedo);
    switch (p.shape) {
        case SdfShape::box:
            p.center = o.req_vec3("center");
            p.half_extents = o.req_vec3("half_extents");
            o.opt("rotation_y", p.rotation_y_deg);
            // For a box the radius rounds the edges inside its extents; none unless asked.
            p.radius_m = 0.0f;
            o.opt("radius", p.radius_m);
            break;
        case SdfShape::sphere:
            p.center = o.req_vec3("center");
            p.radius_m = o.req_float("radius");
            break;
        case SdfShape::capsule:
            p.a = o.req_vec3("a");
            p.b = o.req_vec3("b");
            p.radius_m = o.req_float("radius");
            break;
    }
    check(p, reader::FileReport(o));
}

}  // namespace

void parse_geometry(const Obj& o, GeometryDesc& g, const std::string& base_dir) {
    const reader::Ctx& ctx = o.ctx();
    o.allow();
    const reader::json* terrain = o.find("terrain");
    if (terrain == nullptr || terrain->is_null()) {
        g.terrain.enabled = false;
    } else {
        parse_terrain(Obj(ctx, *terrain, o.child("terrain"), sections::procedural_terrain),
                      g.terrain, base_dir);
    }
    if (const reader::json* prims = o.find("primitives")) {
        const std::string ptr = o.child("primitives");
        reader::check_array(ctx, *prims, ptr, "primitives", sections::geometry.key("primitives"),
                            "SceneLimits::max_primitives");
        g.primitives.reserve(prims->size());
        for (std::size_t i = 0; i < prims->size(); ++i) {
            SdfPrimitive p;
            parse_primitive(Obj(ctx, (*prims)[i], reader::index_pointer(ptr, i), sections::box), p);
            g.primitives.push_back(p);
        }
    }
}

}  // namespace brume::scene
