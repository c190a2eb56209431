// The barrier distance field (talk: "Voxel Fog - Barrier"): around the camera a box of N^3
// voxels (the talk's 128^3 at 1 m, 64 m each way), holding per voxel the signed distance to
// the dangerous fog's interface (R) and to the deadly fog's (G) as R16G16_SNORM over +-range
// (half the box's edge), negative inside. Generated on the GPU every frame from a
// classification source (per texel the dangerous and deadly fog densities) and the scene's
// geometry voxelised (occupancy), by a hierarchical distance transform [Cuntz07] followed by
// one jump-flood pass; gameplay reads it back at lists of points (barrier_query.h).
//
// Passes, declared into the frame graph in order (docs/pipeline.md, "The barrier field"):
//   barrier classify    (barrier_world.cpp)            the world volume's fog as the
//                                                      classification (world source only)
//   barrier seed        (barrier_seed_pass.cpp)        classes of the box's voxels
//   barrier reduce      (barrier_reduce_pass.cpp)      the site pyramid
//   barrier propagate   (barrier_propagate_pass.cpp)   exact at the top, refined down
//   barrier jump flood  (barrier_jump_flood_pass.cpp)  one step-1 pass and the SNORM field
//   barrier query       (barrier_query_pass.cpp)       gameplay's points
//
// Re-centring: the box snaps to whole voxels around the camera (so the field does not swim
// under sub-voxel motion) and is regenerated whole when anything it depends on changed: the
// box (the camera crossed a voxel), a source's image or mapping, or a source's content (the
// caller says so). Otherwise the passes record nothing and last frame's field stands, which
// is then exactly what they would write again; the query pass runs every frame. Scrolling it
// toroidally and updating only the new slab would not be right for a distance field: a fog entering
// at the new edge changes distances up to the range (64 m) into the old box, so the whole box would
// need propagating again anyway, and the transform is the cost, not the seed.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "core/frame_graph.h"
#include "core/frame_ring.h"
#include "shared/barrier.h"
#include "world/barrier_query.h"
#include "world/barrier_world.h"

namespace brume::world {

// A camera farther than this from the world's origin is refused: a voxel centre's float
// world position still holds 1/16 m there.
inline constexpr float barrier_max_camera_m = 1.0e6f;

struct BarrierSettings {
    std::uint32_t resolution = 128;  // voxels along an edge: a power of two in [16, 256]
    float voxel_m = 1.0f;            // the talk's 1 m
    // A classification density at or above this counts as inside (trilinear between the
    // source's texel centres, so an interface falls between texels, not on them).
    float inside_density = 0.5f;
    // An occupancy at or above this is solid geometry (0.5: the surface of a binary
    // voxelisation under trilinear filtering).
    float solid_occupancy = 0.5f;
};

// Throws brume::Error naming `where`.field: a resolution that is not a power of two in
// [16, 256], a non-finite or non-positive voxel size, a threshold that is not finite or not
// in (0, inf) (density) or (0, 1] (occupancy).
void check_barrier_settings(const BarrierSettings& settings, const char* where);

// A source volume: a sampled 3D image and where it lies in the world.
struct BarrierVolume {
    gpu::Image* image = nullptr;
    glm::vec3 origin_m{0.0f};  // world position of texel (0, 0, 0)'s corner
    float texel_m = 1.0f;      // texel edge (m)
};

// The classification: R8G8_UNORM, R16G16_UNORM, R16G16_SFLOAT or R32G32_SFLOAT (r: the
// density of harmful fog, DangerClass::dangerous or deadly, g: of DangerClass::deadly; fog of
// DangerClass::none is in neither; the seed tests max(r, g) for dangerous, so a source whose
// r holds dangerous fog alone is read the same at a texel, though its filtered r may dip
// where dangerous fog meets deadly fog). The occupancy: R8_UNORM (1: solid). Throws
// brume::Error naming `where` and the image for a missing image, one that is not 3D, not
// sampled or of another format, and for a mapping that is not finite or a texel <= 0.
void check_barrier_classification(const BarrierVolume& volume, const char* where);
void check_barrier_occupancy(const BarrierVolume& volume, const char* where);

// The box of a frame: voxel (0, 0, 0)'s world voxel index, so that voxel v's centre is
// (origin_voxel + v + 0.5) * voxel_m; the camera lies in voxel N / 2.
struct BarrierBox {
    glm::ivec3 origin_voxel{0};
    std::uint32_t resolution = 0;
    float voxel_m = 1.0f;
    float range_m = 0.0f;  // the SNORM range: N / 2 voxels

