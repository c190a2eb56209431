// The frame graph over the recorder. Each feature declares its passes once, with the images
// each reads and writes by handle; the graph owns the images it is asked to create
// (transient ones for a frame, persistent ones kept for readers after the frame, history
// pairs that ping-pong between frames), sizes them from the output size and a resolution
// scale, checks the declarations (nothing is read before a pass writes it, unless the
// engine provides it or it is last frame's history), culls passes whose outputs nobody
// uses, and records the passes in order. Barriers stay the recorder's: derived from each
// shader's reflected access when the pass dispatches.
//
// A frame: begin_frame() (history pairs swap: last frame's result becomes the history),
// bind the engine's images (bind_import), execute().
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "brume/gpu_resources.h"
#include "core/frame_ring.h"
#include "gpu/recorder.h"

namespace brume::core {

// A graph image by handle (index into the graph's table).
struct GraphImage {
    std::uint32_t id = UINT32_MAX;
    explicit operator bool() const { return id != UINT32_MAX; }
};

enum class Lifetime {
    imported,    // the engine's, bound each frame
    transient,   // written and read within a frame
    persistent,  // kept after the frame for readers outside the graph (AOVs)
    history,     // a pair: this frame's is written, last frame's read
};

struct GraphImageDesc {
    std::string name;
    VkFormat format = VK_FORMAT_R16G16B16A16_SFLOAT;
    gpu::ImageKind kind = gpu::ImageKind::image2d;
    // The size: `extent` when its x is not 0; otherwise the output size times `scale`
    // (rounded up), e.g. 0.5 for a half-resolution pass.
    glm::uvec3 extent{0};
    float scale = 1.0f;
    std::uint32_t layers = 1;
    std::uint32_t mips = 1;  // a mip chain: passes bind the levels they use (gpu::Subresources)
};

// What a pass declares in its setup.
class PassBuilder {
public:
    void read(GraphImage image);
    void write(GraphImage image);
    void read_write(GraphImage image);
    void read_history(GraphImage image);  // last frame's image of a history pair

private:
    friend class FrameGraph;
    struct Use {
        std::uint32_t image;
        bool reads, writes, history;
    };
    std::vector<Use> uses_;
};

class FrameGraph;

// What a pass reaches while it records.
class PassResources {
public:
    gpu::Image& image(GraphImage image);    // this frame's
    gpu::Image& history(GraphImage image);  // last frame's (a history pair)
    // Whether last frame's image holds last frame's result: false on the first frame after
    // the pair was allocated, resized or invalidated.
    bool history_valid(GraphImage image) const;

private:
    friend class FrameGraph;
    explicit PassResources(FrameGraph& graph) : graph_(graph) {}
    FrameGraph& graph_;
};

class FrameGraph {
public:
    using Record = std::function<void(gpu::Recorder&, PassResources&)>;

    FrameGraph(gpu::Context& context, FrameRing& ring, std::uint32_t width, std::uint32_t height);

    GraphImage import_image(const std::string& name);
    GraphImage create_image(const GraphImageDesc& desc, Lifetime lifetime);
    // Declares a pass: `setup` names what it reads and writes, `record` dispatches it.
    void add_pass(const std::string& name, const std::function<void(PassBuilder&)>& setup,
                  Record record);
    // Forgets every pass and image (their images are retired to the ring).
    void clear();

    // Checks the declarations and allocates what is missing; throws brume::Error naming the
    // pass and the image for a read of an image no earlier pass writes.
    void compile();
    // The engine's image for an imported handle, this frame.
    void bind_import(GraphImage image, gpu::Image& bound);
    // Starts a frame: each history pair written last frame swaps, so that image() is this
    // frame's and history() last frame's; compiles first if the declarations changed.
    void begin_frame();
    // Records the passes that are not culled, in order. A pass that declares no write
    // works on state outside the graph and is always recorded.
    void execute(gpu::Recorder& rec);

    // A new output size: sized images are reallocated (the old ones retired) and histories
    // become invalid.
    void resize(std::uint32_t width, std::uint32_t height);
    void invalidate_history();

    gpu::Image& image(GraphImage image);
    gpu::Image& history(GraphImage image);
    bool history_valid(GraphImage image) const;
    // The recorded passes in order, each with what it reads and writes (docs/pipeline.md).
    std::string describe() const;
    std::vector<std::string> pass_order() const;

private:
    struct Entry {
        std::string name;
        GraphImageDesc desc;
        Lifetime lifetime = Lifetime::transient;
        gpu::Image images[2];         // [current] this frame's; history: [1 - current] last frame's
        gpu::Image* bound = nullptr;  // imported
        std::uint32_t current = 0;
        bool history_valid = false;
        bool written_last = false;  // history: written by the last executed frame
        bool read_outside = false;  // persistent / imported: someone outside the graph reads it
    };
    struct Pass {
        std::string name;
        std::vector<PassBuilder::Use> uses;
        Record record;
        bool culled = false;
    };
    glm::uvec3 extent_of(const GraphImageDesc& desc) const;
    void allocate(Entry& e);
    Entry& entry(GraphImage image, const char* what);
    const Entry& entry(GraphImage image, const char* what) const;

    gpu::Context& context_;
    FrameRing& ring_;
    std::uint32_t width_, height_;
    std::vector<Entry> images_;
    std::vector<Pass> passes_;
    bool compiled_ = false;
};

}  // namespace brume::core
