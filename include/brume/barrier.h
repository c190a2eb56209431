// The barrier distance field as gameplay sees it (talk: "Voxel Fog - Barrier"): around the
// camera, a box of N^3 voxels (the talk's 128^3 at 1 m) holding the signed distance to the
// interface of dangerous fog and to that of deadly fog, negative inside. It is generated on
// the GPU each frame from the world volume's voxel fog (the danger class of each fog
// instance's material, brume/fog_world.h) and the engine's geometry, voxelised; gameplay
// asks for the distances at a list of points and reads the answer frames later, without a
// stall (VolumetricsContext::request_barrier_distances).
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

namespace brume {

namespace gpu {
class Image;
}

// The field's box and classification (VolumetricsDesc::barrier). Checked when the context
// is made: brume::Error naming "desc.barrier" and the field.
struct BarrierDesc {
    bool enabled = true;             // generated every frame while a fog world exists
    std::uint32_t resolution = 128;  // voxels along an edge: a power of two in [16, 256]
    float voxel_m = 1.0f;            // the talk's 1 m: the box reaches resolution / 2 voxels
    // A voxel is inside a class of fog where the world volume's density of fog of that class
    // (trilinear, as the one sampling function returns it) reaches this.
    float inside_density = 0.5f;
    // A voxel of the engine's occupancy at or above this is solid geometry, which holds no fog
    // (0.5: the surface of a binary voxelisation under trilinear filtering).
    float solid_occupancy = 0.5f;
};

// The engine's geometry around the camera, voxelised (VolumetricsFrame::barrier_geometry): an
// R8_UNORM 3D image, sampled, 1 where solid. Without it only the fog is classified (the
// ground is not an interface, and there is no ground fog in the shroud).
struct BarrierGeometry {
    gpu::Image* occupancy = nullptr;
    glm::vec3 origin_m{0.0f};  // world position of texel (0, 0, 0)'s corner
    float texel_m = 1.0f;      // texel edge (m)
    // Changed by the engine whenever it rewrites the occupancy's texels: the field is
    // generated again only when the box moved (the camera crossed a voxel), the world
    // volume, the image, its mapping or this revision changed.
    std::uint64_t revision = 0;
};

// Points per frame, all requests together: gameplay asks about a few dozen (players, NPCs,
// projectiles); a frame's worth of thousands is a bug.
inline constexpr std::uint32_t barrier_max_query_points = 4096;
// Frames an answer is kept after it arrived; an answer not taken by then is dropped, so
// forgotten tickets cannot grow memory.
inline constexpr std::uint32_t barrier_answer_keep_frames = 8;

enum class BarrierReach : std::uint32_t {
    within,  // the point lies in the box: the distances are measured
    beyond,  // outside the box (farther than the range from the camera along an axis): the
             // field knows nothing there and the distances are 0, not a measurement
};

struct BarrierDistance {
    float dangerous_m = 0.0f;  // signed: negative inside dangerous (or deadly) fog
    float deadly_m = 0.0f;     // signed: negative inside deadly fog
    BarrierReach reach = BarrierReach::beyond;
};

// A request's receipt: the query pass that answers it (the next one recorded: one a frame,
// numbered from 0) and its points in that pass's batch.
struct BarrierTicket {
    std::uint64_t batch = UINT64_MAX;
    std::uint32_t first = 0;
    std::uint32_t count = 0;
};

enum class BarrierQueryStatus {
    pending,  // its frame has not completed yet
    ready,    // take returns the answer
    gone,     // taken, dropped after barrier_answer_keep_frames, or never issued
};

}  // namespace brume
