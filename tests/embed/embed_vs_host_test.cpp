// The engine stand-in (examples/embed: its own raster, forward-Z depth and shadow cascades)
// against the demo host (its ray-cast G-buffer, reverse-Z depth and its own cascades) for
// the same world (examples/embed/world.h): the same camera, sun and media, the ground as a
// heightmap of the engine's mesh and the boxes as SDF boxes. What Brume adds, the fog
// layer (in-scatter and transmittance), must agree wherever both see the same surface.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <vector>

#include <glm/ext/matrix_clip_space.hpp>
#include <gtest/gtest.h>

#include "../../examples/embed/world.h"
#include "brume/host_scene.h"
#include "io/image.h"
#include "io/gpu_readback.h"
#include "scene/terrain.h"
#include "support/gpu_fixture.h"
#include "support/test_files.h"

namespace brume {
namespace {

struct Pixel {
    float view_depth_m = 0.0f;  // 0: no surface (sky)
    glm::vec3 in_scatter{0.0f}, transmittance{1.0f};
};

// The engine's frame, from `brume_embed_example --dump` (world.h gives the layout).
std::vector<Pixel> run_engine(const std::string& path, bool sunless) {
    const std::string command = std::string(BRUME_EMBED) + " --dump " + path +
                                (sunless ? " --sunless" : "") + " > " + path + ".log 2>&1";
    if (std::system(command.c_str()) != 0) {
        std::ifstream log(path + ".log");
        ADD_FAILURE() << "the engine stand-in failed:\n" << log.rdbuf();
        return {};
    }
    std::ifstream in(path, std::ios::binary);
    char magic[8];
    std::uint32_t size[2];
    in.read(magic, 8);
    in.read(reinterpret_cast<char*>(size), sizeof(size));
    if (!in || !std::equal(magic, magic + 8, engine::k_dump_magic) || size[0] != engine::k_width ||
        size[1] != engine::k_height) {
        ADD_FAILURE() << path << ": not the engine's dump of a " << engine::k_width << "x"
                      << engine::k_height << " frame";
        return {};
    }
    // The engine's forward-Z projection: view depth = P32 / (d + P22); the clear value 1 is sky.
    const glm::mat4 p =
        glm::perspectiveRH_ZO(engine::k_fov_y, float(engine::k_width) / float(engine::k_height),
                              engine::k_near_m, engine::k_far_m);
    std::vector<Pixel> pixels(std::size_t(engine::k_width) * engine::k_height);
    for (Pixel& px : pixels) {
        float v[engine::k_dump_floats_per_pixel];
        in.read(reinterpret_cast<char*>(v), sizeof(v));
        px.view_depth_m =
            v[0] < 1.0f ? float(double(p[3][2]) / (double(v[0]) + double(p[2][2]))) : 0.0f;
        px.in_scatter = {v[1], v[2], v[3]};
        px.transmittance = {v[4], v[5], v[6]};
    }
    if (!in) ADD_FAILURE() << path << ": truncated";
    return pixels;
}

// The same world as a scene of the demo host's.
Scene host_world(const test::TempDir& dir, brume::MediumVolume& volume, bool sunless) {
    FrameMedia media;
    engine::showcase_media(media, volume);
    Scene s;
    s.source = dir.file("world.json");
    s.base_dir = dir.str();
    s.output = {engine::k_width, engine::k_height, 1};
    s.quality = Quality::high;
    s.camera.position = engine::camera_position(0);
    s.camera.target = engine::k_camera_target;
    s.camera.fov_y_deg = engine::k_fov_y * 180.0f / 3.14159265f;
    s.camera.near_m = engine::k_near_m;
    s.camera.exposure_ev100 = 14.0f;  // engine::k_pre_exposure = 1 / (1.2 x 2^14)
    s.sun = engine::sun();
    if (sunless) s.sun.illuminance_lux = 0.0f;
    s.atmosphere = media.atmosphere;
    s.sky_luminance = media.sky_luminance;
    s.ground_luminance = media.ground_luminance;
    s.media.height_fog = media.height_fog;
    s.media.volumes = {volume};
    // The ground: the engine's mesh sampled every metre (its 5.3 m triangles are planar, so
    // the host's bilinear surface follows them to within millimetres off their creases).
    scene::Heightfield hf;
    hf.width = hf.height = std::uint32_t(2.0f * engine::k_ground_half_m) + 1;
    hf.metres_per_texel = 1.0f;
    hf.heights_m.resize(std::size_t(hf.width) * hf.height);
    for (std::uint32_t j = 0; j < hf.height; ++j)
        for (std::uint32_t i = 0; i < hf.width; ++i)
            hf.heights_m[std::size_t(j) * hf.width + i] = engine::ground_mesh_height(
                -engine::k_ground_half_m + float(i), -engine::k_ground_half_m + float(j));
    const auto [lo, hi] = std::minmax_element(hf.heights_m.begin(), hf.heights_m.end());
    hf.min_height_m = *lo;
    hf.max_height_m = *hi;
    scene::write_heightmap_png(dir.file("ground.png"), hf);
    TerrainDesc& t = s.geometry.terrain;
    t.enabled = true;
    t.heightmap = "ground.png";
    t.metres_per_texel = 1.0f;
    t.height_min_m = hf.min_height_m;
    t.height_max_m = hf.max_height_m;
    t.albedo = engine::k_ground_albedo;
    for (const engine::Box& b : engine::k_boxes) {
        SdfPrimitive box;
        box.shape = SdfShape::box;
        box.center = b.center();
        box.half_extents = b.half;
        box.radius_m = 0.0f;
        box.albedo = b.albedo;
        s.geometry.primitives.push_back(box);
    }
    return s;
}

struct Agreement {
    std::size_t sky = 0, surface = 0, mismatched = 0;
    double max_t_error = 0.0;  // |T_host - T_engine|, any channel
    double mean_l_error = 0.0, p99_l_error = 0.0, max_l_error = 0.0;  // relative, worst channel
};

// Both hosts' fog layers for world.h's comparison frame, compared pixel by pixel where both
// see the sky or the same surface (view depths within 1%: the raster's and the ray cast's
// silhouettes differ by a pixel).
Agreement compare_hosts(gpu::Context& ctx, bool sunless) {
    test::TempDir dir("brume-embed-vs-host");
    const std::vector<Pixel> engine_frame = run_engine(dir.file("engine.dump"), sunless);
    if (engine_frame.empty()) return {};

    MediumVolume volume;
    const Scene scene = host_world(dir, volume, sunless);
    HostScene host(ctx, scene, engine::k_width, engine::k_height);
    test::submit_and_wait([&](VkCommandBuffer cmd) { host.record_frame(cmd, 0, nullptr); });
    const io::ImageRGBA32F l = io::read_image_rgba(ctx, host.fog_in_scatter());
    const io::ImageRGBA32F t = io::read_image_rgba(ctx, host.fog_transmittance());
    const io::ImageR32F d = io::read_image_channel(ctx, host.depth());

    Agreement a;
    double sum_l_error = 0.0;
    std::vector<double> l_errors;
    for (std::uint32_t y = 0; y < engine::k_height; ++y)
        for (std::uint32_t x = 0; x < engine::k_width; ++x) {
            const Pixel& e = engine_frame[std::size_t(y) * engine::k_width + x];
            // The host's depth is reverse-Z infinite: near / view depth, 0 for the sky.
            const float hd = d.at(x, y);
            const float host_depth_m = hd > 0.0f ? engine::k_near_m / hd : 0.0f;
            const bool both_sky = e.view_depth_m == 0.0f && host_depth_m == 0.0f;
            const bool same_surface =
                e.view_depth_m > 0.0f && host_depth_m > 0.0f &&
                std::abs(host_depth_m - e.view_depth_m) <= 0.01f * e.view_depth_m;
            if (!both_sky && !same_surface) {
                ++a.mismatched;
                continue;
            }
            ++(both_sky ? a.sky : a.surface);
            const float* hl = l.at(x, y);
            const float* ht = t.at(x, y);
            double l_error = 0.0;
            for (int c = 0; c < 3; ++c) {
                a.max_t_error =
                    std::max(a.max_t_error, double(std::abs(ht[c] - e.transmittance[c])));
                const double want = e.in_scatter[c];
                l_error =
                    std::max(l_error, std::abs(double(hl[c]) / host.exposure() - want) / want);
            }
            l_errors.push_back(l_error);
            sum_l_error += l_error;
            a.max_l_error = std::max(a.max_l_error, l_error);
        }
    std::sort(l_errors.begin(), l_errors.end());
    a.p99_l_error = l_errors.empty() ? INFINITY : l_errors[l_errors.size() * 99 / 100];
    a.mean_l_error = l_errors.empty() ? INFINITY : sum_l_error / double(l_errors.size());
    std::printf(
        "embed vs host (%s): %zu sky and %zu surface pixels compared, %zu differ in depth; "
        "|dT| <= %.2e; in-scatter error mean %.2e, 99th percentile %.2e, max %.2e\n",
        sunless ? "sunless" : "sunlit", a.sky, a.surface, a.mismatched, a.max_t_error,
        a.mean_l_error, a.p99_l_error, a.max_l_error);
    return a;
}

class EmbedVsHost : public test::GpuTest {};

// Without the sun the two hosts' shadow cascades play no part: what remains is each host's
// depth (forward-Z raster against reverse-Z ray cast, converted by Brume), the same media,
// the same ambient and the same atmosphere, so the fog layers must agree to Brume's own
// precision.
TEST_F(EmbedVsHost, WithoutTheSunTheFogLayersAgree) {
    const Agreement a = compare_hosts(ctx(), true);
    // Silhouettes: the boxes' and the ground's outline differ by at most a pixel between a
    // raster and a ray cast (186 of 14400 pixels measured): at most 3% of the picture.
    EXPECT_GT(a.sky + a.surface, 0u);
    EXPECT_LE(a.mismatched, std::size_t(engine::k_width) * engine::k_height * 3 / 100);
    // T: the two depths agree within 1% and the optical depth to the farthest ground is
    // ~0.9, so T differs by up to 1% x 0.9 x T ~ 5e-3 where the depths differ most, plus two
    // half roundings (2 x 4.9e-4 of T): 6e-3 (measured 3.9e-3).
    EXPECT_LT(a.max_t_error, 6e-3);
    // L: the same depth difference changes the integrated light by the same ~1% at the
    // farthest ground, and the half roundings add 2 x 4.9e-4: the 99th percentile within 2%,
    // the mean within 0.5% (measured 0.93% and 0.17%), the worst pixel within 3% (1.5%).
    EXPECT_LT(a.p99_l_error, 0.02);
    EXPECT_LT(a.mean_l_error, 0.005);
    EXPECT_LT(a.max_l_error, 0.03);
}

// With the sun, each host's own shadow cascades shadow the fog: the engine's rasterised
// forward-Z maps (4 x 512^2 over view depths 0.1 / 9.9 / 21.7 / 46.2 / 150 m, texels of
// 0.05 / 0.10 / 0.22 / 0.72 m) and the host's ray-cast light-axis heights (4 x 512^2 over
// 0.1 / 22.2 / 51.4 / 120.2 / 400 m, texels of 0.10 / 0.24 / 0.55 / 1.84 m). Both give
// every point above the ground and the boxes the same visibility; what differs is where
// the froxels' sample points lie below the ground (in froxels that straddle it), which a
// map shadows only deeper than its one-texel bias, and beyond 150 m, where only the host's
// maps reach. That is a property of the two layouts, not of either host: given the host's
// layout, the engine agrees to a mean 0.30%, a 99th percentile 3.3% and a worst pixel 5.5%
// (texel grids of another basis and snapping, surfaces a few centimetres apart).
TEST_F(EmbedVsHost, WithTheSunTheFogLayersAgree) {
    const Agreement a = compare_hosts(ctx(), false);
    // The depths do not depend on the sun: the same silhouettes as without it.
    EXPECT_GT(a.sky + a.surface, 0u);
    EXPECT_LE(a.mismatched, std::size_t(engine::k_width) * engine::k_height * 3 / 100);
    // T neither: the sun lights the media, it does not change them (measured 3.9e-3).
    EXPECT_LT(a.max_t_error, 6e-3);
    // L: the layouts' differences above, measured with these layouts as a mean 0.75%, a 99th
    // percentile 10.6% (ground 13-100 m away, mostly 50-70 m, the engine up to 9% brighter
    // where its 0.72 m texel lights sample points that the host's 0.24-0.55 m texels shadow)
    // and a worst pixel 17.4% (sky pixels just above the horizon, whose rays cross froxels
    // 150-400 m out that only the host's maps shadow). The bounds leave about half as much
    // again (twice for the mean) for other drivers' rasterisation and rounding, and stay well
    // below what a host gives whose maps miss the ground (its sample points below the ground
    // lit: mean 2.7%, 99th percentile 26%, worst 43%).
    EXPECT_LT(a.mean_l_error, 0.015);
    EXPECT_LT(a.p99_l_error, 0.15);
    EXPECT_LT(a.max_l_error, 0.25);
}

}  // namespace
}  // namespace brume
