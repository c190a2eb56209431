// The "camera" section: a static pose or a path of keys.
#include "brume/scene_checks.h"
#include "brume/scene_keys.h"
#include "scene/scene_sections.h"

namespace brume::scene {

using reader::Obj;

void parse_camera(const Obj& o, CameraDesc& c) {
    const reader::Ctx& ctx = o.ctx();
    o.allow();
    o.opt("fov", c.fov_y_deg);
    o.opt("near", c.near_m);
    o.opt("exposure", c.exposure_ev100);
    o.opt("jitter", c.jitter);
    o.opt("fps", c.fps);

    const reader::json* path = o.find("path");
    if (path == nullptr) {
        o.opt("position", c.position);
        o.opt("target", c.target);
        check(c, reader::FileReport(o));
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
    reader::check_array(ctx, *path, path_ptr, "camera keys", sections::camera.key("path"),
                        "k_max_camera_keys");
    if (path->empty()) {
        ctx.fail(path_ptr, "must hold at least 1 key (leave \"path\" out for a static camera)");
    }
    c.path.reserve(path->size());
    for (std::size_t i = 0; i < path->size(); ++i) {
        const Obj k(ctx, (*path)[i], reader::index_pointer(path_ptr, i), sections::camera_key);
        k.allow();
        CameraKey key;
        key.time_s = k.req_double("time");
        key.position = k.req_vec3("position");
        key.target = k.req_vec3("target");
        key.fov_y_deg = c.fov_y_deg;  // /camera/fov is the default of every key
        k.opt("fov", key.fov_y_deg);
        c.path.push_back(key);
    }
    check(c, reader::FileReport(o));
}

}  // namespace brume::scene
