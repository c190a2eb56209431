// OpenVDB files for the bake tests, written with the OpenVDB API itself (the only test file
// that includes OpenVDB is vdb_fixtures.cpp).
#pragma once

#include <string>

#include <glm/glm.hpp>

namespace brume::test {

enum class VdbShape { sphere, box, torus };

struct VdbShapeSpec {
    VdbShape shape = VdbShape::sphere;
    double size = 24.0;  // sphere radius, box half size, torus major radius (metres)
    double minor = 8.0;  // torus tube radius
    glm::dvec3 center{0.0};
    double voxel_size = 1.0;  // the fine grid's
    bool fog = false;         // a fog volume (openvdb::tools::sdfToFogVolume) instead
    std::string name = "shape";
};

// Writes one float grid of the shape: a narrow-band level set (half width 3 voxels), or the
// fog volume OpenVDB makes of it.
void write_vdb_shape(const std::string& path, const VdbShapeSpec& spec);

// The exact signed distance of the shape (metres), the level set's own definition.
double shape_distance(const VdbShapeSpec& spec, glm::dvec3 p);

// Files for the bad-input tests.
void write_vdb_vec3_grid(const std::string& path, const std::string& name);
void write_vdb_empty_grid(const std::string& path, const std::string& name);
// A sphere level set whose transform scales (1, 2, 1), or rotates 30 degrees about z.
void write_vdb_nonuniform(const std::string& path);
void write_vdb_rotated(const std::string& path);
// Two grids: a vec3s "velocity" before a float fog volume "density".
void write_vdb_two_grids(const std::string& path);

}  // namespace brume::test
