// The context's own passes, one file each: the engine's depth in Brume's convention
// (context/depth_convert.comp) and, for ColorOutput::separate, the engine's colour copied to
// the output the later passes composite over (context/copy_color.comp).
#pragma once

#include "gpu/recorder.h"
#include "shared/depth_convention.h"

namespace brume::context {

void record_depth_convert_pass(gpu::Recorder& rec, gpu::Buffer& constants,
                               const shd::DepthConversion& conversion, gpu::Image& host_depth,
                               gpu::Image& brume_depth);
void record_color_copy_pass(gpu::Recorder& rec, gpu::Image& host_color, gpu::Image& output);

}  // namespace brume::context
