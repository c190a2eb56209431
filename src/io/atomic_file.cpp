#include "io/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <utility>

#include "brume/error.h"

namespace brume::io {

namespace fs = std::filesystem;

namespace {

std::string errno_text(int err) {
    return std::error_code(err, std::generic_category()).message();
}

// Distinguishes temporary files of threads of one process.
std::atomic<unsigned> g_temp_counter{0};

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
    const fs::path p(path_);
    const std::string name = "." + p.filename().string() + ".tmp." + std::to_string(::getpid()) +
                             "." + std::to_string(g_temp_counter.fetch_add(1));
    temp_ = (p.parent_path() / name).string();
}

AtomicFile::~AtomicFile() {
    if (committed_) return;
    std::error_code ec;
    fs::remove(temp_, ec);  // best effort: the writer's own error is what matters
}

void AtomicFile::commit() {
    if (std::rename(temp_.c_str(), path_.c_str()) != 0)
        throw Error(path_ + ": cannot move the finished file into place: " + errno_text(errno));
    committed_ = true;
}

void write_text_file(const std::string& path, std::string_view text) {
    const fs::path parent = fs::path(path).parent_path();
    if (!parent.empty()) {
        std::error_code ec;
        fs::create_directories(parent, ec);
        if (ec)
            throw Error(path + ": cannot create directory '" + parent.string() +
                        "': " + ec.message());
    }
    AtomicFile file(path);
    std::ofstream os(file.temp_path(), std::ios::binary | std::ios::trunc);
    if (!os) throw Error(path + ": cannot open for writing: " + errno_text(errno));
    os.write(text.data(), static_cast<std::streamsize>(text.size()));
    os.close();
    if (!os) throw Error(path + ": cannot write: " + errno_text(errno));
    file.commit();
}

void prepare_output_dir(const std::string& dir, const std::string& option) {
    const std::string what = option + " " + dir + ": ";
    if (dir.empty()) throw Error(option + ": the output folder must not be empty");
    // The nearest part of the path that exists must be a folder, and so must `dir` itself.
    fs::path existing = fs::path(dir);
    std::error_code ec;
    while (!existing.empty() && !fs::exists(fs::symlink_status(existing, ec))) {
        const fs::path parent = existing.parent_path();
        if (parent == existing) break;
        existing = parent;
    }
    if (!existing.empty() && fs::exists(existing, ec) && !fs::is_directory(existing, ec)) {
        if (existing == fs::path(dir)) throw Error(what + "is a file, not a folder");
        throw Error(what + "'" + existing.string() +
                    "' is a file, so no folder can be made under it");
    }
    fs::create_directories(dir, ec);
    if (ec) throw Error(what + "cannot create the output folder: " + ec.message());
    // Permissions alone do not say (root, read-only mounts, ACLs): try.
    AtomicFile probe((fs::path(dir) / "brume-write-check").string());
    std::FILE* f = std::fopen(probe.temp_path().c_str(), "wb");
    if (f == nullptr) throw Error(what + "cannot write files there: " + errno_text(errno));
    std::fclose(f);
}

}  // namespace brume::io
