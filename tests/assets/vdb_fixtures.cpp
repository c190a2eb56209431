#include "vdb_fixtures.h"

#include <cmath>

#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetSphere.h>
#include <openvdb/tools/LevelSetUtil.h>
#include <openvdb/tools/SignedFloodFill.h>

namespace brume::test {

namespace {

void init() {
    static const bool once = [] {
        openvdb::initialize();
        return true;
    }();
    (void)once;
}

// A narrow-band level set of any signed distance function, voxel by voxel.
template <typename F>
openvdb::FloatGrid::Ptr level_set_of(F distance, glm::dvec3 lo, glm::dvec3 hi, double dx) {
    const float half_width = 3.0f * float(dx);
    auto grid = openvdb::FloatGrid::create(half_width);
    grid->setTransform(openvdb::math::Transform::createLinearTransform(dx));
    grid->setGridClass(openvdb::GRID_LEVEL_SET);
    auto acc = grid->getAccessor();
    const glm::ivec3 a(glm::floor(lo / dx) - 4.0), b(glm::ceil(hi / dx) + 4.0);
    for (int z = a.z; z <= b.z; ++z)
        for (int y = a.y; y <= b.y; ++y)
            for (int x = a.x; x <= b.x; ++x) {
                const float d = float(distance(glm::dvec3(x, y, z) * dx));
                if (std::fabs(d) < half_width) acc.setValue(openvdb::Coord(x, y, z), d);
            }
    openvdb::tools::signedFloodFill(grid->tree());
    return grid;
}

void write_grids(const std::string& path, const openvdb::GridPtrVec& grids) {
    openvdb::io::File file(path);
    file.write(grids);
    file.close();
}

}  // namespace

double shape_distance(const VdbShapeSpec& s, glm::dvec3 p) {
    const glm::dvec3 q = p - s.center;
    switch (s.shape) {
        case VdbShape::sphere:
            return glm::length(q) - s.size;
        case VdbShape::box: {
            const glm::dvec3 e = glm::abs(q) - s.size;
            return glm::length(glm::max(e, 0.0)) + std::min(std::max({e.x, e.y, e.z}), 0.0);
        }
        case VdbShape::torus:
            return std::hypot(std::hypot(q.x, q.z) - s.size, q.y) - s.minor;
    }
    return 0.0;
}

void write_vdb_shape(const std::string& path, const VdbShapeSpec& spec) {
    init();
    openvdb::FloatGrid::Ptr grid;
    if (spec.shape == VdbShape::sphere) {
        grid = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(
            float(spec.size),
            openvdb::Vec3f(float(spec.center.x), float(spec.center.y), float(spec.center.z)),
            float(spec.voxel_size), 3.0f);
    } else {
        const double extent = spec.size + spec.minor + spec.voxel_size;
        grid = level_set_of([&](glm::dvec3 p) { return shape_distance(spec, p); },
                            spec.center - extent, spec.center + extent, spec.voxel_size);
    }
    if (spec.fog) {
        openvdb::tools::sdfToFogVolume(*grid);
    }
    grid->setName(spec.name);
    write_grids(path, {grid});
}

void write_vdb_vec3_grid(const std::string& path, const std::string& name) {
    init();
    auto grid = openvdb::Vec3SGrid::create();
    grid->tree().setValue(openvdb::Coord(1, 2, 3), openvdb::Vec3s(1, 0, 0));
    grid->setName(name);
    write_grids(path, {grid});
}

void write_vdb_empty_grid(const std::string& path, const std::string& name) {
    init();
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setName(name);
    write_grids(path, {grid});
}

void write_vdb_nonuniform(const std::string& path) {
    init();
    auto grid = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(8.0f, openvdb::Vec3f(0),
                                                                         1.0f, 3.0f);
    openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
    m.preScale(openvdb::Vec3d(1, 2, 1));
    grid->setTransform(openvdb::math::Transform::createLinearTransform(m));
    grid->setName("stretched");
    write_grids(path, {grid});
}

void write_vdb_rotated(const std::string& path) {
    init();
    auto grid = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(8.0f, openvdb::Vec3f(0),
                                                                         1.0f, 3.0f);
    auto xf = openvdb::math::Transform::createLinearTransform(1.0);
    xf->preRotate(M_PI / 6.0, openvdb::math::Z_AXIS);
    grid->setTransform(xf);
    grid->setName("rotated");
    write_grids(path, {grid});
}

void write_vdb_two_grids(const std::string& path) {
    init();
    auto v = openvdb::Vec3SGrid::create();
    v->tree().setValue(openvdb::Coord(0), openvdb::Vec3s(1, 0, 0));
    v->setName("velocity");
    auto fog = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(10.0f, openvdb::Vec3f(0),
                                                                        1.0f, 3.0f);
    openvdb::tools::sdfToFogVolume(*fog);
    fog->setName("density");
    write_grids(path, {v, fog});
}

}  // namespace brume::test
