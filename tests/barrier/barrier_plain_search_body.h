// The barrier transform's plain search (shared/barrier_transform_body.h as it was before its
// searches were cut short): every candidate of every level offered, all four sets at level 0
// and in the jump flood. The tests hold the transform to choosing the same sites as this.
// A function body, included into an evaluator that defines br_barrier_sites_in and
// br_barrier_nearest_in (tests/barrier/barrier_cpu_test.cpp).

bool barrier_inside_level(ivec3 q, uint edge) {
    return q.x >= 0 && q.y >= 0 && q.z >= 0 && q.x < int(edge) && q.y < int(edge) &&
           q.z < int(edge);
}

// Level k's sites of voxel q (k >= 1), from level k - 1's (br_barrier_sites_in).
uvec4 barrier_reduce_voxel(uvec3 q, BarrierLevelParams params) {
    uint k = params.level.x;
    ivec3 origin = ivec3(params.origin.x, params.origin.y, params.origin.z);
    uint finer_edge = barrier_level_edge(params.level.w, k - 1u);
    ivec3 finer_base = barrier_block_base(origin, k - 1u);
    ivec3 first_child = (barrier_block_base(origin, k) + ivec3(q)) * 2 - finer_base;
    vec3 centre = barrier_level_centre(ivec3(q), k, origin);
    uvec4 best = uvec4(BARRIER_NO_SITE);
    vec4 d2 = vec4(BARRIER_FAR2);
    for (int c = 0; c < 8; ++c) {
        ivec3 child = first_child + ivec3(c & 1, (c >> 1) & 1, (c >> 2) & 1);
        if (barrier_inside_level(child, finer_edge))
            barrier_keep_nearest(centre, br_barrier_sites_in(child), best, d2);
    }
    return best;
}

// The nearest of all of the coarsest level's sites to voxel q's centre.
uvec4 barrier_coarse_voxel(uvec3 q, BarrierLevelParams params) {
    uint k = params.level.x;
    int edge = int(params.level.y);
    vec3 centre =
        barrier_level_centre(ivec3(q), k, ivec3(params.origin.x, params.origin.y, params.origin.z));
    uvec4 best = uvec4(BARRIER_NO_SITE);
    vec4 d2 = vec4(BARRIER_FAR2);
    for (int z = 0; z < edge; ++z)
        for (int y = 0; y < edge; ++y)
            for (int x = 0; x < edge; ++x)
                barrier_keep_nearest(centre, br_barrier_sites_in(ivec3(x, y, z)), best, d2);
    return best;
}

// Voxel q of level k from the nearest sites of level k + 1 and level k's own sites: first
// the nearest of what the parent and its 26 neighbours found and of the sites around q;
// then, per set, level k's sites in the 5^3 voxels (3^3 at level 0: barrier_site_reach)
// around the one holding that site, which sample the same surface twice as densely as the coarser
// level did: the site a coarser level found is only its block's representative, and the nearest
// site is near it, so that is where to look. A set whose site is q itself (distance 0)
// needs no look.
uvec4 barrier_refine_voxel(uvec3 q, BarrierLevelParams params) {
    uint k = params.level.x;
    uint edge = params.level.y;
    uint coarser_edge = params.level.z;
    ivec3 origin = ivec3(params.origin.x, params.origin.y, params.origin.z);
    ivec3 base = barrier_block_base(origin, k);
    vec3 centre = barrier_level_centre(ivec3(q), k, origin);
    uvec4 best = uvec4(BARRIER_NO_SITE);
    vec4 d2 = vec4(BARRIER_FAR2);
    ivec3 parent = ((base + ivec3(q)) >> ivec3(1)) - barrier_block_base(origin, k + 1u);
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                ivec3 p = parent + ivec3(dx, dy, dz);
                if (barrier_inside_level(p, coarser_edge))
                    barrier_keep_nearest(centre, br_barrier_nearest_in(p), best, d2);
            }
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                ivec3 n = ivec3(q) + ivec3(dx, dy, dz);
                if (barrier_inside_level(n, edge))
                    barrier_keep_nearest(centre, br_barrier_sites_in(n), best, d2);
            }
    uvec4 found = best;
    int reach = barrier_site_reach(k);
    for (int lane = 0; lane < 4; ++lane) {
        if (found[lane] == BARRIER_NO_SITE || d2[lane] == 0.0f) continue;
        ivec3 site_world = ivec3(barrier_unpack_site(found[lane])) + origin;
        ivec3 block = (site_world >> ivec3(int(k))) - base;
        for (int dz = -reach; dz <= reach; ++dz)
            for (int dy = -reach; dy <= reach; ++dy)
                for (int dx = -reach; dx <= reach; ++dx) {
                    ivec3 n = block + ivec3(dx, dy, dz);
                    if (!barrier_inside_level(n, edge)) continue;
                    uint site = br_barrier_sites_in(n)[lane];
                    float s2 = barrier_site_distance2(centre, site);
                    if (s2 < d2[lane]) {
                        d2[lane] = s2;
                        best[lane] = site;
                    }
                }
    }
    return best;
}

// One jump-flooding pass of step `step` at level 0 (edge n); the squared distances of the
// sites it keeps come back in d2.
uvec4 barrier_jump_flood_voxel(uvec3 v, uint n, int step, BR_OUT(vec4) d2) {
    vec3 centre = vec3(v);
    uvec4 best = uvec4(BARRIER_NO_SITE);
    d2 = vec4(BARRIER_FAR2);
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                ivec3 u = ivec3(v) + ivec3(dx, dy, dz) * step;
                if (barrier_inside_level(u, n))
                    barrier_keep_nearest(centre, br_barrier_nearest_in(u), best, d2);
            }
    return best;
}
