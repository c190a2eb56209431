// The parsers of the scene file's sections, one file each (scene_camera.cpp, scene_lights.cpp,
// scene_atmosphere.cpp, scene_geometry.cpp, scene_media.cpp, scene_output.cpp); scene_file.cpp
// reads the top level and calls them. Each reads its keys through its table
// (brume/scene_keys.h) and then runs the type's check (brume/scene_checks.h) on what it read.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "brume/scene.h"
#include "scene/json_reader.h"

namespace brume::scene {

void parse_camera(const reader::Obj& o, CameraDesc& camera);

void parse_sun(const reader::Obj& o, SunDesc& sun);
void parse_moon(const reader::Obj& o, MoonDesc& moon);
void parse_sky(const reader::Obj& o, glm::vec3& sky_luminance, glm::vec3& ground_luminance);
void parse_lights(const reader::Ctx& ctx, const reader::json& v, const std::string& ptr,
                  std::vector<PointLight>& lights);

void parse_atmosphere(const reader::Ctx& ctx, const reader::json& v, const std::string& ptr,
                      AtmosphereDesc& a);

void parse_geometry(const reader::Obj& o, GeometryDesc& geometry, const std::string& base_dir);

void parse_media(const reader::Obj& o, MediaDesc& media, const std::string& base_dir);
// A fog instance's "rotation" ([x, y, z] degrees) as its quaternion: R = Ry Rx Rz.
glm::quat fog_instance_rotation(glm::vec3 degrees);

void parse_output(const reader::Obj& o, OutputDesc& output);

inline std::string_view shape_name(SdfShape s) {
    switch (s) {
        case SdfShape::box:
            return "box";
        case SdfShape::sphere:
            return "sphere";
        case SdfShape::capsule:
            return "capsule";
    }
    return "?";
}

inline std::string_view volume_shape_name(VolumeShape s) {
    switch (s) {
        case VolumeShape::box:
            return "box";
        case VolumeShape::sphere:
            return "sphere";
    }
    return "?";
}

}  // namespace brume::scene
