# libFuzzer targets for the three input readers (scene JSON, OBJ/MTL, G-buffer EXR), built
# when PHONGCL_BUILD_FUZZERS is ON. scripts/run-fuzzers.sh configures a build folder of its own
# (build-fuzz/, clang, this option ON) and builds only these targets; see docs/robustness.md.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PHONGCL_BUILD_FUZZERS needs clang (libFuzzer): configure a separate build "
                        "folder with -DCMAKE_CXX_COMPILER=clang++, or run scripts/run-fuzzers.sh")
endif()

# -fno-sanitize-recover: an undefined-behaviour report aborts, so libFuzzer counts it as a crash.
set(_phongcl_fuzz_sanitizers address,undefined)
set(_phongcl_fuzz_common -g -O1 -fno-omit-frame-pointer -fno-sanitize-recover=all)

# The readers' code, instrumented for coverage and the sanitizers, with no fuzzer main.
add_library(phongcl_fuzz_readers STATIC
    ${CMAKE_SOURCE_DIR}/host/scene/json_fields.cpp
    ${CMAKE_SOURCE_DIR}/host/scene/scene_loader.cpp
    ${CMAKE_SOURCE_DIR}/host/scene/animation.cpp
    ${CMAKE_SOURCE_DIR}/host/scene/animation_reader.cpp
    ${CMAKE_SOURCE_DIR}/host/scene/camera_matrices.cpp
    ${CMAKE_SOURCE_DIR}/host/scene/obj_loader.cpp
    ${CMAKE_SOURCE_DIR}/host/input_file.cpp
    ${CMAKE_SOURCE_DIR}/host/temp_files.cpp
    ${CMAKE_SOURCE_DIR}/host/support/checked_file_output.cpp
    ${CMAKE_SOURCE_DIR}/host/gbuffer/gbuffer_exr.cpp
)
target_include_directories(phongcl_fuzz_readers PUBLIC ${CMAKE_SOURCE_DIR}/host ${CMAKE_SOURCE_DIR})
# gbuffer.h includes the OpenCL platform header, which asks for the version (as phongcl_core).
target_compile_definitions(phongcl_fuzz_readers PUBLIC CL_TARGET_OPENCL_VERSION=300)
target_compile_options(phongcl_fuzz_readers PRIVATE
    -fsanitize=fuzzer-no-link,${_phongcl_fuzz_sanitizers} ${_phongcl_fuzz_common})
target_link_libraries(phongcl_fuzz_readers
    PUBLIC glm::glm OpenImageIO::OpenImageIO
    PRIVATE nlohmann_json::nlohmann_json phongcl_warnings)

foreach(_target IN ITEMS fuzz_scene fuzz_obj fuzz_gbuffer)
    add_executable(${_target} ${CMAKE_CURRENT_SOURCE_DIR}/${_target}.cpp)
    target_compile_options(${_target} PRIVATE
        -fsanitize=fuzzer,${_phongcl_fuzz_sanitizers} ${_phongcl_fuzz_common})
    target_link_options(${_target} PRIVATE -fsanitize=fuzzer,${_phongcl_fuzz_sanitizers})
    target_link_libraries(${_target} PRIVATE phongcl_fuzz_readers phongcl_warnings)
endforeach()
target_compile_definitions(fuzz_scene PRIVATE PHONGCL_SCENE_DIR="${CMAKE_SOURCE_DIR}/scenes")
