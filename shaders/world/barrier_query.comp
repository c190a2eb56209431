#version 460
#extension GL_GOOGLE_include_directive : require
// Barrier query: the field at a list of world points for gameplay, read back without a
// stall (src/world/barrier_query.h): per point the dangerous and deadly distances (m) and
// whether the point lies within the box (shared/barrier_sample_body.h).
#include "shared/barrier.h"

layout(local_size_x = 64) in;
layout(push_constant) uniform Push { BarrierQueryParams query; };
layout(set = 0, binding = 0) uniform sampler3D field;
layout(std430, set = 0, binding = 1) readonly buffer Points { vec4 points[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Distances { vec4 distances[]; };

vec2 br_barrier_field_texel(ivec3 voxel) { return texelFetch(field, voxel, 0).rg; }

#include "shared/barrier_sample_body.h"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= query.count.x) return;
    vec3 p = points[i].xyz;
    // z: 1 within the box, 0 beyond the field's reach (distances then 0, not a measurement).
    if (barrier_within_box(query, p))
        distances[i] = vec4(barrier_distance_at(query, p), 1.0f, 0.0f);
    else
        distances[i] = vec4(0.0f);
}
