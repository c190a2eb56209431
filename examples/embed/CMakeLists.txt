# An engine stand-in: its own VkInstance, VkDevice, images and command buffers, its own
# rasterised meshes (a graphics pipeline with dynamic rendering) into forward-Z depth and
# HDR colour, its own shadow cascades; Brume records fog, sky and aerial perspective into
# its command buffer through the public VolumetricsContext only. Built and run by the
# tests so the embedding API cannot rot.
#
# The engine's vertex and fragment shaders are compiled by glslc at build time like the
# library's compute shaders (cmake/BrumeShaders.cmake), as C initialiser lists that main.cpp
# #includes; the depfile tracks any #include a shader gains.
set(embed_spv_dir ${CMAKE_CURRENT_BINARY_DIR}/spv)
set(embed_spv "")
foreach(shader mesh.vert mesh.frag)
    set(src ${CMAKE_CURRENT_SOURCE_DIR}/shaders/${shader})
    set(inc ${embed_spv_dir}/${shader}.inc)
    add_custom_command(
        OUTPUT ${inc}
        COMMAND ${CMAKE_COMMAND} -E make_directory ${embed_spv_dir}
        COMMAND ${GLSLC} --target-env=vulkan1.3 -O -Werror -mfmt=c -MD -MF ${inc}.d -o ${inc} ${src}
        DEPENDS ${src}
        DEPFILE ${inc}.d
        COMMENT "glslc embed/${shader}"
        VERBATIM)
    list(APPEND embed_spv ${inc})
endforeach()

add_executable(brume_embed_example main.cpp raster.h world.h ${embed_spv})
target_include_directories(brume_embed_example PRIVATE ${embed_spv_dir})
# Only the runtime an engine links: a dependency of it on a tool (OpenEXR, PNG, TBB, the
# reference, the CLI) fails this link.
target_link_libraries(brume_embed_example PRIVATE brume::runtime brume_warnings)
add_test(NAME embed.engine_stand_in_gets_fog_and_sky COMMAND brume_embed_example)
set_tests_properties(embed.engine_stand_in_gets_fog_and_sky PROPERTIES
                     ENVIRONMENT "BRUME_VALIDATION=1" TIMEOUT 300)
