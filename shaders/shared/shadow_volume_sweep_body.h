// The volumetric shadow volume's sweep (talk: "Volumetric shadow Volume - Sweep"), one column
// (one ray of light) per invocation, shared by shadow/sweep.comp and its CPU twin. A function
// body header; the includer includes shared/shadow_volume.h and shared/froxel.h (for
// GpuFogVolume) and defines
//   GpuFogVolume br_fog_volume(uint index);
//   uint br_sweep_bin_count(uint bin);          fog volumes listed for a bin of columns
//   uint br_sweep_bin_entry(uint bin, uint i);  the i-th one's index
//   float br_density_texel(uint index);         a density texture's texel, 0..1
//   float br_shadow_history(ivec3 voxel);       last frame's optical depth at a voxel
//   void br_shadow_store(ivec3 voxel, float tau);
//   float br_world_extinction(vec3 p);          the world volume's voxel fog, sigma_t (1/m),
//                                               read when sources.x is set
// It includes shared/fog_volume_body.h.

#include "shared/fog_volume_body.h"

// The bin of columns that holds column `column` (ShadowVolumeConstants::bins).
uint shadow_volume_bin(ShadowVolumeConstants k, uvec2 column) {
    uint size = max(k.bins.x, 1u);
    uint bx = min(column.x / size, k.bins.y - 1u);
    uint by = min(column.y / size, k.bins.z - 1u);
    return by * k.bins.y + bx;
}

// Monochrome extinction (1/m) at p of the fog volumes listed for `bin` (as the froxel
// volume's media: sigma_t times the density texture and the falloff's ramp) and of the
// world volume's voxel fog.
float shadow_volume_extinction(ShadowVolumeConstants k, uint bin, vec3 p) {
    float sigma_t = k.sources.x != 0u ? br_world_extinction(p) : 0.0f;
    uint listed = br_sweep_bin_count(bin);
    for (uint i = 0u; i < listed; ++i) {
        GpuFogVolume v = br_fog_volume(br_sweep_bin_entry(bin, i));
        if (!fog_volume_contains(v, p)) continue;
        sigma_t += v.scattering.w * fog_volume_density(v, p);
    }
    return sigma_t;
}

// Marches column (i, j) from the face nearest the light to the far face and stores, at each
// voxel centre, the optical depth gathered from the face (plus the cloud shadow's restart),
// blended into last frame's value at the same world position. Each step from one centre to
// the next takes size.w stratified samples at the frame's offset sweep.x: the midpoint rule
// on frames without history, and over frames of a static scene an unbiased estimate of the
// integral along the step that the blend averages.
void shadow_volume_sweep_column(ShadowVolumeConstants k, uvec2 column) {
    uint bin = shadow_volume_bin(k, column);
    uint samples = max(k.size.w, 1u);
    float cx = float(column.x) + 0.5f;
    float cy = float(column.y) + 0.5f;
    // Where along the column (voxels along w) any listed volume's bounding sphere lies: the
    // steps outside gather nothing and are not sampled (the world volume's voxel fog may lie
    // anywhere: with it every step is).
    float lo = 1.0e30f;
    float hi = -1.0e30f;
    if (k.sources.x != 0u) {
        lo = 0.0f;
        hi = float(k.size.z);
    }
    uint listed = br_sweep_bin_count(bin);
    for (uint i = 0u; i < listed; ++i) {
        GpuFogVolume v = br_fog_volume(br_sweep_bin_entry(bin, i));
        float r = v.center_shape.w > 0.5f ? v.extent.w : length(vec3(v.extent));
        vec3 q = shadow_volume_voxel_coord(k, vec3(v.center_shape));
        float du = (q.x - cx) * k.axis_u.w;
        float dv = (q.y - cy) * k.axis_v.w;
        float h2 = r * r - du * du - dv * dv;
        if (!(h2 > 0.0f)) continue;
        float h = sqrt(h2) / k.axis_w.w;
        lo = min(lo, q.z - h);
        hi = max(hi, q.z + h);
    }
    float tau = shadow_volume_restart_depth(k, shadow_volume_world(k, vec3(cx, cy, 0.0f)));
    float from = 0.0f;  // voxels along w: the last centre (the face, first)
    ivec3 size = ivec3(int(k.size.x), int(k.size.y), int(k.size.z));
    for (uint z = 0u; z < k.size.z; ++z) {
        float to = float(z) + 0.5f;
        float len = to - from;
        float sum = 0.0f;
        for (uint s = 0u; s < samples && to >= lo && from <= hi; ++s) {
            float w = from + len * ((float(s) + k.sweep.x) / float(samples));
            sum += shadow_volume_extinction(k, bin, shadow_volume_world(k, vec3(cx, cy, w)));
        }
        tau += sum * (len * k.axis_w.w / float(samples));
        from = to;
        ivec3 voxel = ivec3(int(column.x), int(column.y), int(z));
        float value = tau;
        ivec3 h = voxel + ivec3(k.history.x, k.history.y, k.history.z);
        bool inside = h.x >= 0 && h.y >= 0 && h.z >= 0 && h.x < size.x && h.y < size.y && h.z < size.z;
        if (k.sweep.z > 0.5f && inside) {
            float old = br_shadow_history(h);
            // A non-finite or overflowed history is dropped, never blended (it would stay).
            if (old >= 0.0f && old <= 65504.0f) value = mix(old, tau, k.sweep.y);
        }
        br_shadow_store(voxel, value >= 0.0f ? min(value, 65504.0f) : 0.0f);
    }
}
