#version 460
#extension GL_GOOGLE_include_directive : require
// Host barrier occupancy: the scene's geometry voxelised around the camera for the barrier
// field (the engine's "scene voxel data", talk: "Barrier"): per texel, from the signed
// distance at its centre, the occupancy that a trilinear fetch reads as 0.5 on the surface
// (shared/host_scene.h, host_occupancy).
#include "host/host_common.glsl"

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(push_constant) uniform Push { HostOccupancyParams occupancy_params; };
layout(r8, set = 0, binding = 3) writeonly uniform image3D occupancy;

void main() {
    ivec3 v = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(v, ivec3(occupancy_params.origin.w)))) return;
    vec3 p = host_occupancy_texel_centre(occupancy_params, v);
    imageStore(occupancy, v, vec4(host_occupancy(scene_distance(p), occupancy_params.texel.x)));
}
