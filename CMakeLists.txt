cmake_minimum_required(VERSION 3.25)
project(brume VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BRUME_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BRUME_TESTS "Build the test suite" ON)
option(BRUME_BENCH "Build the benchmarks" ON)
option(BRUME_FUZZ "Build the libFuzzer targets (clang; fuzz/README.md)" OFF)

# Every dependency is a Debian package (see docs/overview.md for why each).
find_package(Vulkan REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(PNG REQUIRED)
find_package(TBB REQUIRED)
# Debian's libopenvdb-dev ships its CMake module here.
list(APPEND CMAKE_MODULE_PATH /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)
find_package(Threads REQUIRED)
find_program(GLSLC glslc REQUIRED)

# Warnings are errors, for our own targets only.
add_library(brume_warnings INTERFACE)
target_compile_options(brume_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Werror
                                                -Wno-missing-field-initializers
                                                # GCC 12 reports std::string copies as
                                                # overlapping at -O3 (GCC bug 105329).
                                                $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(BRUME_FUZZ)
    # The fuzz build (clang) shows clang's own warnings without failing on them.
    target_compile_options(brume_warnings INTERFACE -Wno-error)
endif()
if(BRUME_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                        -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
endif()

if(BRUME_FUZZ)
    # Coverage instrumentation and ASan for everything the fuzz targets reach.
    add_compile_options(-fsanitize=address,fuzzer-no-link -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address)
endif()

include(cmake/BrumeShaders.cmake)

if(BRUME_TESTS)
    enable_testing()
    find_package(GTest REQUIRED)
    include(GoogleTest)
endif()

add_subdirectory(shaders)
add_subdirectory(src)
add_subdirectory(tools/brume)
add_subdirectory(fuzz)
if(BRUME_TESTS)
    add_subdirectory(tests)
    add_subdirectory(examples/embed)
endif()
if(BRUME_BENCH)
    find_package(benchmark REQUIRED)
    add_subdirectory(bench)
endif()
