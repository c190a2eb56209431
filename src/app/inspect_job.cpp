#include "app/inspect_job.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "app/bake_job.h"
#include "assets/fog_bake.h"
#include "brume/error.h"
#include "io/image_io.h"
#include "voxel/fog_model_field.h"

namespace brume {

namespace {

// One pixel per lattice point, magnified (nearest) so small models stay visible.
std::uint32_t magnification(glm::uvec3 points) {
    return std::max(1u, 256u / std::max(points.x, points.y));
}

io::ImageRGBA8 grey(const std::vector<float>& v, glm::uvec2 size, std::uint32_t mag) {
    io::ImageRGBA8 img = io::ImageRGBA8::make(size.x * mag, size.y * mag, {0, 0, 0, 255});
    for (std::uint32_t y = 0; y < img.height; ++y)
        for (std::uint32_t x = 0; x < img.width; ++x) {
            const float u = std::clamp(v[std::size_t(y / mag) * size.x + x / mag], 0.0f, 1.0f);
            const auto g = std::uint8_t(std::lround(io::srgb_oetf(u) * 255.0f));
            std::uint8_t* p = img.at(x, y);
            p[0] = p[1] = p[2] = g;
        }
    return img;
}

io::ImageRGBA8 error_map(const std::vector<float>& e, glm::uvec2 size, std::uint32_t mag,
                         float max_value) {
    io::ImageR32F values = io::ImageR32F::make(size.x * mag, size.y * mag);
    for (std::uint32_t y = 0; y < values.height; ++y)
        for (std::uint32_t x = 0; x < values.width; ++x)
            values.pixels[std::size_t(y) * values.width + x] =
                std::fabs(e[std::size_t(y / mag) * size.x + x / mag]);
    return io::heatmap(values, max_value > 0.0f ? max_value : 1.0f);
}

io::ImageRGBA8 side_by_side(const io::ImageRGBA8& a, const io::ImageRGBA8& b) {
    const std::uint32_t gap = 4;
    io::ImageRGBA8 out = io::ImageRGBA8::make(a.width + gap + b.width, std::max(a.height, b.height),
                                              {255, 255, 255, 255});
    for (std::uint32_t y = 0; y < a.height; ++y) std::copy_n(a.at(0, y), a.width * 4, out.at(0, y));
    for (std::uint32_t y = 0; y < b.height; ++y)
        std::copy_n(b.at(0, y), b.width * 4, out.at(a.width + gap, y));
    return out;
}

}  // namespace

InspectReport run_inspect(const InspectOptions& options) {
    voxel::FogModelFile file = voxel::FogModelFile::open(options.model);
    InspectReport report;
    report.header = file.header();
    const voxel::FogModelHeader& h = report.header;
    report.summary = format_fog_model_summary(h);
    const voxel::FogModelField field(file);
    const glm::uvec3 points = h.grid.lattice_points();
    const std::uint32_t z = options.slice.value_or(points.z / 2);
    if (z >= points.z)
        throw Error(
            fmt::format("--slice: {} is outside the model's lattice [0, {}]", z, points.z - 1));

    // The down-sampled lattice the model was baked from, when the source is given.
    std::optional<assets::BakeResult> source;
    if (!options.source.empty()) {
        const assets::FogSource src =
            assets::open_fog_source(options.source, options.grid, h.voxel_size);
        const assets::Lattice plan = assets::plan_lattice(src.volume, h.voxel_size);
        if (plan.points != points || glm::any(glm::greaterThan(glm::abs(plan.origin - h.origin),
                                                               glm::dvec3(1e-9 * h.voxel_size))))
            throw Error(
                fmt::format("{}: --source: this source does not give {}'s lattice "
                            "({} x {} x {} points from ({}, {}, {}))",
                            options.source, options.model, points.x, points.y, points.z, h.origin.x,
                            h.origin.y, h.origin.z));
        source = assets::bake_fog_model(src.volume, h.voxel_size, nullptr, options.source);
        // Every lattice point, decoded against the lattice (distances clamped as stored).
        double dmax = 0.0, smax = 0.0;
        const assets::Lattice& l = source->downsample.lattice;
        const float range = float(h.distance_range);
        for (std::uint32_t k = 0; k < points.z; ++k)
            for (std::uint32_t j = 0; j < points.y; ++j)
                for (std::uint32_t i = 0; i < points.x; ++i) {
                    const voxel::FogSample s = field.sample_lattice(glm::dvec3(i, j, k));
                    const std::size_t at = l.index(i, j, k);
                    dmax = std::max(dmax, std::fabs(double(s.density) - l.density[at]));
                    smax = std::max(smax, std::fabs(double(s.distance) -
                                                    std::clamp(l.distance[at], -range, range)));
                }
        report.density_max_error = dmax;
        report.distance_max_error = smax;
        report.summary += fmt::format(
            "against {}: density error max {:.3g}, distance error max {:.3g} m (every lattice "
            "point)\n",
            options.source, dmax, smax);
    }

    const glm::uvec2 size(points.x, points.y);
    std::vector<float> density(std::size_t(size.x) * size.y), distance(density.size());
    std::vector<float> density_error(density.size()), distance_error(density.size());
    const float range = float(h.distance_range);
    for (std::uint32_t j = 0; j < size.y; ++j)
        for (std::uint32_t i = 0; i < size.x; ++i) {
            // Image rows top first: y up in the model is up in the picture.
            const std::size_t px = std::size_t(size.y - 1 - j) * size.x + i;
            const voxel::FogSample s = field.sample_lattice(glm::dvec3(i, j, z));
            density[px] = float(s.density / h.density_scale);
            distance[px] = shd::fog_distance_to_unorm(s.distance, range);
            if (source) {
                const assets::Lattice& l = source->downsample.lattice;
                const std::size_t at = l.index(i, j, z);
                density_error[px] = s.density - l.density[at];
                distance_error[px] = s.distance - std::clamp(l.distance[at], -range, range);
            }
        }
    const std::uint32_t mag = magnification(points);
    namespace fs = std::filesystem;
    const fs::path dir(options.out_dir.empty() ? "." : options.out_dir);
    auto write = [&](const std::string& name, const io::ImageRGBA8& img) {
        const std::string path = (dir / name).string();
        io::write_png(path, img);
        report.files.push_back(path);
    };
    io::ImageRGBA8 d = grey(density, size, mag), s = grey(distance, size, mag);
    if (source) {
        d = side_by_side(d, error_map(density_error, size, mag, float(*report.density_max_error)));
        s = side_by_side(s,
                         error_map(distance_error, size, mag, float(*report.distance_max_error)));
    }
    write(fmt::format("density_z{:03}.png", z), d);
    write(fmt::format("distance_z{:03}.png", z), s);
    return report;
}

}  // namespace brume
