#include "assets/fog_bake.h"

#include <cctype>
#include <filesystem>

#include <fmt/format.h>

#include "assets/fog_recipe.h"
#include "assets/vdb_import.h"
#include "brume/error.h"

namespace brume::assets {

FogSource open_fog_source(const std::string& path, const std::string& grid,
                          std::optional<double> voxel_size) {
    if (voxel_size && !(*voxel_size > 0.0 && *voxel_size <= 1e6))
        throw Error(fmt::format("--voxel-size: {} m is outside (0, 1e6]", *voxel_size));
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    FogSource source;
    if (ext == ".vdb") {
        source.volume = open_vdb(path, grid);
        source.voxel_size = voxel_size.value_or(default_model_voxel_size);
    } else if (ext == ".json") {
        if (!grid.empty())
            throw Error(
                fmt::format("{}: --grid names a grid of an OpenVDB file; a recipe has none", path));
        const Recipe recipe = load_recipe(path);
        source.voxel_size =
            voxel_size.value_or(recipe.voxel_size.value_or(default_model_voxel_size));
        source.volume = recipe_volume(recipe, source.voxel_size);
    } else {
        throw Error(
            fmt::format("{}: unknown input type \"{}\" (expected an OpenVDB file, .vdb, or "
                        "a recipe, .json)",
                        path, ext));
    }
    return source;
}

BakeResult bake_fog_model(const FineVolume& source, double voxel_size, Progress* progress,
                          const std::string& where) {
    BakeResult r;
    try {
        r.downsample = downsample(source, voxel_size, progress);
    } catch (const Error& e) {
        // Bad values name the file already; the lattice's limits do not.
        const std::string what = e.what();
        if (what.rfind(where, 0) == 0) throw;
        throw Error(fmt::format("{}: {}", where, what));
    }
    r.model = tile_lattice(r.downsample.lattice, progress);
    r.model.header.bounds_min = source.lo;
    r.model.header.bounds_max = source.hi;
    r.model.header.stats.source_mass = r.downsample.source_mass;
    r.model.header.stats.distance_bound = float(r.downsample.distance_bound);
    return r;
}

}  // namespace brume::assets
