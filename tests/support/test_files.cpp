#include "support/test_files.h"

#include <random>

#include "brume/error.h"

namespace brume::test {

TempDir::TempDir(const std::string& prefix) {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            (prefix + "_" + std::to_string(rd()) + "_" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
}

void TempDirTest::SetUp() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::random_device rd;
    dir_ =
        std::filesystem::temp_directory_path() / ("brume_" + std::string(info->test_suite_name()) +
                                                  "_" + info->name() + "_" + std::to_string(rd()));
    std::filesystem::create_directories(dir_);
}

void TempDirTest::TearDown() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
}

std::string error_message_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << "expected brume::Error, got: " << e.what();
        return "<not a brume::Error>";
    }
    ADD_FAILURE() << "expected brume::Error, nothing was thrown";
    return "<no brume::Error thrown>";
}

}  // namespace brume::test
