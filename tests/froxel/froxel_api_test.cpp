// The fog volumes a host hands the library each frame: refused with the volume's index and
// the field when invalid, the previous list kept; and the limit on their number.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "brume/error.h"
#include "brume/host_scene.h"
#include "context/volumetrics_state.h"
#include "demo/host_state.h"
#include "scene/scene_file.h"
#include "support/gpu_fixture.h"
#include "support/test_files.h"

namespace brume {
namespace {

MediumVolume good_box() {
    MediumVolume v;
    v.center = {0.0f, 1.0f, -5.0f};
    v.half_extents = {1.0f, 1.0f, 1.0f};
    v.sigma_s = glm::vec3(0.1f);
    return v;
}

class FroxelApi : public test::GpuTest {};

TEST_F(FroxelApi, InvalidFogVolumesAreRefusedByIndexAndField) {
    Scene s;
    s.source = "<api>";
    s.geometry.terrain.enabled = false;
    s.media.height_fog.enabled = true;
    s.media.height_fog.density_per_m = 0.01f;
    s.output = {32, 18, 1};
    HostScene host(ctx(), s, 32, 18);
    const std::vector<MediumVolume> ok = {good_box(), good_box()};
    host.set_fog_volumes(ok);
    ASSERT_EQ(host.state().fog_volumes.size(), 2u);

    struct Bad {
        const char* field;
        void (*spoil)(MediumVolume&);
    };
    const Bad cases[] = {
        {"half_extents", [](MediumVolume& v) { v.half_extents.y = 0.0f; }},
        {"half_extents", [](MediumVolume& v) { v.half_extents.x = -2.0f; }},
        {"center", [](MediumVolume& v) { v.center.z = NAN; }},
        {"rotation", [](MediumVolume& v) { v.rotation_y_deg = INFINITY; }},
        {"rotation", [](MediumVolume& v) { v.rotation_x_deg = NAN; }},
        {"density", [](MediumVolume& v) { v.density = -1.0f; }},
        {"falloff", [](MediumVolume& v) { v.falloff_m = NAN; }},
        {"radius",
         [](MediumVolume& v) {
             v.shape = VolumeShape::sphere;
             v.radius_m = 0.0f;
         }},
        {"scattering", [](MediumVolume& v) { v.sigma_s.x = -0.1f; }},
        {"absorption", [](MediumVolume& v) { v.sigma_a.y = NAN; }},
        {"emission", [](MediumVolume& v) { v.emission.z = INFINITY; }},
        {"phase", [](MediumVolume& v) { v.phase.g0 = 1.0f; }},
    };
    for (const Bad& b : cases) {
        std::vector<MediumVolume> list = {good_box(), good_box(), good_box()};
        b.spoil(list[2]);
        const std::string message = test::error_message_of([&] { host.set_fog_volumes(list); });
        EXPECT_NE(message.find("fog volume 2"), std::string::npos) << message;
        EXPECT_NE(message.find(b.field), std::string::npos) << b.field << ": " << message;
        EXPECT_EQ(host.state().fog_volumes.size(), 2u) << "the previous list must stay";
    }
    std::vector<MediumVolume> too_many(froxel::k_max_fog_volumes + 1, good_box());
    const std::string message = test::error_message_of([&] { host.set_fog_volumes(too_many); });
    EXPECT_NE(message.find("at most 4096"), std::string::npos) << message;
    // A scene without fog, volumes or an atmosphere has no froxel volume to take them.
    Scene plain;
    plain.source = "<plain>";
    plain.geometry.terrain.enabled = false;
    HostScene no_fog(ctx(), plain, 32, 18);
    EXPECT_NE(test::error_message_of([&] { no_fog.set_fog_volumes(ok); }).find("no froxel volume"),
              std::string::npos);
}

// A fog volume handed to the host is held to the scene file's rules: what a file refuses,
// set_fog_volumes refuses too, naming the same key.
TEST_F(FroxelApi, FogVolumesAreRefusedAsTheSceneFileRefusesThem) {
    Scene s;
    s.source = "<api>";
    s.geometry.terrain.enabled = false;
    s.media.height_fog.enabled = true;
    s.media.height_fog.density_per_m = 0.01f;
    s.output = {32, 18, 1};
    HostScene host(ctx(), s, 32, 18);
    const std::string box =
        R"({"brume_scene": 1, "media": {"volumes": [{"shape": "box", "center": [0, 1, -5],
        "half_extents": [1, 1, 1], "scattering": [0.1, 0.1, 0.1], )";
    struct Case {
        const char* file;  // the rest of the volume's keys
        const char* file_says;
        void (*spoil)(MediumVolume&);
        const char* api_says;
    };
    const Case cases[] = {
        {R"("density": 1500})",
         "/media/volumes/0/density: must be a finite number <= 1000 (got 1500)",
         [](MediumVolume& v) { v.density = 1500.0f; },
         "fog volume 0: density: 1500 is outside [0, 1000]"},
        {R"("emission": [10, 10, 10]})",
         "/media/volumes/0/emission/0: must be 0 where absorption is 0",
         [](MediumVolume& v) { v.emission = glm::vec3(10.0f); },
         "fog volume 0: emission[0]: must be 0 where absorption is 0"},
    };
    for (const Case& c : cases) {
        const std::string file = test::error_message_of(
            [&] { (void)scene::parse_scene(box + c.file + "]}}", "scene.json", ""); });
        EXPECT_NE(file.find(c.file_says), std::string::npos) << file;
        std::vector<MediumVolume> list = {good_box()};
        c.spoil(list[0]);
        const std::string api = test::error_message_of([&] { host.set_fog_volumes(list); });
        EXPECT_NE(api.find(c.api_says), std::string::npos) << api;
    }
}

}  // namespace
}  // namespace brume

