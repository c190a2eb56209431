#include "world/world_grid.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "shared/fog_tile.h"

namespace brume::world {

namespace {

// A cell's corners mapped into a model's lattice round differently on the GPU (float) than
// here (double): the tiles a cell reads are taken this much wider (in model voxels), so a
// sample that lands on a tile boundary finds its tile among them either way.
constexpr double k_lattice_epsilon = 1.0e-3;
// Cells classified per frame at most, in tile-write budgets: cells waiting on their model
// tiles are passed over, and this bounds the frame's work when many wait.
constexpr std::uint32_t k_examined_per_write = 8;

std::uint32_t bits(float f) {
    return std::bit_cast<std::uint32_t>(f);
}

}  // namespace

std::size_t UniformKeyHash::operator()(const UniformKey& k) const {
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the words
    for (std::uint32_t w : k) h = (h ^ w) * 1099511628211ull;
    return std::size_t(h);
}

CellClass classify_cell(const WorldVolumeSettings& s, glm::uvec3 cell,
                        std::span<const std::uint32_t> touching, const FogInstances& instances,
                        const ModelTileCache& cache, std::vector<std::uint64_t>& needed) {
    needed.clear();
    const double size = s.cell_size_m;
    const glm::dvec3 wlo = glm::dvec3(s.origin_m) + glm::dvec3(cell) * size;
    std::uint32_t contributing = 0;
    bool uniform_candidate = false;
    float uniform_density = 0.0f, uniform_distance_m = 0.0f;
    std::uint32_t uniform_slot = 0;
    double nearest_empty_m = std::numeric_limits<double>::infinity();

    for (const std::uint32_t slot : touching) {
        const Placement& p = instances.placement(slot);
        const InstanceRecord& record = instances.records()[slot];
        const voxel::FogModelHeader& header = cache.header(record.model);
        const std::vector<voxel::TileEntry>& tiles = cache.tiles(record.model);
        glm::dvec3 a(std::numeric_limits<double>::infinity()), b(-a);
        for (int corner = 0; corner < 8; ++corner) {
            const glm::dvec3 w =
                wlo + size * glm::dvec3((corner & 1) ? 1.0 : 0.0, (corner & 2) ? 1.0 : 0.0,
                                        (corner & 4) ? 1.0 : 0.0);
            const glm::dvec3 l = glm::dvec3(p.world_to_lattice * glm::dvec4(w, 1.0));
            a = glm::min(a, l);
            b = glm::max(b, l);
        }
        a -= k_lattice_epsilon;
        b += k_lattice_epsilon;
        const bool inside = glm::all(glm::greaterThanEqual(a, glm::dvec3(0.0))) &&
                            glm::all(glm::lessThanEqual(b, p.lattice_extent));
        // Outside its lattice a model reads as its nearest lattice point (and no density), which
        // lies in the tiles of the clamped box: those are the tiles the cell reads.
        const glm::uvec3 last = header.grid.tiles - 1u;
        const double span = double(shd::FOG_TILE_SPAN);
        const glm::uvec3 t0 = glm::min(
            glm::uvec3(glm::floor(glm::clamp(a, glm::dvec3(0.0), p.lattice_extent) / span)), last);
        const glm::uvec3 t1 = glm::min(
            glm::uvec3(glm::floor(glm::clamp(b, glm::dvec3(0.0), p.lattice_extent) / span)), last);

        bool any_compressed = false, any_empty = false, any_uniform = false, one_value = true;
        float density = 0.0f, distance = 0.0f;
        for (std::uint32_t z = t0.z; z <= t1.z; ++z)
            for (std::uint32_t y = t0.y; y <= t1.y; ++y)
                for (std::uint32_t x = t0.x; x <= t1.x; ++x) {
                    const std::uint64_t index = header.grid.index({x, y, z});
                    const voxel::TileEntry& e = tiles[index];
                    switch (e.kind) {
                        case voxel::TileKind::empty:
                            any_empty = true;
                            break;
                        case voxel::TileKind::uniform:
                            if (!any_uniform) {
                                density = e.density;
                                distance = e.distance;
                                any_uniform = true;
                            } else if (bits(e.density) != bits(density) ||
                                       bits(e.distance) != bits(distance)) {
                                one_value = false;
                            }
                            break;
                        case voxel::TileKind::compressed:
                            any_compressed = true;
                            needed.push_back(ModelTileCache::key(record.model, index));
                            break;
                    }
                }
        if (!any_compressed && !any_uniform) {
            // Empty tiles only: no density, and a distance of at least the model's range.
            nearest_empty_m = std::min(nearest_empty_m, header.distance_range * record.scale);
            continue;
        }
        ++contributing;
        uniform_candidate = !any_compressed && !any_empty && one_value && inside;
        uniform_density = density;
        uniform_distance_m = distance * record.scale;
        uniform_slot = slot;
    }

    CellClass out;
    if (contributing == 0) {
        out.content = CellContent::empty;
        return out;
    }
    if (contributing == 1 && uniform_candidate && double(uniform_distance_m) <= nearest_empty_m) {
        const FogMaterial& m = instances.records()[uniform_slot].material;
        out.content = CellContent::uniform;
        out.key = {bits(uniform_density),
                   bits(uniform_distance_m),
                   bits(m.scattering_albedo.x),
                   bits(m.scattering_albedo.y),
                   bits(m.scattering_albedo.z),
                   bits(m.extinction_per_m),
                   m.noise_type,
                   bits(m.noise_scale_m),
                   bits(m.noise_strength),
                   std::uint32_t(m.danger)};
        return out;
    }
    std::sort(needed.begin(), needed.end());
    needed.erase(std::unique(needed.begin(), needed.end()), needed.end());
    out.content = CellContent::composited;
    return out;
}

// ---- The grid ------------------------------------------------------------------------------

WorldGrid::WorldGrid(const WorldVolumeSettings& settings, WarningSink warn)
    : settings_(settings), warn_(std::move(warn)) {
    const std::size_t n = std::size_t(settings.cells.x) * settings.cells.y * settings.cells.z;
    cells_.resize(n);
    indirection_.assign(n, indirection_empty);
    slot_use_.assign(settings.atlas_tiles, SlotUse::free);
    slot_key_.resize(settings.atlas_tiles);
    // Popped from the back: slot 0 first.
    free_.resize(settings.atlas_tiles);
    for (std::uint32_t i = 0; i < settings.atlas_tiles; ++i)
        free_[i] = std::uint16_t(settings.atlas_tiles - 1u - i);
    dirty_.reserve(n);
    order_.reserve(n);
}

glm::uvec3 WorldGrid::cell_at(std::uint32_t i) const {
    const glm::uvec3 n = settings_.cells;
    return {i % n.x, (i / n.x) % n.y, i / (n.x * n.y)};
}

void WorldGrid::mark_dirty(std::uint32_t cell) {
    if (cells_[cell].dirty) return;
    cells_[cell].dirty = true;
    dirty_.push_back(cell);
}

void WorldGrid::mark_all_dirty() {
    for (std::uint32_t i = 0; i < cells_.size(); ++i) mark_dirty(i);
}

void WorldGrid::apply(const InstanceChange& change) {
    const auto each = [&](const CellBox& box, auto&& f) {
        for (int z = box.lo.z; z <= box.hi.z; ++z)
            for (int y = box.lo.y; y <= box.hi.y; ++y)
                for (int x = box.lo.x; x <= box.hi.x; ++x) f(cell_index(glm::uvec3(x, y, z)));
    };
    if (change.before == change.after) {  // moved within its cells, or a new material
        each(change.after, [&](std::uint32_t c) { mark_dirty(c); });
        return;
    }
    each(change.before, [&](std::uint32_t c) {
        std::vector<std::uint32_t>& list = cells_[c].instances;
        const auto it = std::find(list.begin(), list.end(), change.slot);
        if (it != list.end()) {
            *it = list.back();
            list.pop_back();
        }
        mark_dirty(c);
    });
    each(change.after, [&](std::uint32_t c) {
        cells_[c].instances.push_back(change.slot);
        mark_dirty(c);
    });
}

void WorldGrid::set_texel(std::uint32_t cell, std::uint16_t texel) {
    if (indirection_[cell] == texel) return;
    indirection_[cell] = texel;
    indirection_changed_ = true;
}

void WorldGrid::release(std::uint32_t c) {
    Cell& cell = cells_[c];
    if (cell.holds == Holds::own) {
        slot_use_[cell.slot] = SlotUse::free;
        free_.push_back(cell.slot);
        --own_tiles_;
    } else if (cell.holds == Holds::shared) {
        const auto it = shared_.find(slot_key_[cell.slot]);
        --uniform_cells_;
        if (--it->second.cells == 0) {
            slot_use_[cell.slot] = SlotUse::free;
            free_.push_back(cell.slot);
            shared_.erase(it);
        }
    }
    cell.holds = Holds::nothing;
}

float WorldGrid::distance_to(std::uint32_t cell, glm::vec3 camera) const {
    const glm::vec3 lo = settings_.origin_m + glm::vec3(cell_at(cell)) * settings_.cell_size_m;
    const glm::vec3 d =
        glm::max(glm::max(lo - camera, camera - (lo + settings_.cell_size_m)), 0.0f);
    return glm::length(d);
}

bool WorldGrid::take_far_slot(std::uint32_t c, float distance, glm::vec3 camera,
                              std::uint16_t& slot) {
    if (!far_built_) {
        far_.clear();
        for (std::uint32_t i = 0; i < cells_.size(); ++i)
            if (cells_[i].holds != Holds::nothing) far_.emplace_back(distance_to(i, camera), i);
        std::sort(far_.begin(), far_.end());
        far_built_ = true;
    }
    while (!far_.empty() && far_.back().first > distance) {
        const std::uint32_t f = far_.back().second;
        far_.pop_back();
        Cell& victim = cells_[f];
        if (f == c) continue;
        if (victim.holds == Holds::own) {
            --own_tiles_;
        } else if (victim.holds == Holds::shared) {
            const auto it = shared_.find(slot_key_[victim.slot]);
            if (it->second.cells != 1) continue;  // others read it: dropping frees nothing
            shared_.erase(it);
            --uniform_cells_;
        } else {
            continue;
        }
        slot = victim.slot;
        slot_use_[slot] = SlotUse::free;  // the caller takes it
        victim.holds = Holds::nothing;
        victim.dropped = true;
        set_texel(f, indirection_empty);
        mark_dirty(f);
        warn_full();
        return true;
    }
    // No farther cell to take from: this one waits, read as empty, which is a full atlas too.
    warn_full();
    return false;
}

void WorldGrid::warn_full() {
    if (warned_full_ || !warn_) return;
    warned_full_ = true;
    warn_(fmt::format(
        "world volume: the tile atlas ({} tiles, WorldVolumeSettings::atlas_tiles) is "
        "full: the cells farthest from the camera are dropped (read as empty) for nearer "
        "ones and come back when room frees up (said once)",
        settings_.atlas_tiles));
}

bool WorldGrid::slot_to_write(std::uint32_t c, float distance, glm::vec3 camera,
                              std::uint16_t& slot) {
    Cell& cell = cells_[c];
    if (cell.holds == Holds::own) {  // rewritten in place
        slot = cell.slot;
        slot_use_[slot] = SlotUse::free;
        --own_tiles_;
        cell.holds = Holds::nothing;
        return true;
    }
    if (cell.holds == Holds::shared) {
        const auto it = shared_.find(slot_key_[cell.slot]);
        if (it->second.cells == 1) {  // only this cell reads it: rewritten in place
            slot = cell.slot;
            slot_use_[slot] = SlotUse::free;
            shared_.erase(it);
            --uniform_cells_;
            cell.holds = Holds::nothing;
            return true;
        }
    }
    // A new slot, and only then the shared one let go: a cell that finds none keeps reading it.
    if (!free_.empty()) {
        slot = free_.back();
        free_.pop_back();
    } else if (!take_far_slot(c, distance, camera, slot)) {
        return false;
    }
    release(c);
    return true;
}

void WorldGrid::update(glm::vec3 camera, const FogInstances& instances, ModelTileCache& cache,
                       WorldFrameUpdate& out) {
    out.loads.clear();
    // The writes' instance lists keep their memory for the next frame's writes.
    for (TileWrite& w : out.writes) spare_lists_.push_back(std::move(w.instances));
    out.writes.clear();
    indirection_changed_ = false;
    far_built_ = false;
    if (!dirty_.empty()) {
        order_.clear();
        for (const std::uint32_t c : dirty_) order_.emplace_back(distance_to(c, camera), c);
        const std::uint32_t max_writes = settings_.tile_updates_per_frame;
        const std::uint32_t max_loads = settings_.model_tile_loads_per_frame;
        const std::uint32_t max_examined = std::uint32_t(std::min<std::uint64_t>(
            std::uint64_t(k_examined_per_write) * max_writes, cells_.size()));
        // Only the nearest max_examined can be examined: those in order, the rest left as they
        // are (linear in the dirty cells, not n log n).
        if (order_.size() > max_examined) {
            std::nth_element(order_.begin(), order_.begin() + max_examined, order_.end());
            order_.resize(max_examined);
        }
        std::sort(order_.begin(), order_.end());
        std::uint32_t examined = 0;
        const auto write = [&](std::uint32_t c, std::uint16_t slot) {
            TileWrite& w = out.writes.emplace_back();
            if (!spare_lists_.empty()) {
                w.instances = std::move(spare_lists_.back());
                spare_lists_.pop_back();
            }
            w.cell = cell_at(c);
            w.atlas_tile = slot;
            w.instances.assign(cells_[c].instances.begin(), cells_[c].instances.end());
        };
        const auto done = [&](std::uint32_t c, std::uint16_t texel) {
            set_texel(c, texel);
            cells_[c].dirty = false;
            cells_[c].dropped = false;
        };
        for (const auto& [distance, c] : order_) {
            if (out.writes.size() >= max_writes || examined >= max_examined) break;
            ++examined;
            Cell& cell = cells_[c];
            const CellClass cls =
                classify_cell(settings_, cell_at(c), cell.instances, instances, cache, needed_);
            if (cls.content == CellContent::empty) {
                release(c);
                done(c, indirection_empty);
            } else if (cls.content == CellContent::uniform) {
                if (const auto it = shared_.find(cls.key); it != shared_.end()) {
                    // The value is in the atlas already: read it, no write.
                    if (!(cell.holds == Holds::shared && cell.slot == it->second.slot)) {
                        const std::uint16_t shared_slot = it->second.slot;
                        release(c);
                        ++shared_.at(cls.key).cells;
                        ++uniform_cells_;
                        cell.holds = Holds::shared;
                        cell.slot = shared_slot;
                    }
                    done(c, cell.slot);
                    continue;
                }
                std::uint16_t slot = 0;
                if (!slot_to_write(c, distance, camera, slot)) continue;
                slot_use_[slot] = SlotUse::shared;
                slot_key_[slot] = cls.key;
                shared_.emplace(cls.key, Shared{slot, 1u});
                ++uniform_cells_;
                cell.holds = Holds::shared;
                cell.slot = slot;
                write(c, slot);
                done(c, slot);
            } else {
                // Every compressed tile resident (each ask queues what is missing), and room in
                // the frame's loads for those not listed yet.
                bool ready = true;
                payloads_.clear();
                std::uint32_t new_loads = 0;
                for (const std::uint64_t k : needed_) {
                    const voxel::TilePayload* p =
                        cache.request(std::uint32_t(k >> 32), k & 0xffffffffull);
                    ready = ready && p != nullptr;
                    payloads_.push_back(p);
                    new_loads += p != nullptr && !cache.listed(k) ? 1u : 0u;
                }
                if (!ready) {
                    // More than the cache holds at once can never be resident together.
                    const std::uint64_t room =
                        cache.settings().byte_budget / sizeof(voxel::TilePayload);
                    if (needed_.size() > room && !warned_oversize_ && warn_) {
                        warned_oversize_ = true;
                        warn_(fmt::format(
                            "world volume: cell ({}, {}, {}) reads {} compressed model tiles, "
                            "more than the model tile cache holds ({}, "
                            "WorldVolumeSettings::model_cache_bytes): it keeps its old content "
                            "(an instance scaled far down?) (said once)",
                            cell_at(c).x, cell_at(c).y, cell_at(c).z, needed_.size(), room));
                    }
                    continue;
                }
                if (!out.writes.empty() && out.loads.size() + new_loads > max_loads) continue;
                std::uint16_t slot = 0;
                if (!slot_to_write(c, distance, camera, slot)) continue;
                slot_use_[slot] = SlotUse::own;
                ++own_tiles_;
                cell.holds = Holds::own;
                cell.slot = slot;
                for (std::size_t i = 0; i < needed_.size(); ++i) {
                    if (cache.listed(needed_[i])) continue;
                    cache.list(needed_[i]);
                    out.loads.push_back(ModelTileLoad{std::uint32_t(needed_[i] >> 32),
                                                      needed_[i] & 0xffffffffull, payloads_[i]});
                }
                write(c, slot);
                done(c, slot);
            }
        }
        std::erase_if(dirty_, [&](std::uint32_t c) { return !cells_[c].dirty; });
    }
    out.indirection = indirection_;
    out.indirection_changed = indirection_changed_;
}

std::uint32_t WorldGrid::dropped_cells() const {
    std::uint32_t n = 0;
    for (const std::uint32_t c : dirty_) n += cells_[c].dropped ? 1u : 0u;
    return n;
}

std::uint64_t WorldGrid::cpu_bytes() const {
    std::uint64_t bytes =
        cells_.capacity() * sizeof(Cell) + indirection_.capacity() * sizeof(std::uint16_t) +
        free_.capacity() * sizeof(std::uint16_t) + slot_use_.capacity() +
        slot_key_.capacity() * sizeof(UniformKey) + dirty_.capacity() * sizeof(std::uint32_t) +
        order_.capacity() * sizeof(order_[0]) + far_.capacity() * sizeof(far_[0]) +
        needed_.capacity() * sizeof(std::uint64_t) + payloads_.capacity() * sizeof(void*);
    for (const Cell& c : cells_) bytes += c.instances.capacity() * sizeof(std::uint32_t);
    // Hash nodes: the key, the value and a next pointer; the bucket array.
    for (const auto& l : spare_lists_) bytes += sizeof(l) + l.capacity() * sizeof(std::uint32_t);
    bytes += shared_.size() * (sizeof(UniformKey) + sizeof(Shared) + sizeof(void*)) +
             shared_.bucket_count() * sizeof(void*);
    return bytes;
}

// ---- Tests ---------------------------------------------------------------------------------

std::vector<std::string> WorldGrid::check_invariants() const {
    std::vector<std::string> problems;
    const auto problem = [&](std::string p) {
        if (problems.size() < 20) problems.push_back(std::move(p));
    };
    const std::uint32_t n_slots = settings_.atlas_tiles;
    std::vector<std::uint32_t> own_refs(n_slots, 0), shared_refs(n_slots, 0),
        free_count(n_slots, 0);
    std::uint32_t own = 0, uniform = 0;
    for (std::uint32_t c = 0; c < cells_.size(); ++c) {
        const Cell& cell = cells_[c];
        const std::uint16_t want = cell.holds == Holds::nothing ? indirection_empty : cell.slot;
        if (indirection_[c] != want)
            problem(fmt::format("cell {}: indirection {:#06x}, holds {:#06x}", c, indirection_[c],
                                want));
        if (cell.holds == Holds::own) {
            ++own;
            ++own_refs[cell.slot];
            if (slot_use_[cell.slot] != SlotUse::own)
                problem(fmt::format("cell {}: own slot {} is not marked own", c, cell.slot));
        } else if (cell.holds == Holds::shared) {
            ++uniform;
            ++shared_refs[cell.slot];
            if (slot_use_[cell.slot] != SlotUse::shared)
                problem(fmt::format("cell {}: shared slot {} is not marked shared", c, cell.slot));
        }
        if (cell.dropped && !cell.dirty) problem(fmt::format("cell {}: dropped but not dirty", c));
    }
    for (const std::uint16_t s : free_) ++free_count[s];
    std::uint32_t used = 0;
    for (std::uint32_t s = 0; s < n_slots; ++s) {
        const std::uint32_t uses = (own_refs[s] > 0) + (shared_refs[s] > 0) + (free_count[s] > 0);
        if (uses != 1)
            problem(fmt::format("slot {}: {} own, {} shared readers, {} times free: {}", s,
                                own_refs[s], shared_refs[s], free_count[s],
                                uses == 0 ? "leaked" : "used twice"));
        if (own_refs[s] > 1) problem(fmt::format("slot {}: own tile of {} cells", s, own_refs[s]));
        if (free_count[s] > 1)
            problem(fmt::format("slot {}: {} times in the free list", s, free_count[s]));
        if (free_count[s] > 0 && slot_use_[s] != SlotUse::free)
            problem(fmt::format("slot {}: free but marked used", s));
        used += free_count[s] == 0 ? 1u : 0u;
        if (shared_refs[s] > 0) {
            const auto it = shared_.find(slot_key_[s]);
            if (it == shared_.end() || it->second.slot != s)
                problem(fmt::format("slot {}: shared, but its key maps elsewhere", s));
            else if (it->second.cells != shared_refs[s])
                problem(fmt::format("slot {}: counted {} readers, {} read it", s, it->second.cells,
                                    shared_refs[s]));
        }
    }
    if (used != allocated_tiles())
        problem(fmt::format("{} slots used, {} allocated", used, allocated_tiles()));
    if (own != own_tiles_) problem(fmt::format("{} own tiles counted, {} held", own_tiles_, own));
    if (uniform != uniform_cells_)
        problem(fmt::format("{} uniform cells counted, {} held", uniform_cells_, uniform));
    std::uint32_t shared_slots = 0;
    for (std::uint32_t s = 0; s < n_slots; ++s) shared_slots += shared_refs[s] > 0 ? 1u : 0u;
    if (shared_slots != shared_.size())
        problem(
            fmt::format("{} uniform values, {} shared slots read", shared_.size(), shared_slots));
    std::vector<std::uint8_t> listed(cells_.size(), 0);
    for (const std::uint32_t c : dirty_) {
        if (listed[c]++) problem(fmt::format("cell {}: twice in the dirty list", c));
        if (!cells_[c].dirty) problem(fmt::format("cell {}: listed dirty, not marked", c));
    }
    for (std::uint32_t c = 0; c < cells_.size(); ++c)
        if (cells_[c].dirty && !listed[c]) problem(fmt::format("cell {}: dirty, not listed", c));
    return problems;
}

std::vector<std::string> WorldGrid::compare_with_rebuild(const FogInstances& instances,
                                                         const ModelTileCache& cache) const {
    std::vector<std::string> problems;
    const auto problem = [&](std::string p) {
        if (problems.size() < 20) problems.push_back(std::move(p));
    };
    std::vector<std::uint32_t> touching, indexed;
    std::vector<std::uint64_t> needed;
    std::unordered_map<UniformKey, std::uint16_t, UniformKeyHash> slot_of_key;
    for (std::uint32_t c = 0; c < cells_.size(); ++c) {
        const glm::ivec3 cell(cell_at(c));
        touching.clear();
        for (std::uint32_t s = 0; s < instances.slot_count(); ++s)
            if (instances.live(s) && instances.placement(s).cells.contains(cell))
                touching.push_back(s);
        indexed.assign(cells_[c].instances.begin(), cells_[c].instances.end());
        std::sort(indexed.begin(), indexed.end());
        if (indexed != touching)
            problem(fmt::format("cell {}: the spatial index lists {} instances, {} touch it", c,
                                indexed.size(), touching.size()));
        if (cells_[c].dirty) {
            problem(fmt::format("cell {}: still dirty", c));
            continue;
        }
        const CellClass want =
            classify_cell(settings_, cell_at(c), touching, instances, cache, needed);
        const Holds h = cells_[c].holds;
        const char* names[] = {"empty", "uniform", "composited"};
        const char* held[] = {"nothing", "its own tile", "a shared tile"};
        const bool ok = (want.content == CellContent::empty && h == Holds::nothing) ||
                        (want.content == CellContent::uniform && h == Holds::shared &&
                         slot_key_[cells_[c].slot] == want.key) ||
                        (want.content == CellContent::composited && h == Holds::own);
        if (!ok)
            problem(fmt::format("cell {}: the rebuild makes it {}, the grid holds {}", c,
                                names[int(want.content)], held[int(h)]));
        if (want.content == CellContent::uniform && h == Holds::shared) {
            const auto [it, fresh] = slot_of_key.emplace(want.key, cells_[c].slot);
            if (!fresh && it->second != cells_[c].slot)
                problem(fmt::format("cell {}: one uniform value in slots {} and {}", c, it->second,
                                    cells_[c].slot));
        }
    }
    if (slot_of_key.size() != shared_.size())
        problem(fmt::format("the rebuild has {} uniform values, the grid {}", slot_of_key.size(),
                            shared_.size()));
    return problems;
}

}  // namespace brume::world
