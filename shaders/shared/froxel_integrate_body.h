// The integrate pass's arithmetic, shared with its CPU reference (pure functions of the
// froxel constants; the includer has `FroxelConstants froxel`).

// Slices to integrate for a column whose froxel depth is z01 (the talk: ceil(z01 D)).
uint froxel_integration_slice_count(float z01) {
    return min(uint(ceil(clamp(z01, 0.0f, 1.0f) * float(froxel.grid.z))), froxel.grid.z);
}

// Metres along the column's centre ray per metre of view-axis depth (1 / cos of its angle
// to the view axis): the talk's linearDepthToDistance.
float froxel_metres_per_depth(ivec2 column) {
    vec3 near_centre = froxel_world_position(froxel, vec3(float(column.x) + 0.5f, float(column.y) + 0.5f, 0.0f));
    vec3 dir = normalize(near_centre - vec3(froxel.camera_position));
    return 1.0f / max(dot(dir, vec3(froxel.camera_forward)), 1e-4f);
}

// One slice: in_scatter_over_t (pre-exposed S / sigma_t) and extinction (x media scale)
// over the slice's length, into L and T (integration.h's froxel step).
void froxel_integrate_slice(uint i, float metres_per_depth, vec3 in_scatter_over_t, vec3 extinction,
                            BR_INOUT(vec3) L, BR_INOUT(vec3) T) {
    float d0 = froxel_slice_depth(froxel, float(i) / float(froxel.grid.z));
    float d1 = froxel_slice_depth(froxel, float(i + 1u) / float(froxel.grid.z));
    integrate_step_froxel(in_scatter_over_t, extinction * (1.0f / BR_FROXEL_MEDIA_SCALE),
                          (d1 - d0) * metres_per_depth, L, T);
}

// The height fog's own transmittance along the column's centre ray from the camera to slice
// i's far end, in closed form: exactly what the froxels hold of it, since populate gives
// each froxel the height fog's mean over that ray's segment (froxel_height_fog_mean), so
// that the apply pass can tell the height fog's share of the integrated transmittance from
// the other media's. Returned as the transmittance A and, without its rounding near 1,
// 1 - A.
void froxel_column_height_fog(ivec2 column, uint i, float metres_per_depth, BR_OUT(float) A,
                              BR_OUT(float) one_minus_A) {
    A = 1.0f;
    one_minus_A = 0.0f;
    if (!(froxel.height_fog.w > 0.5f)) return;
    vec3 near_centre = froxel_world_position(froxel, vec3(float(column.x) + 0.5f, float(column.y) + 0.5f, 0.0f));
    vec3 cam = vec3(froxel.camera_position);
    vec3 dir = normalize(near_centre - cam);
    // From the near plane, where slice 0 starts.
    float d0 = froxel.depth.n;
    float d1 = froxel_slice_depth(froxel, float(i + 1u) / float(froxel.grid.z));
    float tau = height_fog_optical_depth(cam + dir * (d0 * metres_per_depth), dir, (d1 - d0) * metres_per_depth,
                                         froxel.height_fog.x, froxel.height_fog.y, froxel.height_fog.z);
    A = exp(-tau);
    one_minus_A = -br_expm1(-tau);
}
