#include "assets/fog_model_writer.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <unistd.h>

#include "brume/error.h"

namespace brume::assets {

std::string fog_model_bytes(const BakedModel& model) {
    voxel::FogModelHeader h = model.header;
    h.payload_count = std::uint32_t(model.payloads.size());
    voxel::place_sections(h);
    std::string out;
    out.reserve(std::size_t(h.file_size));
    const auto header = voxel::encode_header(h);
    out.append(reinterpret_cast<const char*>(header.data()), header.size());
    const auto table = voxel::encode_table(model.entries);
    out.append(reinterpret_cast<const char*>(table.data()), table.size());
    for (const auto& p : model.payloads) {
        const auto bytes = voxel::encode_payload(p);
        out.append(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    }
    return out;
}

void write_fog_model(const std::string& path, const BakedModel& model) {
    namespace fs = std::filesystem;
    const std::string bytes = fog_model_bytes(model);
    const fs::path target(path);
    std::error_code ec;
    if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
    const fs::path temp = target.string() + fmt::format(".tmp{}", ::getpid());
    {
        std::ofstream out(temp, std::ios::binary | std::ios::trunc);
        if (!out)
            throw Error(
                fmt::format("{}: cannot write the fog model: {}", path, std::strerror(errno)));
        out.write(bytes.data(), std::streamsize(bytes.size()));
        out.flush();
        if (!out) {
            fs::remove(temp, ec);
            throw Error(fmt::format("{}: writing the fog model failed", path));
        }
    }
    fs::rename(temp, target, ec);
    if (ec) {
        const std::string reason = ec.message();
        fs::remove(temp, ec);
        throw Error(
            fmt::format("{}: cannot rename the written model into place: {}", path, reason));
    }
}

}  // namespace brume::assets
