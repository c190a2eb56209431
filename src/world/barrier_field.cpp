#include "world/barrier_field.h"

#include <bit>
#include <cmath>

#include <fmt/format.h>

#include "brume/error.h"
#include "world/barrier_passes.h"

namespace brume::world {

namespace {

bool finite3(glm::vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

const char* classification_format_name(VkFormat f) {
    switch (f) {
        case VK_FORMAT_R8G8_UNORM:
            return "R8G8_UNORM";
        case VK_FORMAT_R16G16_UNORM:
            return "R16G16_UNORM";
        case VK_FORMAT_R16G16_SFLOAT:
            return "R16G16_SFLOAT";
        case VK_FORMAT_R32G32_SFLOAT:
            return "R32G32_SFLOAT";
        default:
            return nullptr;
    }
}

// What both sources share: an image, 3D, sampled, placed in finite space with texels > 0.
void check_volume(const BarrierVolume& v, const char* where, const char* field) {
    if (!v.image || !*v.image) throw Error(fmt::format("{}.{}: no image", where, field));
    const gpu::ImageDesc& d = v.image->desc();
    if (d.kind != gpu::ImageKind::image3d)
        throw Error(fmt::format("{}.{}: image '{}' is not a 3D image", where, field, d.name));
    if (!(d.usage & VK_IMAGE_USAGE_SAMPLED_BIT))
        throw Error(fmt::format("{}.{}: image '{}' is not sampled (VK_IMAGE_USAGE_SAMPLED_BIT)",
                                where, field, d.name));
    if (!(v.texel_m > 0.0f) || !std::isfinite(v.texel_m))
        throw Error(
            fmt::format("{}.{}.texel_m: {}: must be finite and > 0", where, field, v.texel_m));
    if (!finite3(v.origin_m) ||
        !finite3(v.origin_m + glm::vec3(d.width, d.height, d.depth) * v.texel_m))
        throw Error(fmt::format("{}.{}.origin_m: ({}, {}, {}): the volume must lie in finite space",
                                where, field, v.origin_m.x, v.origin_m.y, v.origin_m.z));
}

}  // namespace

void check_barrier_settings(const BarrierSettings& s, const char* where) {
    if (s.resolution < shd::BARRIER_MIN_RESOLUTION || s.resolution > shd::BARRIER_MAX_RESOLUTION ||
        !std::has_single_bit(s.resolution))
        throw Error(fmt::format("{}.resolution: {}: must be a power of two from {} to {}", where,
                                s.resolution, shd::BARRIER_MIN_RESOLUTION,
                                shd::BARRIER_MAX_RESOLUTION));
    if (!(s.voxel_m > 0.0f) || !std::isfinite(s.voxel_m))
        throw Error(fmt::format("{}.voxel_m: {}: must be finite and > 0", where, s.voxel_m));
    if (!(s.inside_density > 0.0f) || !std::isfinite(s.inside_density))
        throw Error(fmt::format(
            "{}.inside_density: {}: must be finite and > 0 (at 0 every voxel would be fog)", where,
            s.inside_density));
    if (!(s.solid_occupancy > 0.0f && s.solid_occupancy <= 1.0f))
        throw Error(
            fmt::format("{}.solid_occupancy: {}: must be in (0, 1]", where, s.solid_occupancy));
}

void check_barrier_classification(const BarrierVolume& v, const char* where) {
    check_volume(v, where, "classification");
    const VkFormat f = v.image->desc().format;
    if (!classification_format_name(f))
        throw Error(fmt::format(
            "{}.classification: image '{}' has VkFormat {}: must be R8G8_UNORM, R16G16_UNORM, "
            "R16G16_SFLOAT or R32G32_SFLOAT (r: dangerous density, g: deadly density)",
            where, v.image->desc().name, static_cast<int>(f)));
}

void check_barrier_occupancy(const BarrierVolume& v, const char* where) {
    check_volume(v, where, "occupancy");
    const VkFormat f = v.image->desc().format;
    if (f != VK_FORMAT_R8_UNORM)
        throw Error(
            fmt::format("{}.occupancy: image '{}' has VkFormat {}: must be R8_UNORM "
                        "(1: solid geometry)",
                        where, v.image->desc().name, static_cast<int>(f)));
}

BarrierBox barrier_box_around(const BarrierSettings& s, glm::vec3 camera_m, const char* where) {
    if (!finite3(camera_m))
        throw Error(fmt::format("{}.camera_position: ({}, {}, {}) is not a finite position", where,
                                camera_m.x, camera_m.y, camera_m.z));
    for (int a = 0; a < 3; ++a)
        if (std::abs(camera_m[a]) > barrier_max_camera_m)
            throw Error(
                fmt::format("{}.camera_position: ({}, {}, {}): farther than {} m from the origin",
                            where, camera_m.x, camera_m.y, camera_m.z, barrier_max_camera_m));
    BarrierBox b;
    b.resolution = s.resolution;
    b.voxel_m = s.voxel_m;
    b.range_m = float(s.resolution / 2) * s.voxel_m;
    // Whole voxels: the box moves only when the camera crosses a voxel, so the voxels' world
    // positions, and the field at a fixed world point, do not change under sub-voxel motion.
    b.origin_voxel = glm::ivec3(glm::floor(camera_m / s.voxel_m)) - int(s.resolution / 2);
    return b;
}

shd::BarrierSeedParams barrier_seed_params_for(const BarrierSettings& s, const BarrierBox& box,
                                               glm::vec3 classification_origin_m,
                                               float classification_texel_m,
                                               glm::ivec3 classification_texels,
                                               const BarrierVolume* occupancy) {
    shd::BarrierSeedParams p{};
    p.box_origin = glm::ivec4(box.origin_voxel, int(box.resolution));
    p.classification_map = glm::vec4(classification_origin_m, 1.0f / classification_texel_m);
    p.classification_extent = glm::ivec4(classification_texels, 0);
    if (occupancy) {
        const gpu::ImageDesc& o = occupancy->image->desc();
        p.occupancy_map = glm::vec4(occupancy->origin_m, 1.0f / occupancy->texel_m);
        p.occupancy_extent = glm::ivec4(int(o.width), int(o.height), int(o.depth), 1);
    } else {
        p.occupancy_map = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
        p.occupancy_extent = glm::ivec4(1, 1, 1, 0);
    }
    p.thresholds = glm::vec4(s.inside_density, s.solid_occupancy, s.voxel_m, 0.0f);
    return p;
}

shd::BarrierSeedParams barrier_seed_params(const BarrierSettings& s, const BarrierBox& box,
                                           const BarrierVolume& classification,
                                           const BarrierVolume* occupancy) {
    const gpu::ImageDesc& c = classification.image->desc();
    return barrier_seed_params_for(s, box, classification.origin_m, classification.texel_m,
                                   glm::ivec3(int(c.width), int(c.height), int(c.depth)),
                                   occupancy);
}

shd::BarrierQueryParams barrier_query_params(const BarrierBox& box) {
    shd::BarrierQueryParams p{};
    p.box_origin = glm::ivec4(box.origin_voxel, int(box.resolution));
    p.field = glm::vec4(box.voxel_m, box.range_m, 0.0f, 0.0f);
    return p;
}

std::uint32_t barrier_levels(std::uint32_t resolution) {
    return std::uint32_t(std::countr_zero(resolution / shd::BARRIER_COARSEST));
}

std::uint64_t barrier_memory_bytes(std::uint32_t n) {
    const std::uint64_t voxels = std::uint64_t(n) * n * n;
    // classes, neighbour masks, level-0 nearest, the field
    std::uint64_t bytes = voxels * (1 + 8 + 16 + 4);
    for (std::uint32_t k = 1; k <= barrier_levels(n); ++k) {
        const std::uint64_t e = shd::barrier_level_edge(n, k);
        bytes += 2 * e * e * e * 16;  // sites and nearest
    }
    return bytes;
}

BarrierField::BarrierField(gpu::Context& context, core::FrameRing& ring,
                           const BarrierSettings& settings, const char* where)
    : ring_(ring), settings_(settings), where_(where), queries_(context, ring) {
    check_barrier_settings(settings, where);
    levels_ = barrier_levels(settings.resolution);
    gpu::ImageDesc d;
    d.name = "barrier no geometry";
    d.format = VK_FORMAT_R8_UNORM;
    d.kind = gpu::ImageKind::image3d;
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    no_geometry_ = gpu::Image::create(context, d);
    const std::byte zero{0};
    gpu::upload_image(context, no_geometry_, std::span<const std::byte>(&zero, 1));
}

BarrierField::~BarrierField() {
    if (no_geometry_) ring_.retire(std::move(no_geometry_));
}

void BarrierField::declare(core::FrameGraph& graph, BarrierFogSource source) {
    graph_ = &graph;
    source_ = source;
    prepared_ = false;
    generated_ = false;  // the graph's images are new
    const std::uint32_t n = settings_.resolution;
    auto volume = [&](std::string name, VkFormat format, std::uint32_t edge,
                      core::Lifetime lifetime) {
        core::GraphImageDesc d;
        d.name = std::move(name);
        d.format = format;
        d.kind = gpu::ImageKind::image3d;
        d.extent = glm::uvec3(edge);
        return graph.create_image(d, lifetime);
    };
    classification_ = source == BarrierFogSource::world
                          ? volume("barrier classification", VK_FORMAT_R16G16_SFLOAT, n,
                                   core::Lifetime::transient)
                          : graph.import_image("barrier classification");
    occupancy_ = graph.import_image("barrier occupancy");
    classes_ = volume("barrier classes", VK_FORMAT_R8_UINT, n, core::Lifetime::transient);
    neighbours_ = volume("barrier neighbours", VK_FORMAT_R32G32_UINT, n, core::Lifetime::transient);
    sites_.clear();
    nearest_.clear();
    for (std::uint32_t k = 0; k <= levels_; ++k) {
        if (k > 0)
            sites_.push_back(volume(fmt::format("barrier sites {}", k), VK_FORMAT_R32G32B32A32_UINT,
                                    shd::barrier_level_edge(n, k), core::Lifetime::transient));
        nearest_.push_back(volume(fmt::format("barrier nearest {}", k), VK_FORMAT_R32G32B32A32_UINT,
                                  shd::barrier_level_edge(n, k), core::Lifetime::transient));
    }
    field_ = volume("barrier field", VK_FORMAT_R16G16_SNORM, n, core::Lifetime::persistent);

    // The transform's images of this frame, from the graph's handles.
    struct Images {
        std::vector<gpu::Image*> sites, nearest;
    };
    auto images = [this](core::PassResources& g) {
        Images out;
        for (core::GraphImage s : sites_) out.sites.push_back(&g.image(s));
        for (core::GraphImage s : nearest_) out.nearest.push_back(&g.image(s));
        return out;
    };
    if (source == BarrierFogSource::world)
        // Reads the world volume's images directly: they are written before the graph runs
        // (the tile update), and the recorder orders them from their own state.
        graph.add_pass(
            "barrier classify", [&](core::PassBuilder& b) { b.write(classification_); },
            [this](gpu::Recorder& rec, core::PassResources& g) {
                if (!prepared_)
                    throw Error(
                        fmt::format("{}: prepare() the frame before the graph executes", where_));
                if (generate_ && !no_fog_)
                    record_barrier_classify_pass(rec, classify_, world_, g.image(classification_));
            });
    graph.add_pass(
        "barrier seed",
        [&](core::PassBuilder& b) {
            b.read(classification_);
            b.read(occupancy_);
            b.write(classes_);
        },
        [this](gpu::Recorder& rec, core::PassResources& g) {
            if (!prepared_)
                throw Error(
                    fmt::format("{}: prepare() the frame before the graph executes", where_));
            if (generate_ && !no_fog_)
                record_barrier_seed_pass(rec, seed_, g.image(classification_), g.image(occupancy_),
                                         g.image(classes_));
        });
    graph.add_pass(
        "barrier reduce",
        [&](core::PassBuilder& b) {
            b.read(classes_);
            b.write(neighbours_);
            for (core::GraphImage s : sites_) b.write(s);
        },
        [this, images](gpu::Recorder& rec, core::PassResources& g) {
            if (!generate_ || no_fog_) return;
            Images i = images(g);
            record_barrier_reduce_pass(rec, {g.image(classes_), g.image(neighbours_), i.sites,
                                             i.nearest, settings_.resolution, box_.origin_voxel});
        });
    graph.add_pass(
        "barrier propagate",
        [&](core::PassBuilder& b) {
            b.read(neighbours_);
            for (core::GraphImage s : sites_) b.read(s);
            for (core::GraphImage s : nearest_) b.write(s);
        },
        [this, images](gpu::Recorder& rec, core::PassResources& g) {
            if (!generate_ || no_fog_) return;
            Images i = images(g);
            record_barrier_propagate_pass(
                rec, {g.image(classes_), g.image(neighbours_), i.sites, i.nearest,
                      settings_.resolution, box_.origin_voxel});
        });
    graph.add_pass(
        "barrier jump flood",
        [&](core::PassBuilder& b) {
            b.read(classes_);
            b.read(nearest_[0]);
            b.write(field_);
        },
        [this, images](gpu::Recorder& rec, core::PassResources& g) {
            if (!generate_) return;
            if (no_fog_) {  // outside both classes everywhere, farther than the range
                rec.clear_image(g.image(field_), glm::vec4(1.0f, 1.0f, 0.0f, 0.0f));
                return;
            }
            Images i = images(g);
            record_barrier_jump_flood_pass(rec,
                                           {g.image(classes_), g.image(neighbours_), i.sites,
                                            i.nearest, settings_.resolution, box_.origin_voxel},
                                           settings_.voxel_m / box_.range_m, g.image(field_));
        });
    // Declares no write: it works on the queries' own buffers and always runs.
    graph.add_pass(
        "barrier query", [&](core::PassBuilder& b) { b.read(field_); },
        [this](gpu::Recorder& rec, core::PassResources& g) {
            queries_.record(rec, g.image(field_), barrier_query_params(box_));
        });
}

void BarrierField::decide(bool changed, std::initializer_list<const void*> images) {
    // Built in a kept buffer: no allocation in a frame once it has its size.
    std::vector<std::byte>& inputs = next_inputs_;
    inputs.clear();
    auto add = [&](const void* p, std::size_t bytes) {
        const auto* b = static_cast<const std::byte*>(p);
        inputs.insert(inputs.end(), b, b + bytes);
    };
    add(&seed_, sizeof(seed_));
    if (source_ == BarrierFogSource::world) add(&classify_, sizeof(classify_));
    add(&no_fog_, sizeof(no_fog_));
    for (const void* image : images) add(&image, sizeof(image));
    generate_ = changed || !generated_ || inputs != inputs_;
    if (generate_) {
        inputs_.swap(inputs);
        generated_ = true;
        ++generated_frames_;
    }
}

void BarrierField::prepare(glm::vec3 camera_m, const BarrierVolume& classification,
                           const BarrierVolume* occupancy, bool changed) {
    if (!graph_) throw Error(fmt::format("{}: declare its passes in a frame graph first", where_));
    if (source_ != BarrierFogSource::volume)
        throw Error(fmt::format(
            "{}: declared to classify the world volume: prepare it with the world source", where_));
    const BarrierBox box = barrier_box_around(settings_, camera_m, where_);
    check_barrier_classification(classification, where_);
    if (occupancy) check_barrier_occupancy(*occupancy, where_);
    box_ = box;
    no_fog_ = false;
    seed_ = barrier_seed_params(settings_, box_, classification, occupancy);
    graph_->bind_import(classification_, *classification.image);
    graph_->bind_import(occupancy_, occupancy ? *occupancy->image : no_geometry_);
    decide(changed, {classification.image, occupancy ? occupancy->image : nullptr});
    prepared_ = true;
}

void BarrierField::prepare(glm::vec3 camera_m, const BarrierWorldSource& world,
                           const BarrierVolume* occupancy, bool changed) {
    if (!graph_) throw Error(fmt::format("{}: declare its passes in a frame graph first", where_));
    if (source_ != BarrierFogSource::world)
        throw Error(fmt::format(
            "{}: declared to read a classification volume: prepare it with that volume", where_));
    const BarrierBox box = barrier_box_around(settings_, camera_m, where_);
    check_barrier_world_source(world, where_);
    if (occupancy) check_barrier_occupancy(*occupancy, where_);
    box_ = box;
    world_ = world;
    no_fog_ = !world.any_harmful;
    classify_ =
        barrier_classify_params(world.constants, box.origin_voxel, box.resolution, box.voxel_m);
    // The classification is the box itself, one texel per voxel (texel centres on voxel
    // centres, so the seed's trilinear read returns each texel as it is).
    seed_ = barrier_seed_params_for(settings_, box_, box_.min_m(), box_.voxel_m,
                                    glm::ivec3(int(box_.resolution)), occupancy);
    graph_->bind_import(occupancy_, occupancy ? *occupancy->image : no_geometry_);
    decide(changed, {world.indirection, world.density, world.material,
                     occupancy ? occupancy->image : nullptr});
    prepared_ = true;
}

BarrierTicket BarrierField::request_distances(std::span<const glm::vec3> points,
                                              const char* where) {
    return queries_.request(points, where ? where : where_);
}

std::optional<std::vector<BarrierDistance>> BarrierField::take_distances(
    const BarrierTicket& ticket) {
    return queries_.take(ticket);
}

BarrierQueryStatus BarrierField::query_status(const BarrierTicket& ticket) {
    return queries_.status(ticket);
}

}  // namespace brume::world
