// For targets whose reader takes a path, not bytes: each input is written to one file in a
// folder of this process's own, removed at exit.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace brume::fuzz {

class InputFile {
public:
    // `name`: the target's, for the folder (brume-fuzz-<name>-<pid>); `file`: the file's name.
    InputFile(const std::string& name, const std::string& file)
        : dir_(std::filesystem::temp_directory_path() /
               ("brume-fuzz-" + name + "-" + std::to_string(::getpid()))),
          path_((dir_ / file).string()) {
        std::filesystem::create_directories(dir_);
    }
    ~InputFile() {
        std::error_code ec;
        std::filesystem::remove_all(dir_, ec);
    }
    InputFile(const InputFile&) = delete;
    InputFile& operator=(const InputFile&) = delete;

    // Replaces the file's content with `size` bytes; returns its path.
    const std::string& write(const std::uint8_t* data, std::size_t size) const {
        std::ofstream out(path_, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
        return path_;
    }

private:
    std::filesystem::path dir_;
    std::string path_;
};

}  // namespace brume::fuzz
