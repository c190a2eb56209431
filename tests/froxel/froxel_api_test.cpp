// The fog volumes a host hands the library each frame: refused with the volume's index and
// the field when invalid, the previous list kept; and the limit on their number.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "brume/error.h"
#include "brume/host_scene.h"
#include "host/host_state.h"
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
    ASSERT_EQ(host.state().froxels->fog_volume_count(), 2u);

    struct Bad {
        const char* field;
        void (*spoil)(MediumVolume&);
    };
    const Bad cases[] = {
        {"half_extents", [](MediumVolume& v) { v.half_extents.y = 0.0f; }},
        {"half_extents", [](MediumVolume& v) { v.half_extents.x = -2.0f; }},
        {"center", [](MediumVolume& v) { v.center.z = NAN; }},
        {"rotation_y", [](MediumVolume& v) { v.rotation_y_deg = INFINITY; }},
        {"radius", [](MediumVolume& v) {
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
        EXPECT_EQ(host.state().froxels->fog_volume_count(), 2u) << "the previous list must stay";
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

}  // namespace
}  // namespace brume
