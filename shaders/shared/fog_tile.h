// The fog model tile (talk: "Voxel Fog - Models and Instances", "World Volume"): a model's
// field is sampled on a lattice of points one voxel apart, and cut into tiles of 16^3 texels
// that each cover 15 voxels along an axis. Neighbouring tiles share their border plane of
// samples (texel 15 of tile t is texel 0 of tile t + 1), so a trilinear fetch that stays
// inside [0.5, 15.5] texels of one tile (the "half-voxel border") returns exactly what the
// neighbour returns on the shared plane: filtering is seamless with no cross-tile fetch.
//
// Coordinates here are in lattice units: model-space position / voxel size, with lattice
// point 0 at the model's origin corner.
#ifndef BRUME_SHARED_FOG_TILE_H
#define BRUME_SHARED_FOG_TILE_H

#include "shared/common.h"

BR_NAMESPACE_BEGIN

BR_CONST uint FOG_TILE_TEXELS = 16u;  // texels along an edge of a tile
BR_CONST uint FOG_TILE_SPAN = 15u;    // voxels a tile covers along an edge
BR_CONST uint FOG_TILE_TEXEL_COUNT = FOG_TILE_TEXELS * FOG_TILE_TEXELS * FOG_TILE_TEXELS;

// The tile that holds a lattice position (any real position, clamped by the caller).
BR_INLINE uvec3 fog_tile_of(vec3 lattice) {
    return uvec3(max(floor(lattice / float(FOG_TILE_SPAN)), vec3(0.0f)));
}

// The position inside a tile, in texels (0 at the first lattice point the tile holds).
BR_INLINE vec3 fog_tile_local(vec3 lattice, uvec3 tile) { return lattice - vec3(tile) * float(FOG_TILE_SPAN); }

// Normalised texture coordinate of a local position for a filtered fetch of one tile: the
// texel centre i sits at (i + 0.5) / 16, so local 0 .. 15 maps to the half-voxel border.
BR_INLINE vec3 fog_tile_uv(vec3 local) { return (clamp(local, vec3(0.0f), vec3(float(FOG_TILE_SPAN))) + 0.5f) / float(FOG_TILE_TEXELS); }

// Tiles needed along an axis for a lattice of n points (n >= 2): ceil((n - 1) / 15).
BR_INLINE uint fog_tiles_for_points(uint n) { return (max(n, 2u) - 1u + FOG_TILE_SPAN - 1u) / FOG_TILE_SPAN; }

// ---- Layers ------------------------------------------------------------------------------
// A tile layer is block-compressed as 16 z-slices of 4 x 4 blocks of 4 x 4 texels (the 4x4x1
// blocks of a 3D BC image): block (bx, by, z) is number z * 16 + by * 4 + bx, and a texel's
// place inside its block is row-major, x fastest.
BR_CONST uint FOG_TILE_BLOCKS = 256u;  // blocks per layer

BR_INLINE uint fog_tile_block_of(uvec3 texel) { return texel.z * 16u + (texel.y / 4u) * 4u + texel.x / 4u; }
BR_INLINE uint fog_tile_texel_in_block(uvec3 texel) { return (texel.y % 4u) * 4u + texel.x % 4u; }

// The signed distance layer holds distances clamped to +-range (metres) mapped to [0, 1]:
// u = (d / range + 1) / 2, so 0.5 is the fog's surface. A baked model's range is
// FOG_DISTANCE_RANGE_VOXELS voxels: beyond it a march steps at least range at a time anyway.
BR_CONST float FOG_DISTANCE_RANGE_VOXELS = 4.0f;

BR_INLINE float fog_distance_to_unorm(float d, float range) { return clamp(0.5f * (d / range + 1.0f), 0.0f, 1.0f); }
BR_INLINE float fog_distance_from_unorm(float u, float range) { return (2.0f * u - 1.0f) * range; }

BR_NAMESPACE_END

#endif
