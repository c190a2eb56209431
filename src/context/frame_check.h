// The checks a VolumetricsFrame passes before anything is recorded: every image present,
// of the context's size and format; the camera's matrices finite and in the context's depth
// convention; the cascades' matrices finite and their ends increasing; the lights and
// media valid. Each failure is a brume::Error naming the field ("frame.cascades.count").
#pragma once

#include "brume/volumetrics.h"

namespace brume {

void check_context_desc(const VolumetricsDesc& desc);
void check_frame(const VolumetricsDesc& desc, const VolumetricsFrame& frame);

}  // namespace brume
