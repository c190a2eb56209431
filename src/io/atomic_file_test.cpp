#include "io/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "brume/error.h"
#include "io/image_io.h"
#include "support/test_files.h"

namespace brume::io {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string read_text(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::size_t files_in(const fs::path& dir) {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(dir)) n += e.is_regular_file() ? 1 : 0;
    return n;
}

ImageRGBA8 tiny_image() {
    ImageRGBA8 image;
    image.width = 2;
    image.height = 2;
    image.pixels.assign(16, 200);
    return image;
}

TEST(AtomicFile, WritesWholeFilesAndLeavesNoTemporary) {
    test::TempDir dir;
    const std::string path = dir.file("sub/report.json");
    write_text_file(path, "first\n");
    write_text_file(path, "second, longer\n");
    EXPECT_EQ(read_text(path), "second, longer\n");
    EXPECT_EQ(files_in(dir.path() / "sub"), 1u);
    write_png(dir.file("a.png"), tiny_image());
    write_exr(dir.file("a.exr"), ImageRGBA32F::make(2, 2, {0.5f, 0.5f, 0.5f, 1.0f}));
    EXPECT_EQ(files_in(dir.path()), 2u);
    EXPECT_EQ(read_png(dir.file("a.png")).pixels, tiny_image().pixels);
}

// A write that is never committed leaves the previous file as it was and no temporary.
TEST(AtomicFile, AnUnfinishedWriteLeavesThePreviousFile) {
    test::TempDir dir;
    const std::string path = dir.file("beauty.png");
    write_text_file(path, "previous");
    {
        AtomicFile file(path);
        std::ofstream(file.temp_path()) << "half a fi";
        EXPECT_EQ(fs::path(file.temp_path()).parent_path(), fs::path(path).parent_path());
        // No commit(): an exception, a failed write.
    }
    EXPECT_EQ(read_text(path), "previous");
    EXPECT_EQ(files_in(dir.path()), 1u);
}

// When the finished file cannot be moved into place (here the name is a folder), the error
// names the path and the reason, the temporary is gone and the folder untouched.
TEST(AtomicFile, AFailedRenameIsAnErrorAndCleansUp) {
    test::TempDir dir;
    fs::create_directories(dir.path() / "beauty.png" / "inside");
    const std::string message =
        test::error_message_of([&] { write_png(dir.file("beauty.png"), tiny_image()); });
    EXPECT_EQ(message, dir.file("beauty.png") +
                           ": cannot move the finished file into place: Is a directory");
    EXPECT_EQ(files_in(dir.path()), 0u);
    EXPECT_TRUE(fs::is_directory(dir.path() / "beauty.png" / "inside"));
}

TEST(AtomicFile, OutputFoldersAreCheckedBeforeTheWork) {
    test::TempDir dir;
    const std::string file = dir.file("a-file");
    write_text_file(file, "x");
    EXPECT_EQ(test::error_message_of([&] { prepare_output_dir(file); }),
              "--out " + file + ": is a file, not a folder");
    EXPECT_EQ(
        test::error_message_of([&] { prepare_output_dir(file + "/a/b", "--dump"); }),
        "--dump " + file + "/a/b: '" + file + "' is a file, so no folder can be made under it");
    EXPECT_THAT(test::error_message_of([&] { prepare_output_dir("/sys/brume-out"); }),
                StartsWith("--out /sys/brume-out: cannot create the output folder: "));
    EXPECT_EQ(test::error_message_of([&] { prepare_output_dir(""); }),
              "--out: the output folder must not be empty");
    // A folder that can be made is made, and left empty.
    const std::string nested = dir.file("x/y/z");
    prepare_output_dir(nested);
    EXPECT_TRUE(fs::is_directory(nested));
    EXPECT_EQ(files_in(nested), 0u);
}

}  // namespace
}  // namespace brume::io
