// The "output" section: the image size and the frame count.
#include "brume/scene_checks.h"
#include "brume/scene_keys.h"
#include "scene/scene_sections.h"

namespace brume::scene {

void parse_output(const reader::Obj& o, OutputDesc& out) {
    o.allow();
    o.opt("width", out.width);
    o.opt("height", out.height);
    o.opt("frames", out.frames);
    // The pixel count.
    check(out, reader::FileReport(o));
}

}  // namespace brume::scene
