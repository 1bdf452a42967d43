cmake_minimum_required(VERSION 3.25)
project(phongcl VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PHONGCL_BUILD_TESTS "Build the Catch2 tests" ON)
option(PHONGCL_BUILD_BENCH "Build the benchmark program" ON)

######## Dependencies: all Debian 12 packages (scripts/install-deps.sh installs them)
find_package(OpenCL REQUIRED)                 # ocl-icd-opencl-dev, opencl-headers
find_package(OpenCLHeaders REQUIRED)          # opencl-headers
find_package(OpenCLHeadersCpp REQUIRED)       # opencl-clhpp-headers: CL/opencl.hpp
find_package(glm REQUIRED)                    # libglm-dev
find_package(OpenImageIO REQUIRED)            # libopenimageio-dev
# Debian 12's OpenImageIO config lists /usr/include/opencv4 among its include directories,
# though the package does not depend on OpenCV; drop folders that do not exist rather than
# install OpenCV for nothing.
get_target_property(_oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
set(_oiio_existing "")
foreach(_dir IN LISTS _oiio_includes)
    if(EXISTS "${_dir}")
        list(APPEND _oiio_existing "${_dir}")
    endif()
endforeach()
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_existing}")
find_package(nlohmann_json 3 REQUIRED)        # nlohmann-json3-dev
find_package(tinyobjloader REQUIRED)          # libtinyobjloader-dev
find_package(Threads REQUIRED)

######## Warnings, for every target of ours
add_library(phongcl_warnings INTERFACE)
target_compile_options(phongcl_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)

######## Kernels, embedded in the binary at build time
set(PHONGCL_KERNEL_FILES
    ${CMAKE_SOURCE_DIR}/kernels/phongcl_shared.h
    ${CMAKE_SOURCE_DIR}/kernels/shade_phong.cl
    ${CMAKE_SOURCE_DIR}/kernels/shade_per_pixel.cl
    ${CMAKE_SOURCE_DIR}/kernels/bench_ceilings.cl
)
set(PHONGCL_EMBEDDED_KERNELS ${CMAKE_BINARY_DIR}/generated/kernels_embedded.cpp)
# A command argument would split the list at its semicolons; $<SEMICOLON> keeps it whole.
string(REPLACE ";" "$<SEMICOLON>" _phongcl_kernel_files_arg "${PHONGCL_KERNEL_FILES}")
add_custom_command(
    OUTPUT ${PHONGCL_EMBEDDED_KERNELS}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${PHONGCL_EMBEDDED_KERNELS}
            "-DKERNEL_FILES=${_phongcl_kernel_files_arg}" -P ${CMAKE_SOURCE_DIR}/cmake/embed_kernels.cmake
    DEPENDS ${PHONGCL_KERNEL_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed_kernels.cmake
    COMMENT "Embedding OpenCL kernels"
    VERBATIM)

######## The engine library: scene → geometry → G-buffer → shading → image
add_library(phongcl_core STATIC
    # scene
    # geometry
    # gbuffer
    # shading
    host/shading/shading_inputs.cpp
    host/shading/reference_shader.cpp
    host/shading/kernel_plan.cpp
    host/shading/cl_shader.cpp
    # OpenCL runtime
    host/cl/runtime.cpp
    host/cl/kernel_sources.cpp
    ${PHONGCL_EMBEDDED_KERNELS}
    # image
    # render (the pipeline end to end)
)
target_include_directories(phongcl_core PUBLIC ${CMAKE_SOURCE_DIR}/host ${CMAKE_SOURCE_DIR})
target_compile_definitions(phongcl_core PUBLIC
    CL_HPP_ENABLE_EXCEPTIONS
    CL_TARGET_OPENCL_VERSION=300        # kernels/phongcl_shared.h includes CL/cl_platform.h directly
    CL_HPP_TARGET_OPENCL_VERSION=300
    CL_HPP_MINIMUM_OPENCL_VERSION=200   # Debian's opencl.hpp fails with target 300 and minimum 120
    PHONGCL_KERNEL_SOURCE_DIR="${CMAKE_SOURCE_DIR}/kernels")
target_link_libraries(phongcl_core
    PUBLIC OpenCL::OpenCL OpenCL::HeadersCpp glm::glm OpenImageIO::OpenImageIO
    PRIVATE nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader Threads::Threads phongcl_warnings)

######## The command-line program
add_executable(phongcl host/main.cpp)
target_link_libraries(phongcl PRIVATE phongcl_core phongcl_warnings)
install(TARGETS phongcl)

######## Tests
if(PHONGCL_BUILD_TESTS)
    find_package(Catch2 2 REQUIRED)           # catch2 (2.13)
    include(CTest)
    include(Catch)
    add_executable(phongcl_tests
        tests/test_main.cpp
        tests/shading_test_support.cpp
        tests/shading_conditioning.cpp
        tests/test_shading_conditioning.cpp
        tests/test_shading_inputs.cpp
        tests/test_reference_shader.cpp
        tests/test_shading_hand_values.cpp
        tests/test_kernel_vs_reference.cpp
        tests/test_kernel_robustness.cpp
        tests/test_kernel_specialization.cpp
    )
    target_link_libraries(phongcl_tests PRIVATE phongcl_core phongcl_warnings Catch2::Catch2
        nlohmann_json::nlohmann_json)
    target_compile_definitions(phongcl_tests PRIVATE
        PHONGCL_SCENE_DIR="${CMAKE_SOURCE_DIR}/scenes"
        PHONGCL_CLI="$<TARGET_FILE:phongcl>")
    add_dependencies(phongcl_tests phongcl)
    catch_discover_tests(phongcl_tests)
endif()

######## Benchmarks
if(PHONGCL_BUILD_BENCH)
    add_executable(phongcl_bench_shade bench/bench_shade.cpp)
    target_link_libraries(phongcl_bench_shade PRIVATE phongcl_core phongcl_warnings)
endif()
