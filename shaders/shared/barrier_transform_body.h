// The barrier's hierarchical distance transform (after [Cuntz07], "Fast Hierarchical 3D
// Distance Transforms on the GPU", Cuntz and Kolb 2007), one function per pass and voxel:
//   reduce     the site pyramid: a level-k voxel keeps, of each set, the site among its 8
//              children nearest its centre (levels 1 .. K, level K about BARRIER_COARSEST
//              voxels along an edge; blocks aligned to the world, shared/barrier.h);
//              level-k sites are level-(k-1) sites, so every candidate below is a real
//              voxel of its set;
//   coarse     at level K, an exact search over all of the level's sites;
//   refine     from level K - 1 down to 0, a voxel takes the nearest of the sites its
//              coarser parent and the parent's 26 neighbours found and of its own level's
//              sites in its 3^3 neighbourhood, then looks again, set by set, at its own
//              level's sites in the 5^3 voxels (3^3 at level 0) around the site so found;
//   jump flood one jump-flooding pass (Rong and Tan 2006) of step 1 over level 0: the
//              nearest of the sites found by the voxel and its 26 neighbours.
// What keeps it cheap without changing a site it chooses: level 0's sites are its voxels,
// so its refine reads them as masks (the neighbours pass stores, per voxel, which of its 27
// neighbours lie in dangerous and in deadly fog: one texel where it would read 27 classes)
// and looks only for the two sets a voxel is not in (barrier_refine_seed_voxel: the same
// candidates in the same order as barrier_refine_voxel at level 0); the jump flood too; a
// search around a site leaves out the blocks that cannot hold a nearer one
// (barrier_search_box).
// Candidates are offered in one fixed order (z outermost, x innermost) and ties keep the
// first, so the GPU and the CPU twin choose the same sites. Distances are to voxel centres,
// exact in float (shared/barrier.h); every site offered is a real voxel of its set, so the
// transform never reports a distance below the exact one.
//
// A function *body* header (no include guard, no namespace). Before including it, each side
// defines:
//   uvec4 br_barrier_sites_in(ivec3 q);    the sites of the level a pass builds on
//   uvec4 br_barrier_nearest_in(ivec3 q);  the nearest sites found at the level below
//                                          (refine: level k + 1; jump flood: level 0)
//   uvec4 br_barrier_neighbours_in(ivec3 v);  level 0's refine: the four sets' neighbour
//                                          masks of voxel v (barrier_neighbour_sets)
//   uint br_barrier_class_row_in(ivec3 v);  the neighbours pass: the classes of voxels
//                                          v - (1, 0, 0), v and v + (1, 0, 0) in bytes 0, 1
//                                          and 2 (0 outside the box)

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

// The part of a search around level k's block `block` (offsets -reach .. reach on each axis,
// within the level of edge `edge`) that may hold a site nearer to p than sqrt(d2): every site
// of a block lies in it (a level-k site is one of its children's), so a block whose gap to
// p along one axis alone is no less than sqrt(d2) holds none the search would keep (it keeps
// only a strictly nearer one). Along an axis the gap first falls, then grows, so what is
// left is a box: offsets from..to (empty where from > to). The sites chosen are those of the
// whole search; it looks at fewer voxels when the site found lies far away.
void barrier_search_box(vec3 p, ivec3 block, uint k, ivec3 origin, uint edge, int reach,
                        float d2, BR_OUT(ivec3) from, BR_OUT(ivec3) to) {
    int size = int(1u << k);
    ivec3 first = (barrier_block_base(origin, k) + block) * size - origin;
    from = max(ivec3(-reach), -block);
    to = min(ivec3(reach), ivec3(int(edge) - 1) - block);
    for (int axis = 0; axis < 3; ++axis) {
        int lo = reach + 1, hi = -reach - 1;
        for (int e = from[axis]; e <= to[axis]; ++e) {
            float start = float(first[axis] + e * size);
            float gap = max(max(start - p[axis], p[axis] - (start + float(size - 1))), 0.0f);
            if (gap * gap < d2) {
                lo = min(lo, e);
                hi = max(hi, e);
            }
        }
        from[axis] = lo;
        to[axis] = hi;
    }
}

