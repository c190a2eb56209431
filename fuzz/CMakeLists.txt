# Fuzz targets: every fuzz/<name>_fuzz.cpp defines LLVMFuzzerTestOneInput for one reader,
# linked to `brume`; its seed corpus is fuzz/corpus/<name>/ (a missing folder is an empty
# corpus). See fuzz/README.md.
#
# - Always: fuzz_smoke_<name> (the target + smoke_main.cpp, any compiler) and the test
#   fuzz.<name>_smoke, which replays the corpus and BRUME_FUZZ_SMOKE_MUTATIONS
#   deterministic mutations of it.
# - With -DBRUME_FUZZ=ON (clang): fuzz_<name>, a libFuzzer binary (-fsanitize=fuzzer,address;
#   the whole build is instrumented, so use a build folder of its own: `make fuzz`).
set(BRUME_FUZZ_SMOKE_MUTATIONS 3000 CACHE STRING "mutations each fuzz smoke test tries")
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(src ${fuzz_sources})
    get_filename_component(file ${src} NAME)
    string(REGEX REPLACE "_fuzz\\.cpp$" "" name ${file})
    set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    if(BRUME_FUZZ)
        add_executable(fuzz_${name} ${src})
        target_link_libraries(fuzz_${name} PRIVATE brume brume_warnings)
        target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
        target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address)
    else()
        add_executable(fuzz_smoke_${name} ${src} smoke_main.cpp)
        target_link_libraries(fuzz_smoke_${name} PRIVATE brume brume_warnings)
        target_include_directories(fuzz_smoke_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
        if(BRUME_TESTS)
            add_test(NAME fuzz.${name}_smoke
                     COMMAND fuzz_smoke_${name} ${corpus} ${BRUME_FUZZ_SMOKE_MUTATIONS})
            set_tests_properties(fuzz.${name}_smoke PROPERTIES LABELS cpu TIMEOUT 300)
        endif()
    endif()
endforeach()
