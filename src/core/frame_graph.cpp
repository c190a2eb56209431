#include "core/frame_graph.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "brume/error.h"

namespace brume::core {

void PassBuilder::read(GraphImage image) {
    uses_.push_back({image.id, true, false, false});
}
void PassBuilder::write(GraphImage image) {
    uses_.push_back({image.id, false, true, false});
}
void PassBuilder::read_write(GraphImage image) {
    uses_.push_back({image.id, true, true, false});
}
void PassBuilder::read_history(GraphImage image) {
    uses_.push_back({image.id, true, false, true});
}

gpu::Image& PassResources::image(GraphImage image) {
    return graph_.image(image);
}
gpu::Image& PassResources::history(GraphImage image) {
    return graph_.history(image);
}
bool PassResources::history_valid(GraphImage image) const {
    return graph_.history_valid(image);
}

FrameGraph::FrameGraph(gpu::Context& context, FrameRing& ring, std::uint32_t width,
                       std::uint32_t height)
    : context_(context), ring_(ring), width_(width), height_(height) {}

GraphImage FrameGraph::import_image(const std::string& name) {
    Entry e;
    e.name = name;
    e.lifetime = Lifetime::imported;
    images_.push_back(std::move(e));
    compiled_ = false;
    return {std::uint32_t(images_.size() - 1)};
}

GraphImage FrameGraph::create_image(const GraphImageDesc& desc, Lifetime lifetime) {
    if (lifetime == Lifetime::imported)
        throw Error(fmt::format("frame graph: '{}': import it instead", desc.name));
    if (desc.extent.x == 0 && !(desc.scale > 0.0f && desc.scale <= 4.0f))
        throw Error(fmt::format("frame graph: '{}': resolution scale {} outside (0, 4]", desc.name,
                                desc.scale));
    Entry e;
    e.name = desc.name;
    e.desc = desc;
    e.lifetime = lifetime;
    images_.push_back(std::move(e));
    compiled_ = false;
    return {std::uint32_t(images_.size() - 1)};
}

void FrameGraph::add_pass(const std::string& name, const std::function<void(PassBuilder&)>& setup,
                          Record record) {
    PassBuilder b;
    setup(b);
    for (const PassBuilder::Use& u : b.uses_)
        if (u.image >= images_.size())
            throw Error(
                fmt::format("frame graph: pass '{}' uses an image the graph does not hold", name));
    passes_.push_back({name, std::move(b.uses_), std::move(record), false});
    compiled_ = false;
}

void FrameGraph::clear() {
    for (Entry& e : images_)
        for (gpu::Image& img : e.images) ring_.retire(std::move(img));
    images_.clear();
    passes_.clear();
    compiled_ = false;
}

glm::uvec3 FrameGraph::extent_of(const GraphImageDesc& d) const {
    if (d.extent.x != 0) return glm::max(d.extent, glm::uvec3(1));
    return {std::max(1u, std::uint32_t(std::ceil(float(width_) * d.scale))),
            std::max(1u, std::uint32_t(std::ceil(float(height_) * d.scale))), 1u};
}

void FrameGraph::allocate(Entry& e) {
    if (e.lifetime == Lifetime::imported) return;
    const glm::uvec3 size = extent_of(e.desc);
    const int count = e.lifetime == Lifetime::history ? 2 : 1;
    bool fresh = false;
    for (int i = 0; i < count; ++i) {
        if (e.images[i]) continue;
        fresh = true;
        gpu::ImageDesc d;
        d.name = count == 2 ? fmt::format("{} {}", e.name, "AB"[i]) : e.name;
        d.format = e.desc.format;
        d.kind = e.desc.kind;
        d.width = size.x;
        d.height = size.y;
        d.depth = size.z;
        d.layers = e.desc.layers;
        d.mips = e.desc.mips;
        e.images[i] = gpu::Image::create(context_, d);
    }
    if (fresh) e.history_valid = e.written_last = false;  // a new pair holds no history
}

FrameGraph::Entry& FrameGraph::entry(GraphImage image, const char* what) {
    if (image.id >= images_.size())
        throw Error(fmt::format("frame graph: {}: no such image", what));
    return images_[image.id];
}
const FrameGraph::Entry& FrameGraph::entry(GraphImage image, const char* what) const {
    if (image.id >= images_.size())
        throw Error(fmt::format("frame graph: {}: no such image", what));
    return images_[image.id];
}

void FrameGraph::compile() {
    // Every read of this frame's image needs an earlier writer, unless the engine gives it.
    std::vector<bool> written(images_.size(), false);
    for (const Pass& p : passes_) {
        for (const PassBuilder::Use& u : p.uses) {
            const Entry& e = images_[u.image];
            if (u.history) {
                if (e.lifetime != Lifetime::history)
                    throw Error(fmt::format(
                        "frame graph: pass '{}' reads last frame's '{}', which has no history",
                        p.name, e.name));
                continue;
            }
            if (u.reads && !written[u.image] && e.lifetime != Lifetime::imported)
                throw Error(
                    fmt::format("frame graph: pass '{}' reads '{}', which no earlier pass writes",
                                p.name, e.name));
        }
        for (const PassBuilder::Use& u : p.uses)
            if (u.writes) written[u.image] = true;
    }
    // Culling, from the last pass back: a pass is recorded when it writes what the engine,
    // a reader outside the graph, next frame or a recorded later pass reads.
    std::vector<bool> needed(images_.size(), false);
    for (std::size_t i = 0; i < images_.size(); ++i)
        needed[i] = images_[i].lifetime != Lifetime::transient;
    for (std::size_t k = passes_.size(); k-- > 0;) {
        Pass& p = passes_[k];
        const bool writes = std::any_of(p.uses.begin(), p.uses.end(),
                                        [](const PassBuilder::Use& u) { return u.writes; });
        p.culled =
            writes && std::none_of(p.uses.begin(), p.uses.end(), [&](const PassBuilder::Use& u) {
                return u.writes && needed[u.image];
            });
        if (p.culled) continue;
        for (const PassBuilder::Use& u : p.uses)
            if (u.reads && !u.history) needed[u.image] = true;
    }
    for (Entry& e : images_) allocate(e);
    compiled_ = true;
}

void FrameGraph::bind_import(GraphImage image, gpu::Image& bound) {
    Entry& e = entry(image, "bind_import");
    if (e.lifetime != Lifetime::imported)
        throw Error(
            fmt::format("frame graph: '{}' is the graph's own image, not an import", e.name));
    e.bound = &bound;
}

void FrameGraph::begin_frame() {
    if (!compiled_) compile();
    for (Entry& e : images_) {
        if (e.lifetime != Lifetime::history) continue;
        if (e.written_last) e.current ^= 1u;
        e.history_valid = e.written_last;
        e.written_last = false;
    }
}

void FrameGraph::execute(gpu::Recorder& rec) {
    if (!compiled_) throw Error("frame graph: execute before begin_frame");
    for (const Pass& p : passes_) {
        if (p.culled) continue;
        for (const PassBuilder::Use& u : p.uses)
            if (images_[u.image].lifetime == Lifetime::imported && !images_[u.image].bound)
                throw Error(
                    fmt::format("frame graph: pass '{}' needs '{}', which is not bound this frame",
                                p.name, images_[u.image].name));
    }
    PassResources resources(*this);
    for (Pass& p : passes_)
        if (!p.culled) p.record(rec, resources);
    for (Entry& e : images_) {
        if (e.lifetime == Lifetime::history) e.written_last = true;
        e.bound = nullptr;
    }
}

void FrameGraph::resize(std::uint32_t width, std::uint32_t height) {
    if (width == width_ && height == height_) return;
    width_ = width;
    height_ = height;
    for (Entry& e : images_)
        if (e.lifetime != Lifetime::imported && e.desc.extent.x == 0)
            for (gpu::Image& img : e.images) ring_.retire(std::move(img));
    compiled_ = false;
}

void FrameGraph::invalidate_history() {
    for (Entry& e : images_) e.history_valid = e.written_last = false;
}

gpu::Image& FrameGraph::image(GraphImage image) {
    Entry& e = entry(image, "image");
    if (e.lifetime == Lifetime::imported) {
        if (!e.bound) throw Error(fmt::format("frame graph: '{}' is not bound this frame", e.name));
        return *e.bound;
    }
    if (!e.images[e.current])
        throw Error(fmt::format("frame graph: '{}' is not allocated (compile first)", e.name));
    return e.images[e.current];
}

gpu::Image& FrameGraph::history(GraphImage image) {
    Entry& e = entry(image, "history");
    if (e.lifetime != Lifetime::history)
        throw Error(fmt::format("frame graph: '{}' has no history", e.name));
    if (!e.images[1u - e.current])
        throw Error(fmt::format("frame graph: '{}' is not allocated (compile first)", e.name));
    return e.images[1u - e.current];
}

bool FrameGraph::history_valid(GraphImage image) const {
    const Entry& e = entry(image, "history_valid");
    return e.lifetime == Lifetime::history && e.history_valid;
}

std::vector<std::string> FrameGraph::pass_order() const {
    std::vector<std::string> order;
    for (const Pass& p : passes_)
        if (!p.culled) order.push_back(p.name);
    return order;
}

std::string FrameGraph::describe() const {
    std::string out;
    for (const Pass& p : passes_) {
        if (p.culled) continue;
        std::string reads, writes;
        for (const PassBuilder::Use& u : p.uses) {
            const std::string& n = images_[u.image].name;
            if (u.reads)
                reads += (reads.empty() ? "" : ", ") + (u.history ? "last frame's " + n : n);
            if (u.writes) writes += (writes.empty() ? "" : ", ") + n;
        }
        out += fmt::format("{}: reads {}; writes {}\n", p.name, reads.empty() ? "-" : reads,
                           writes.empty() ? "-" : writes);
    }
    return out;
}

}  // namespace brume::core