// The refine's last look for one set (lane `lane` of level k's sites, of edge `edge`): its
// sites around the block holding `best`, the nearest so far at squared distance d2 from p,
// within barrier_site_reach(k) blocks, in order (barrier_search_box leaves out the blocks
// that cannot hold a nearer one). None when the set has no site or p's voxel is one.
void barrier_search_set(int lane, vec3 p, uint k, ivec3 origin, uint edge, BR_INOUT(uint) best,
                        BR_INOUT(float) d2) {
    if (best == BARRIER_NO_SITE || d2 == 0.0f) return;
    ivec3 base = barrier_block_base(origin, k);
    ivec3 block = ((ivec3(barrier_unpack_site(best)) + origin) >> ivec3(int(k))) - base;
    ivec3 from, to;
    barrier_search_box(p, block, k, origin, edge, barrier_site_reach(k), d2, from, to);
    // One loop over the box, x fastest (cheaper than three nested ones where a SIMD lane
    // runs the loops of its neighbours' boxes too).
    ivec3 extent = to - from + ivec3(1);
    int count = all(greaterThan(extent, ivec3(0))) ? extent.x * extent.y * extent.z : 0;
    ivec3 d = from;
    for (int i = 0; i < count; ++i) {
        uint site = br_barrier_sites_in(block + d)[lane];
        float s2 = barrier_site_distance2(p, site);
        if (s2 < d2) {
            d2 = s2;
            best = site;
        }
        bool row_done = d.x == to.x;
        bool plane_done = row_done && d.y == to.y;
        d.x = row_done ? from.x : d.x + 1;
        d.y = plane_done ? from.y : (row_done ? d.y + 1 : d.y);
        d.z = plane_done ? d.z + 1 : d.z;
    }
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
    // One call per set, so that each reads its lane of the sites by a constant index.
    barrier_search_set(0, centre, k, origin, edge, best.x, d2.x);
    barrier_search_set(1, centre, k, origin, edge, best.y, d2.y);
    barrier_search_set(2, centre, k, origin, edge, best.z, d2.z);
    barrier_search_set(3, centre, k, origin, edge, best.w, d2.w);
    return best;
}

// ---- Level 0 through neighbour masks ---------------------------------------------------
// Bit i = (dz + 1) * 9 + (dy + 1) * 3 + (dx + 1) of a mask is the neighbour at (dx, dy, dz):
// counting i up visits the neighbours z outermost, x innermost, the order of every loop here.
ivec3 barrier_neighbour_offset(int i) {
    return ivec3(i % 3, (i / 3) % 3, i / 9) - ivec3(1);
}

// The neighbours pass: which of voxel v's 27 neighbours (itself included) lie in the box
// and in dangerous fog (x), and in deadly fog (y), from the classes, three along x at a time
// (br_barrier_class_row_in).
uvec2 barrier_neighbours_voxel(ivec3 v) {
    uvec2 masks = uvec2(0u);
    int i = 0;
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy) {
            uint row = br_barrier_class_row_in(v + ivec3(0, dy, dz));
            for (int dx = 0; dx < 3; ++dx) {
                uint cls = (row >> uint(8 * dx)) & 255u;
                masks.x |= (cls & BARRIER_DANGEROUS) != 0u ? 1u << uint(i) : 0u;
                masks.y |= (cls & BARRIER_DEADLY) != 0u ? 1u << uint(i) : 0u;
                ++i;
            }
        }
    return masks;
}

// The four sets' masks, in the order of the site lanes, from the pair the neighbours pass
// stored for voxel v: outside a class is the box's neighbours that are not in it.
uvec4 barrier_neighbour_sets(uvec2 masks, ivec3 v, uint n) {
    uint row = 2u | (v.x > 0 ? 1u : 0u) | (v.x + 1 < int(n) ? 4u : 0u);
    uint plane = (row << 3u) | (v.y > 0 ? row : 0u) | (v.y + 1 < int(n) ? row << 6u : 0u);
    uint box = (plane << 9u) | (v.z > 0 ? plane : 0u) | (v.z + 1 < int(n) ? plane << 18u : 0u);
    return uvec4(masks.x, box & ~masks.x, masks.y, box & ~masks.y);
}

// Level 0 looks, per interface, only for the side a voxel is not on: the side it is on holds
// the voxel itself, at distance 0, whatever else is offered. Of a voxel of class cls, the
// lanes of those sets: x of the dangerous interface (1 inside, 0 outside), y of the deadly.
uvec2 barrier_other_sides(uvec4 lanes, uint cls) {
    return uvec2((cls & BARRIER_DANGEROUS) != 0u ? lanes.y : lanes.x,
                 (cls & BARRIER_DEADLY) != 0u ? lanes.w : lanes.z);
}

// barrier_keep_nearest for the two lanes of barrier_other_sides.
void barrier_keep_nearest_sides(vec3 p, uvec2 candidate, BR_INOUT(uvec2) best,
                                BR_INOUT(vec2) best_d2) {
    for (int i = 0; i < 2; ++i) {
        float d2 = barrier_site_distance2(p, candidate[i]);
        if (d2 < best_d2[i]) {
            best_d2[i] = d2;
            best[i] = candidate[i];
        }
    }
}

