// An injected fog volume's shape and density texture, shared by the froxel passes and the
// reference renderer (the definition of the texture's sampling). A function body header;
// the includer includes shared/froxel.h (GpuFogVolume) and defines
//   float br_density_texel(uint index);   texel `index` of the density texel pool, 0..1

// p - centre in the volume's own frame: a box's rotation undone (the inverse of its
// unit quaternion q applied: v + 2 w (u x v) + 2 u x (u x v) with u = -q.xyz); a sphere's
// frame is the world's.
vec3 fog_volume_local(GpuFogVolume v, vec3 p) {
    vec3 d = p - vec3(v.center_shape);
    if (v.center_shape.w > 0.5f) return d;
    vec3 u = -vec3(v.orientation);
    vec3 t = 2.0f * cross(u, d);
    return d + v.orientation.w * t + cross(u, t);
}

// Whether p lies in the volume (boundary included).
bool fog_volume_contains(GpuFogVolume v, vec3 p) {
    vec3 local = fog_volume_local(v, p);
    if (v.center_shape.w > 0.5f) return dot(local, local) <= v.extent.w * v.extent.w;
    vec3 q = abs(local) - vec3(v.extent);
    return max(q.x, max(q.y, q.z)) <= 0.0f;
}

// p in the volume's own [0, 1]^3: the box (turned with it), or the box around the sphere.
vec3 fog_volume_unit_coord(GpuFogVolume v, vec3 p) {
    vec3 local = fog_volume_local(v, p);
    if (v.center_shape.w > 0.5f) return local / (2.0f * v.extent.w) + vec3(0.5f);
    return local / (2.0f * vec3(v.extent)) + vec3(0.5f);
}

// The falloff's ramp at p: 0 on the boundary, 1 from `falloff` metres inside on (1
// without a falloff): soft edges.
float fog_volume_edge(GpuFogVolume v, vec3 p) {
    float falloff = v.uvw_scale.w;
    if (!(falloff > 0.0f)) return 1.0f;
    vec3 local = fog_volume_local(v, p);
    float inside;
    if (v.center_shape.w > 0.5f) {
        inside = v.extent.w - length(local);
    } else {
        vec3 q = vec3(v.extent) - abs(local);
        inside = min(q.x, min(q.y, q.z));
    }
    return clamp(inside / falloff, 0.0f, 1.0f);
}

// The density at p relative to the volume's coefficients: the falloff's ramp times (1
// without a texture) the texture, trilinear between texel centres of the texture repeated
// in every direction, at uvw = unit coordinate x scale + offset.
float fog_volume_density(GpuFogVolume v, vec3 p) {
    float edge = fog_volume_edge(v, p);
    if (v.texture.x == 0u) return edge;
    vec3 uvw = fog_volume_unit_coord(v, p) * vec3(v.uvw_scale) + vec3(v.uvw_offset);
    vec3 size = vec3(float(v.texture.x), float(v.texture.y), float(v.texture.z));
    vec3 x = (uvw - floor(uvw)) * size - vec3(0.5f);  // in texels, centres at integers
    vec3 i0 = floor(x);
    vec3 f = x - i0;
    ivec3 dims = ivec3(int(v.texture.x), int(v.texture.y), int(v.texture.z));
    ivec3 a = ivec3(int(i0.x), int(i0.y), int(i0.z));
    // Wrap both neighbours into [0, dims) (a may be -1 at the low edge).
    ivec3 lo = ivec3((a.x + dims.x) % dims.x, (a.y + dims.y) % dims.y, (a.z + dims.z) % dims.z);
    ivec3 hi = ivec3((a.x + 1) % dims.x, (a.y + 1) % dims.y, (a.z + 1) % dims.z);
    uint base = v.texture.w;
    uint sx = v.texture.x;
    uint sxy = v.texture.x * v.texture.y;
    float c000 = br_density_texel(base + uint(lo.x) + uint(lo.y) * sx + uint(lo.z) * sxy);
    float c100 = br_density_texel(base + uint(hi.x) + uint(lo.y) * sx + uint(lo.z) * sxy);
    float c010 = br_density_texel(base + uint(lo.x) + uint(hi.y) * sx + uint(lo.z) * sxy);
    float c110 = br_density_texel(base + uint(hi.x) + uint(hi.y) * sx + uint(lo.z) * sxy);
    float c001 = br_density_texel(base + uint(lo.x) + uint(lo.y) * sx + uint(hi.z) * sxy);
    float c101 = br_density_texel(base + uint(hi.x) + uint(lo.y) * sx + uint(hi.z) * sxy);
    float c011 = br_density_texel(base + uint(lo.x) + uint(hi.y) * sx + uint(hi.z) * sxy);
    float c111 = br_density_texel(base + uint(hi.x) + uint(hi.y) * sx + uint(hi.z) * sxy);
    float c00 = mix(c000, c100, f.x);
    float c10 = mix(c010, c110, f.x);
    float c01 = mix(c001, c101, f.x);
    float c11 = mix(c011, c111, f.x);
    return edge * mix(mix(c00, c10, f.y), mix(c01, c11, f.y), f.z);
}
