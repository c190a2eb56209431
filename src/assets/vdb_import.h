// OpenVDB files as fog model sources (Debian's libopenvdb-dev; the only file that includes
// OpenVDB is vdb_import.cpp). A float grid is read either as
// - a fog volume (any class but level set): its active values are densities (>= 0, finite;
//   the background must be 0), each voxel or tile a box of constant density; or
// - a level set (class GRID_LEVEL_SET, a narrow-band signed distance in metres): its density
//   is 1 where it is inside, with a linear ramp over one voxel, clamp(1/2 - phi / dx, 0, 1),
//   the fraction of the voxel inside the surface to first order.
// The transform must be uniform scale and translation (no rotation, shear or frustum): a
// voxel ijk covers index space [ijk - 1/2, ijk + 1/2], mapped to world space by the grid's
// transform, and the model's space is the grid's world space.
#pragma once

#include <string>
#include <vector>

#include "assets/fine_volume.h"

namespace brume::assets {

struct VdbGridInfo {
    std::string name, value_type, grid_class;
};

// The grids of a file, in order (metadata only). Throws brume::Error "<file>: <reason>".
std::vector<VdbGridInfo> list_vdb_grids(const std::string& path);

// Opens grid `grid_name` of `path` (empty: the first float grid). Throws brume::Error naming
// the file, the grid and the reason: not an OpenVDB file, truncated, no such grid (the grids
// there listed), not a float grid, empty, a transform it cannot honour, a background or
// value it cannot read as fog.
FineVolume open_vdb(const std::string& path, const std::string& grid_name);

}  // namespace brume::assets
