// The one definition of a baked fog model's field: its tiles decoded to floats and filtered
// trilinearly inside each tile (the mapping of shaders/shared/fog_tile.h), so that the GPU,
// whose sampler filters the same texels, and the CPU reference sample the same density and
// signed distance. Empty and uniform tiles sample as their one value.
//
// Outside the lattice the density is 0 and the distance is the larger of the nearest
// lattice point's and the distance to the lattice's box, both lower bounds of the true
// distance (the fog lies inside the box).
// A non-finite position samples as density 0, distance 0.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "voxel/fog_model_file.h"

namespace brume::voxel {

struct FogSample {
    float density = 0.0f;   // the model's density (its stored value times its scale)
    float distance = 0.0f;  // signed distance to the fog, metres, <= the true distance
};

// One decoded tile: 16^3 texels, x fastest.
struct DecodedTile {
    std::vector<float> density, distance;
};

// Decodes one compressed payload (distance in metres, density times the scale).
DecodedTile decode_tile(const TilePayload& payload, double distance_range, double density_scale);

class FogModelField {
public:
    // Decodes every distinct payload of `file` (32 KiB of floats each).
    explicit FogModelField(FogModelFile& file);

    const FogModelHeader& header() const { return header_; }

    // The field at a model-space position (metres).
    FogSample sample(glm::dvec3 position) const;
    // The field at a lattice position (position relative to the origin / voxel size),
    // clamped to the lattice.
    FogSample sample_lattice(glm::dvec3 lattice) const;

    // The integral of the density along the segment p + t d, t in [t0, t1] (d of unit
    // length): exact for the trilinear field, which is a cubic along the segment between two
    // lattice planes, so two Gauss-Legendre points per piece integrate it exactly. The
    // segment may be unbounded (t1 = +inf): outside the lattice there is no fog. Non-finite
    // p or d give 0.
    double optical_depth(glm::dvec3 p, glm::dvec3 d, double t0, double t1) const;

private:
    FogModelHeader header_;
    std::vector<TileEntry> entries_;
    std::vector<std::int64_t> decoded_of_tile_;  // index into decoded_, -1 when not compressed
    std::vector<DecodedTile> decoded_;
};

}  // namespace brume::voxel
