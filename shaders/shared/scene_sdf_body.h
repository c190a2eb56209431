// The demo host's geometry as a signed distance: a heightfield terrain plus box / sphere /
// capsule primitives combined in file order with union or subtraction, and the sphere
// tracer that casts view rays, shadow-cascade rays and point-light shadow rays against it.
//
// This is a function *body* header (no include guard, no namespace): GLSL includes it at
// global scope, C++ includes it inside a class body (src/host/scene_sdf_cpu.h) so that the
// accessors below are members. Before including it, each side defines:
//   HostFrameConstants frame;                 the frame's constants
//   float br_terrain_texel(ivec2 texel);      terrain height (m) of a texel, any texel
//   GpuPrimitive br_primitive(uint index);    primitive `index` < frame.counts.x

// Terrain height by bilinear interpolation of texel centres, clamped at the edges. Done by
// hand (not with a sampler) so that the GPU and the CPU reference interpolate identically.
float terrain_height(vec2 xz) {
    vec2 texel = (xz - vec2(frame.terrain.z, frame.terrain.w)) / frame.terrain.x;
    vec2 base = floor(texel);
    vec2 f = texel - base;
    ivec2 size = ivec2(int(frame.terrain_extent.x), int(frame.terrain_extent.y));
    ivec2 t00 = clamp(ivec2(base), ivec2(0), size - ivec2(1));
    ivec2 t11 = clamp(ivec2(base) + ivec2(1), ivec2(0), size - ivec2(1));
    float h00 = br_terrain_texel(t00);
    float h10 = br_terrain_texel(ivec2(t11.x, t00.y));
    float h01 = br_terrain_texel(ivec2(t00.x, t11.y));
    float h11 = br_terrain_texel(t11);
    return mix(mix(h00, h10, f.x), mix(h01, h11, f.x), f.y);
}

// Vertical distance to a heightfield scaled by 1/sqrt(1+s^2), s the steepest slope, is a
// lower bound of the Euclidean distance on both sides of the surface: safe to sphere trace.
float terrain_distance(vec3 p) {
    if (frame.terrain_extent.z < 0.5f) return BR_FAR_DISTANCE;
    return (p.y - terrain_height(vec2(p.x, p.z))) * frame.terrain.y;
}

float sd_box(vec3 p, vec3 half_extents, float rounding) {
    vec3 q = abs(p) - (half_extents - vec3(rounding));
    return length(max(q, vec3(0.0f))) + min(max(q.x, max(q.y, q.z)), 0.0f) - rounding;
}

float sd_sphere(vec3 p, float radius) { return length(p) - radius; }

float sd_capsule(vec3 p, vec3 a, vec3 b, float radius) {
    vec3 pa = p - a;
    vec3 ba = b - a;
    float h = clamp(dot(pa, ba) / max(dot(ba, ba), 1e-12f), 0.0f, 1.0f);
    return length(pa - ba * h) - radius;
}

float primitive_distance(GpuPrimitive prim, vec3 p) {
    uint shape = prim.kind.x;
    if (shape == BR_SHAPE_SPHERE) return sd_sphere(p - vec3(prim.center_radius), prim.center_radius.w);
    if (shape == BR_SHAPE_CAPSULE)
        return sd_capsule(p, vec3(prim.seg_a), vec3(prim.seg_b), prim.center_radius.w);
    // Box: rotate the point into the box's frame (rotation about +Y).
    vec3 d = p - vec3(prim.center_radius);
    float c = prim.seg_a.x;
    float s = prim.seg_a.y;
    vec3 q = vec3(c * d.x - s * d.z, d.y, s * d.x + c * d.z);
    return sd_box(q, vec3(prim.half_extents), prim.center_radius.w);
}

// Distance and the albedo of the closest surface; `on_terrain` tells whether that surface is
// the terrain's. A subtraction keeps the albedo of what it carves, so a cave's walls look
// like the terrain around it.
float scene_distance_surface(vec3 p, BR_OUT(vec3) albedo, BR_OUT(bool) on_terrain) {
    float d = terrain_distance(p);
    albedo = vec3(frame.terrain_albedo);
    on_terrain = true;
    for (uint i = 0u; i < frame.counts.x; ++i) {
        GpuPrimitive prim = br_primitive(i);
        // The distance to the bounding sphere bounds the primitive's from below: skip the
        // exact evaluation where it cannot change the result (union: the primitive is
        // farther than d; subtraction: p is farther outside it than -d).
        float to_bound = length(p - vec3(prim.bound)) - prim.bound.w;
        bool subtract = prim.kind.y == BR_OP_SUBTRACT;
        if (subtract ? to_bound > -d : to_bound >= d) continue;
        float dp = primitive_distance(prim, p);
        if (subtract) {
            if (-dp > d) on_terrain = false;
            d = max(d, -dp);
        } else if (dp < d) {
            d = dp;
            albedo = vec3(prim.albedo);
            on_terrain = false;
        }
    }
    return d;
}

float scene_distance(vec3 p) {
    vec3 unused_albedo;
    bool unused_on_terrain;
    return scene_distance_surface(p, unused_albedo, unused_on_terrain);
}