    glm::vec3 min_m() const { return glm::vec3(origin_voxel) * voxel_m; }
    glm::vec3 max_m() const { return glm::vec3(origin_voxel + int(resolution)) * voxel_m; }
};

// Throws brume::Error naming `where` for a camera position that is not finite or farther
// than barrier_max_camera_m.
BarrierBox barrier_box_around(const BarrierSettings& settings, glm::vec3 camera_m,
                              const char* where);

// The seed pass's parameters for a box and its sources (occupancy may be null: none).
shd::BarrierSeedParams barrier_seed_params(const BarrierSettings& settings, const BarrierBox& box,
                                           const BarrierVolume& classification,
                                           const BarrierVolume* occupancy);
// The same for a classification of `texels` texels of `texel_m` whose texel 0's corner is at
// `origin_m` (the world source's: the box itself).
shd::BarrierSeedParams barrier_seed_params_for(const BarrierSettings& settings,
                                               const BarrierBox& box, glm::vec3 origin_m,
                                               float texel_m, glm::ivec3 texels,
                                               const BarrierVolume* occupancy);
shd::BarrierQueryParams barrier_query_params(const BarrierBox& box);
// Levels above the field's: the coarsest has BARRIER_COARSEST voxels along an edge.
std::uint32_t barrier_levels(std::uint32_t resolution);
// Bytes of every image the transform uses, the field included.
std::uint64_t barrier_memory_bytes(std::uint32_t resolution);

// Where the seed's fog comes from: a classification volume the caller made (an engine's own
// fog, the tests' patterns) or the world volume's voxel fog, classified by the classify pass.
enum class BarrierFogSource { volume, world };

class BarrierField {
public:
    // `where` names the field in errors ("barrier").
    BarrierField(gpu::Context& context, core::FrameRing& ring, const BarrierSettings& settings,
                 const char* where = "barrier");
    // Its own image goes back through the ring (the graph's images are the graph's).
    ~BarrierField();
    BarrierField(const BarrierField&) = delete;
    BarrierField& operator=(const BarrierField&) = delete;

    // Declares the passes and their images (the sources are imported images the field binds
    // in prepare()); `source` says which prepare() the frames call.
    void declare(core::FrameGraph& graph, BarrierFogSource source = BarrierFogSource::volume);
    // Each frame, before the graph executes: the box around the camera and the sources,
    // checked and bound (occupancy null: no geometry). The previous frame's box stays when
    // this throws.
    // `changed`: the sources' content differs from last frame's (a caller that cannot tell
    // leaves it true, and the field is generated every frame).
    void prepare(glm::vec3 camera_m, const BarrierVolume& classification,
                 const BarrierVolume* occupancy, bool changed = true);
    // The same for a field declared with BarrierFogSource::world.
    void prepare(glm::vec3 camera_m, const BarrierWorldSource& world,
                 const BarrierVolume* occupancy, bool changed);
    // Whether the prepared frame generates the field (false: last frame's stands).
    bool generates() const { return generate_; }
    std::uint64_t generated_frames() const { return generated_frames_; }

    // Gameplay's points for this frame's field (see BarrierQueries).
    // `where` names the request in errors (null: the field's own name).
    BarrierTicket request_distances(std::span<const glm::vec3> points, const char* where = nullptr);
    std::optional<std::vector<BarrierDistance>> take_distances(const BarrierTicket& ticket);
    BarrierQueryStatus query_status(const BarrierTicket& ticket);

    core::GraphImage field() const { return field_; }  // persistent R16G16_SNORM, N^3
    // The seed's classes (r8ui, N^3; transient: this frame's until the next executes), for
    // debug slices and the tests.
    core::GraphImage classes() const { return classes_; }
    // The world source's classification (RG16F, N^3, transient), the classify pass's output.
    core::GraphImage classification() const { return classification_; }
    BarrierFogSource source() const { return source_; }
    const BarrierBox& box() const { return box_; }
    const BarrierSettings& settings() const { return settings_; }

private:
    // Whether this frame generates, from its parameters and source images against the last
    // generated frame's.
    void decide(bool changed, std::initializer_list<const void*> images);

    core::FrameRing& ring_;
    BarrierSettings settings_;
    const char* where_;
    std::uint32_t levels_ = 0;
    core::FrameGraph* graph_ = nullptr;
    BarrierFogSource source_ = BarrierFogSource::volume;
    core::GraphImage classification_, occupancy_, classes_, field_;
    core::GraphImage neighbours_;            // level 0's neighbour masks (rg32ui, N^3)
    std::vector<core::GraphImage> sites_;    // [k - 1]: level k's sites, k = 1 .. levels
    std::vector<core::GraphImage> nearest_;  // [k]: level k's nearest sites, k = 0 .. levels
    gpu::Image no_geometry_;                 // 1^3 R8 of 0, bound when there is no occupancy
    BarrierBox box_;
    bool prepared_ = false;
    bool generate_ = true;    // this frame's passes write the field
    bool no_fog_ = false;     // ... and it is the constant of no harmful fog (a clear)
    bool generated_ = false;  // the field holds a generated frame (since declare)
    std::uint64_t generated_frames_ = 0;
    std::vector<std::byte> inputs_;       // what the field was last generated from (decide())
    std::vector<std::byte> next_inputs_;  // this frame's, compared with inputs_
    shd::BarrierSeedParams seed_{};
    shd::BarrierClassifyParams classify_{};
    BarrierWorldSource world_{};
    BarrierQueries queries_;
};

}  // namespace brume::world
