// Resources every froxel pass binds the same way: the volume's constants at binding 0.
#include "shared/froxel.h"

layout(std140, set = 0, binding = 0) uniform Froxel { FroxelConstants froxel; };