// The level-0 refine's last look for one of the sets a voxel of class cls is not in (lane
// `side` of barrier_other_sides): the members of the 3^3 around `best`, the nearest so far at
// squared distance d2 from p, in order.
void barrier_search_side(int side, vec3 p, uint cls, BR_INOUT(uint) best, BR_INOUT(float) d2) {
    if (best == BARRIER_NO_SITE) return;
    ivec3 found = ivec3(barrier_unpack_site(best));
    vec3 to_found = vec3(found) - p;
    uint members = barrier_other_sides(br_barrier_neighbours_in(found), cls)[side];
    int i = 0;
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                vec3 d = to_found + vec3(float(dx), float(dy), float(dz));
                float s2 = dot(d, d);
                if (((members >> uint(i)) & 1u) != 0u && s2 < d2) {
                    d2 = s2;
                    best = barrier_pack_site(uvec3(found + ivec3(dx, dy, dz)));
                }
                ++i;
            }
}

// barrier_refine_voxel at level 0, for the two sets a voxel is not in (it is its own site in
// the other two), with level 0's sites read from the neighbour masks: each set is offered the
// same candidates in the same order (a neighbour outside the box or outside the set offers no
// site, which the search never keeps), so the same sites are chosen.
uvec4 barrier_refine_seed_voxel(uvec3 q, BarrierLevelParams params) {
    uint coarser_edge = params.level.z;
    ivec3 origin = ivec3(params.origin.x, params.origin.y, params.origin.z);
    vec3 centre = barrier_level_centre(ivec3(q), 0u, origin);
    uvec4 around = br_barrier_neighbours_in(ivec3(q));
    // q's own bit (13) says which sets it is in.
    uint cls = (((around.x >> 13u) & 1u) != 0u ? BARRIER_DANGEROUS : 0u) |
               (((around.z >> 13u) & 1u) != 0u ? BARRIER_DEADLY : 0u);
    uvec2 best = uvec2(BARRIER_NO_SITE);
    vec2 d2 = vec2(BARRIER_FAR2);
    ivec3 parent =
        ((barrier_block_base(origin, 0u) + ivec3(q)) >> ivec3(1)) - barrier_block_base(origin, 1u);
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                ivec3 p = parent + ivec3(dx, dy, dz);
                if (barrier_inside_level(p, coarser_edge))
                    barrier_keep_nearest_sides(
                        centre, barrier_other_sides(br_barrier_nearest_in(p), cls), best, d2);
            }
    // Level 0's own sites around q: the candidates of one ring of the 3^3 lie at one distance
    // (its 6 faces 1, its 12 edges 2, its 8 corners 3; q itself is in neither set), so of all
    // 27 in order the search keeps the first member of the nearest ring that holds one, if it
    // is nearer.
    const uint faces = 0x415410u, edges = 0x2aa8aaau, corners = 0x5140145u;
    uvec2 members = barrier_other_sides(around, cls);
    for (int side = 0; side < 2; ++side) {
        uint m = members[side];
        uint ring = (m & faces) != 0u ? m & faces : (m & edges) != 0u ? m & edges : m & corners;
        float ring2 = (m & faces) != 0u ? 1.0f : (m & edges) != 0u ? 2.0f : 3.0f;
        if (ring != 0u && ring2 < d2[side]) {
            d2[side] = ring2;
            ivec3 closest = ivec3(q) + barrier_neighbour_offset(findLSB(ring));
            best[side] = barrier_pack_site(uvec3(closest));
        }
    }
    // Per set, the 3^3 around the site found, in order; one call per set, so that each reads
    // its lane by a constant index.
    barrier_search_side(0, centre, cls, best.x, d2.x);
    barrier_search_side(1, centre, cls, best.y, d2.y);
    uvec4 result = barrier_own_sites(cls, q);
    if ((cls & BARRIER_DANGEROUS) != 0u)
        result.y = best.x;
    else
        result.x = best.x;
    if ((cls & BARRIER_DEADLY) != 0u)
        result.w = best.y;
    else
        result.z = best.y;
    return result;
}

// One jump-flooding pass of step `step` at level 0 (edge n) for voxel v of class cls: the
// squared distances to the nearest sites of the sets it is not in (barrier_other_sides), as
// barrier_signed_voxels reads them.
vec4 barrier_jump_flood_voxel(uvec3 v, uint n, int step, uint cls) {
    vec3 centre = vec3(v);
    uvec2 best = uvec2(BARRIER_NO_SITE);
    vec2 d2 = vec2(BARRIER_FAR2);
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                ivec3 u = ivec3(v) + ivec3(dx, dy, dz) * step;
                if (barrier_inside_level(u, n))
                    barrier_keep_nearest_sides(
                        centre, barrier_other_sides(br_barrier_nearest_in(u), cls), best, d2);
            }
    return vec4(d2.x, d2.x, d2.y, d2.y);
}
