# One test executable per folder that holds *_test.cpp files (beside the code in src/,
# or under tests/); every TEST becomes its own ctest entry.
add_library(brume_test_support STATIC support/test_main.cpp support/gpu_fixture.cpp
            support/test_files.cpp)
target_include_directories(brume_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(brume_test_support PUBLIC brume GTest::gtest GTest::gmock
                      PRIVATE brume_warnings fmt::fmt)
target_compile_definitions(brume_test_support PUBLIC
    BRUME_SOURCE_DIR="${PROJECT_SOURCE_DIR}" BRUME_TEST_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes")

file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/src/*_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
set(groups "")
foreach(src ${test_sources})
    get_filename_component(dir ${src} DIRECTORY)
    get_filename_component(group ${dir} NAME)
    list(APPEND groups ${group})
    list(APPEND "sources_${group}" ${src})
endforeach()
list(REMOVE_DUPLICATES groups)
# Groups whose tests never load the Vulkan driver carry the label "cpu": the sanitizer run
# checks them for leaks, which it cannot do where the driver's JIT is loaded.
set(cpu_only_groups assets atmosphere compare core io reference scene)
foreach(group ${groups})
    add_executable(test_${group} ${sources_${group}})
    target_link_libraries(test_${group} PRIVATE brume_test_support brume_warnings
                          nlohmann_json::nlohmann_json fmt::fmt)
    if(group IN_LIST cpu_only_groups)
        set(labels cpu)
    else()
        set(labels vulkan)
    endif()
    gtest_discover_tests(test_${group} TEST_PREFIX "${group}." DISCOVERY_TIMEOUT 60
                         PROPERTIES ENVIRONMENT "BRUME_VALIDATION=1" LABELS ${labels})
endforeach()

# The CLI tests run the real `brume` binary.
if(TARGET test_cli)
    add_dependencies(test_cli brume_cli)
    target_compile_definitions(test_cli PRIVATE BRUME_CLI="$<TARGET_FILE:brume_cli>")
endif()
# The bake tests write their OpenVDB inputs with OpenVDB itself (vdb_fixtures.cpp).
if(TARGET test_assets)
    target_sources(test_assets PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/assets/vdb_fixtures.cpp)
    target_link_libraries(test_assets PRIVATE OpenVDB::openvdb)
endif()
# terrain_test.cpp writes malformed PNG fixtures with libpng directly.
if(TARGET test_scene)
    target_link_libraries(test_scene PRIVATE PNG::PNG)
endif()

# Every shipped scene validates against the published JSON Schema (Debian's
# python3-jsonschema, run by the system Python).
file(GLOB shipped_scenes CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/*.json
     ${CMAKE_CURRENT_SOURCE_DIR}/scenes/*.json)
add_test(NAME scene.schema_validates_shipped_scenes
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/validate_schema.py
                 ${PROJECT_SOURCE_DIR}/docs/scene.schema.json ${shipped_scenes})

# Every C++ file is in the repository's style (`make format` applies it).
find_program(CLANG_FORMAT clang-format REQUIRED)
file(GLOB_RECURSE formatted_sources CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/include/*.h ${PROJECT_SOURCE_DIR}/src/*.h ${PROJECT_SOURCE_DIR}/src/*.cpp
     ${PROJECT_SOURCE_DIR}/tools/*.cpp ${PROJECT_SOURCE_DIR}/tests/*.h ${PROJECT_SOURCE_DIR}/tests/*.cpp
     ${PROJECT_SOURCE_DIR}/bench/*.cpp ${PROJECT_SOURCE_DIR}/examples/*.h ${PROJECT_SOURCE_DIR}/examples/*.cpp)
add_test(NAME format.sources_are_formatted
         COMMAND ${CLANG_FORMAT} --dry-run -Werror ${formatted_sources})
set_tests_properties(format.sources_are_formatted PROPERTIES LABELS cpu)
# The engine stand-in against the demo host: test_embed runs the example's binary.
if(TARGET test_embed)
    add_dependencies(test_embed brume_embed_example)
    target_compile_definitions(test_embed PRIVATE BRUME_EMBED="$<TARGET_FILE:brume_embed_example>")
endif()
