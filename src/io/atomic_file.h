// Outputs written whole or not at all. Every file Brume writes (EXR, PNG, JSON, text) goes to
// a temporary name in the same folder, which is renamed over the final name only once it is
// complete and closed without error: a reader never sees a half-written file, a failed or
// interrupted write leaves the previous file (or none), and rename within one folder is
// atomic on POSIX file systems. (Data is not fsync'ed: this guards against errors and
// interruption, not against power loss.)
#pragma once

#include <string>
#include <string_view>

namespace brume::io {

class AtomicFile {
public:
    // Picks the temporary name ".<name>.tmp.<pid>.<n>" beside `path`; creates nothing.
    explicit AtomicFile(std::string path);
    // Removes the temporary file unless commit() succeeded.
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    const std::string& path() const { return path_; }
    // Where the writer writes.
    const std::string& temp_path() const { return temp_; }
    // Renames the temporary file to path(); throws brume::Error "<path>: <reason>".
    void commit();

private:
    std::string path_, temp_;
    bool committed_ = false;
};

// Writes `text` to `path` through an AtomicFile, creating missing parent folders; throws
// brume::Error "<path>: <reason>".
void write_text_file(const std::string& path, std::string_view text);

// Checks, before any work, that `dir` is or can be made a folder Brume can write files in,
// and makes it. Throws brume::Error "<option> <dir>: <reason>" when it is a file, lies under
// a file, or cannot be created or written.
void prepare_output_dir(const std::string& dir, const std::string& option = "--out");

}  // namespace brume::io
