#include "assets/fog_model_writer.h"

#include <fmt/format.h>

#include "brume/error.h"
#include "io/atomic_file.h"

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
    const std::string bytes = fog_model_bytes(model);
    try {
        // Whole or not at all: a temporary name beside the target, renamed once complete.
        io::write_text_file(path, bytes);
    } catch (const Error& e) {
        std::string reason = e.what();
        if (reason.rfind(path + ": ", 0) == 0) reason.erase(0, path.size() + 2);
        throw Error(fmt::format("{}: cannot write the fog model: {}", path, reason));
    }
}

}  // namespace brume::assets
