// The composite pass (shaders/composite/, maths in shared/composite.h): the one pass that
// writes the engine's colour. It applies Brume's layers, far to near, each as
// colour T + L; a frame without a layer does not bind it.
#pragma once

#include "gpu/recorder.h"

namespace brume::composite {

// A layer: the light it adds in front of each pixel (rgb, pre-exposed) and the
// transmittance through it (rgb); both R16G16B16A16_SFLOAT at the colour's size.
struct Layer {
    gpu::Image* in_scatter = nullptr;
    gpu::Image* transmittance = nullptr;
    explicit operator bool() const { return in_scatter && transmittance; }
};

struct CompositeLayers {
    Layer sky;  // the sky, and the air beyond the froxel volume (atmosphere/sky_pass.h)
    Layer fog;  // the froxel volume (froxel/froxel_volume.h) and what later adds to it
};

// color: R16G16B16A16_SFLOAT, read and written in place (its alpha kept). At least one layer.
void record_composite_pass(gpu::Recorder& rec, const CompositeLayers& layers, gpu::Image& color);

}  // namespace brume::composite