// Terrain normal from central differences one texel apart: the bilinear surface's own
// normal jumps at texel edges, which shows as facets.
vec3 terrain_normal(vec3 p) {
    float e = frame.terrain.x;
    float dx = terrain_height(vec2(p.x + e, p.z)) - terrain_height(vec2(p.x - e, p.z));
    float dz = terrain_height(vec2(p.x, p.z + e)) - terrain_height(vec2(p.x, p.z - e));
    return normalize(vec3(-dx, 2.0f * e, -dz));
}

// Surface normal from the tetrahedron of central differences (4 distance evaluations).
vec3 scene_normal(vec3 p, float h) {
    vec3 k0 = vec3(1.0f, -1.0f, -1.0f);
    vec3 k1 = vec3(-1.0f, -1.0f, 1.0f);
    vec3 k2 = vec3(-1.0f, 1.0f, -1.0f);
    vec3 k3 = vec3(1.0f, 1.0f, 1.0f);
    vec3 n = k0 * scene_distance(p + k0 * h) + k1 * scene_distance(p + k1 * h) +
             k2 * scene_distance(p + k2 * h) + k3 * scene_distance(p + k3 * h);
    float len = length(n);
    return len > 0.0f ? n / len : vec3(0.0f, 1.0f, 0.0f);
}

// Hit tolerance grows with distance, like a pixel's footprint.
float hit_epsilon(float t) { return max(frame.trace.z, frame.trace.y * t); }

// Sphere traces from `origin` along unit `dir` between t_min and t_max. Returns the hit
// distance, or a negative value on a miss. Over-relaxed (Keinert et al. 2014, "Enhanced
// Sphere Tracing"): steps of 1.6 x the distance while successive unbounding spheres
// overlap, falling back to plain steps once they do not; on the heightfield's Lipschitz
// bound this halves the steps of grazing rays. A ray that runs out of steps while
// grazing a surface (within 1% of its length) counts as a hit, so silhouettes have no
// holes.
float trace_scene(vec3 origin, vec3 dir, float t_min, float t_max, uint max_steps) {
    // Only the scene's bounding box can hold a hit: clip the ray to it (slab test).
    // Axis-parallel rays get a tiny finite slope so the slab test never computes 0 * inf.
    vec3 inv = vec3(1.0f / (abs(dir.x) < 1e-12f ? 1e-12f : dir.x),
                    1.0f / (abs(dir.y) < 1e-12f ? 1e-12f : dir.y),
                    1.0f / (abs(dir.z) < 1e-12f ? 1e-12f : dir.z));
    vec3 t0 = (vec3(frame.scene_min) - origin) * inv;
    vec3 t1 = (vec3(frame.scene_max) - origin) * inv;
    vec3 near = min(t0, t1);
    vec3 far = max(t0, t1);
    float enter = max(max(near.x, near.y), near.z);
    float exit = min(min(far.x, far.y), far.z);
    if (enter > exit || exit < t_min) return -1.0f;
    t_max = min(t_max, exit);
    float t = max(t_min, enter);
    float omega = 1.6f;
    float previous_radius = 0.0f;
    float step = 0.0f;
    float d = 0.0f;
    for (uint i = 0u; i < max_steps; ++i) {
        d = scene_distance(origin + dir * t);
        // A relaxed step failed when it landed inside a surface or beyond the union of the
        // two spheres (equality is the flat-wall case: it lands exactly on the far side).
        bool relaxation_failed = omega > 1.0f && (d < 0.0f || (d + previous_radius) <= step);
        if (relaxation_failed) {
            // The relaxed step may have skipped a surface: go back to the plain step.
            t -= step * (1.0f - 1.0f / omega);
            omega = 1.0f;
            step = 0.0f;
            previous_radius = 0.0f;
            continue;
        }
        if (d < hit_epsilon(t)) return t;
        step = d * omega;
        previous_radius = d;
        t += step;
        if (t > t_max) {
            if (omega <= 1.0f) return -1.0f;
            // A relaxed step past the ray's end may also have passed a surface before it
            // (a steep ray through a thin bounding box): take the plain step instead.
            t -= step * (1.0f - 1.0f / omega);
            omega = 1.0f;
            step = 0.0f;
            previous_radius = 0.0f;
            if (t > t_max) return -1.0f;
        }
    }
    return d < 0.01f * t ? t : -1.0f;
}

// 1 when nothing blocks the segment from p to p + dir * dist (point-light shadow rays).
float segment_visibility(vec3 p, vec3 dir, float dist, uint max_steps) {
    float t = trace_scene(p, dir, 0.0f, dist, max_steps);
    return (t < 0.0f || t >= dist) ? 1.0f : 0.0f;
}

GBufferSample gbuffer_sample(vec3 origin, vec3 dir) {
    GBufferSample g;
    g.t = trace_scene(origin, dir, 0.0f, frame.trace.x, frame.counts.z);
    g.normal = vec3(0.0f, 1.0f, 0.0f);
    g.albedo = vec3(0.0f);
    if (g.t >= 0.0f) {
        vec3 p = origin + dir * g.t;
        vec3 albedo;
        bool on_terrain;
        scene_distance_surface(p, albedo, on_terrain);
        g.albedo = albedo;
        g.normal = on_terrain ? terrain_normal(p) : scene_normal(p, max(hit_epsilon(g.t), 1e-3f));
    }
    return g;
}