namespace brume {
namespace {

// The culling may only skip what cannot matter: for sample points across the whole grid
// (the corners of every froxel, just inside), each volume that contains a point must be listed
// in the point's bin and its slice range. 300 volumes of all sizes, some around the camera.
TEST_F(FroxelApi, CullingNeverDropsAVolumeThatTouchesAFroxel) {
    Scene s;
    s.source = "<culling>";
    s.geometry.terrain.enabled = false;
    s.camera.position = {0.0f, 2.0f, 0.0f};
    s.camera.target = {3.0f, 1.0f, -10.0f};
    s.camera.fov_y_deg = 70.0f;
    s.output = {320, 180, 1};
    std::uint32_t seed = 7u;
    auto next = [&] {
        seed = seed * 1664525u + 1013904223u;
        return float(seed >> 8) / 16777216.0f;
    };
    for (int i = 0; i < 300; ++i) {
        MediumVolume v;
        v.shape = i % 3 ? VolumeShape::box : VolumeShape::sphere;
        v.center = {-40.0f + 80.0f * next(), -5.0f + 15.0f * next(), 10.0f - 70.0f * next()};
        v.half_extents = {0.2f + 4.0f * next(), 0.2f + 4.0f * next(), 0.2f + 4.0f * next()};
        v.rotation_y_deg = 360.0f * next();
        v.rotation_x_deg = 90.0f * next();
        v.rotation_z_deg = 90.0f * next();
        v.radius_m = 0.2f + 5.0f * next();
        v.sigma_s = glm::vec3(0.1f);
        s.media.volumes.push_back(v);
    }
    HostScene host(ctx(), s, s.output.width, s.output.height);
    test::submit_and_wait([&](VkCommandBuffer cmd) { host.record_frame(cmd, 0, nullptr); });
    froxel::FroxelVolume& fv = *host.state().volumetrics->state().froxels;
    shd::FroxelConstants k = fv.constants();
    std::vector<shd::GpuFogVolume> volumes;
    for (const auto& v : s.media.volumes) volumes.push_back(froxel::make_gpu_fog_volume(v));
    const froxel::FogVolumeBins bins =
        froxel::bin_fog_volumes(volumes, k, host.state().camera.view_proj);
    std::size_t hits = 0, listed_total = bins.entries.size();
    for (std::uint32_t z = 0; z < k.grid.z; ++z)
        for (std::uint32_t y = 0; y < k.grid.y; ++y)
            for (std::uint32_t x = 0; x < k.grid.x; ++x)
                for (int sample = 0; sample < 8; ++sample) {
                    const glm::vec3 f =
                        glm::vec3(x, y, z) +
                        (glm::vec3(sample & 1, (sample >> 1) & 1, sample >> 2) * 0.98f + 0.01f);
                    const glm::vec3 p = shd::froxel_world_position(k, f);
                    const std::uint32_t bin =
                        std::min(x / bins.bin_size, bins.bins_x - 1) +
                        std::min(y / bins.bin_size, bins.bins_y - 1) * bins.bins_x;
                    for (std::uint32_t i = 0; i < volumes.size(); ++i) {
                        const shd::GpuFogVolume& v = volumes[i];
                        const glm::vec3 d = p - glm::vec3(v.center_shape);
                        bool inside;
                        if (v.center_shape.w > 0.5f) {
                            inside = glm::dot(d, d) <= v.extent.w * v.extent.w;
                        } else {
                            const glm::quat q(v.orientation.w, v.orientation.x, v.orientation.y,
                                              v.orientation.z);
                            const glm::vec3 local = glm::conjugate(q) * d;
                            inside =
                                glm::all(glm::lessThanEqual(glm::abs(local), glm::vec3(v.extent)));
                        }
                        if (!inside) continue;
                        ++hits;
                        ASSERT_TRUE(float(z) >= v.rotation.z && float(z) <= v.rotation.w)
                            << "volume " << i << " outside its slice range at froxel " << x << " "
                            << y << " " << z;
                        const glm::uvec2 b = bins.bins[bin];
                        bool listed = false;
                        for (std::uint32_t e = 0; e < b.y; ++e)
                            listed = listed || bins.entries[b.x + e] == i;
                        ASSERT_TRUE(listed) << "volume " << i << " not in the bin of froxel " << x
                                            << " " << y << " " << z;
                    }
                }
    std::printf(
        "culling: %zu point-volume hits checked; %zu list entries for %zu volumes over %u bins\n",
        hits, listed_total, volumes.size(), bins.bins_x * bins.bins_y);
    EXPECT_GT(hits, 1000u);
    // It must cull: far fewer entries than every volume in every bin (measured 18%).
    EXPECT_LT(listed_total, volumes.size() * bins.bins.size() / 3);
}

}  // namespace
}  // namespace brume
