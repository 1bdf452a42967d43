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
# AddressSanitizer and UBSan over every target, in a build folder of its own (build-asan; see
# docs/robustness.md, "Sanitizers"). -fno-sanitize-recover=undefined makes an undefined-behaviour
# report abort, so it fails its test instead of scrolling past; ASan stops at its first report
# anyway. Frame pointers and -g give the reports whole stacks with lines. _GLIBCXX_ASSERTIONS
# checks every index of the standard containers against their size: ASan sees only what
# lies past their storage, not an element past size() that is still within capacity().
option(PHONGCL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(PHONGCL_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                        -fno-omit-frame-pointer -g -D_GLIBCXX_ASSERTIONS)
    add_link_options(-fsanitize=address,undefined)
endif()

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
find_package(Threads REQUIRED)
# MPI (libopenmpi-dev, openmpi-bin): `mpirun -n R phongcl render ...` splits a frame's rows or a
# sequence's frames across ranks (docs/distributed.md). On when CMake finds it; without it the
# program builds and runs as one process, exactly as before.
set(MPI_CXX_SKIP_MPICXX ON)  # the C API only: Open MPI's C++ bindings are deprecated
find_package(MPI COMPONENTS CXX)
option(PHONGCL_MPI "Split frames and sequences across the ranks of an MPI job (needs MPI)" ${MPI_CXX_FOUND})
if(PHONGCL_MPI AND NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "PHONGCL_MPI is ON but CMake found no MPI: install libopenmpi-dev openmpi-bin "
                        "(scripts/install-deps.sh) or configure with -DPHONGCL_MPI=OFF")
endif()

######## Warnings, for every target of ours
add_library(phongcl_warnings INTERFACE)
target_compile_options(phongcl_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)

######## Kernels, embedded in the binary at build time
set(PHONGCL_KERNEL_FILES
    ${CMAKE_SOURCE_DIR}/kernels/phongcl_shared.h
    ${CMAKE_SOURCE_DIR}/kernels/lanes.cl
    ${CMAKE_SOURCE_DIR}/kernels/bench_ceilings.cl
    ${CMAKE_SOURCE_DIR}/kernels/shade_phong.cl
    ${CMAKE_SOURCE_DIR}/kernels/shade_per_pixel.cl
    ${CMAKE_SOURCE_DIR}/kernels/pack_half_gbuffer.cl
    ${CMAKE_SOURCE_DIR}/kernels/bound_tile_lights.cl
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

######## The engine library: scene → geometry → G-buffer → shading → image → render
# (tests/test_stage_layering.cpp fails the build's tests when a folder includes a later stage)
add_library(phongcl_core STATIC
    # support (what every stage may use)
    host/support/worker_pool.cpp
    host/support/checked_file_output.cpp
    # scene
    host/scene/json_fields.cpp
    host/scene/scene_loader.cpp
    host/scene/camera_matrices.cpp
    host/scene/animation_reader.cpp
    host/scene/animation.cpp
    host/scene/obj_loader.cpp
    host/input_file.cpp
    host/temp_files.cpp
    # geometry
    host/geometry/transforms.cpp
    host/geometry/vertex_normals.cpp
    host/geometry/normal_cap_sums.cpp
    host/geometry/primitives.cpp
    host/geometry/sphere_tessellation.cpp
    host/geometry/scene_meshes.cpp
    host/geometry/material_table.cpp
    host/geometry/view_geometry.cpp
    host/geometry/clipping.cpp
    # gbuffer (rasterization into it)
    host/gbuffer/rasterizer.cpp
    host/gbuffer/shading_points.cpp
    host/gbuffer/gbuffer_exr.cpp
    host/gbuffer/gbuffer_materials.cpp
    # shading
    host/shading/shading_inputs.cpp
    host/shading/reference_shader.cpp
    host/shading/kernel_variants.cpp
    host/shading/kernel_plan.cpp
    host/shading/light_bounds.cpp
    host/shading/light_culling.cpp
    host/shading/culling_outlook.cpp
    host/shading/band_counts.cpp
    host/shading/cl_light_bounder.cpp
    host/shading/power_approximation.cpp
    host/shading/cl_shader.cpp
    host/shading/half_gbuffer_packer.cpp
    # OpenCL runtime
    host/cl/runtime.cpp
    host/cl/kernel_sources.cpp
    ${PHONGCL_EMBEDDED_KERNELS}
    # image
    host/image/image_io.cpp
    host/image/image_compare.cpp
    host/image/frame_pattern.cpp
    host/image/background_image_writer.cpp
    # render (the pipeline end to end)
    host/render/frame_pipeline.cpp
    host/render/renderer.cpp
    host/render/frame_sequence.cpp
    host/render/band_split.cpp
    # command line: the parser, and the checks render and shade make of what it parsed
    host/cli/cli.cpp
    host/cli/render_settings.cpp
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
    PRIVATE nlohmann_json::nlohmann_json Threads::Threads phongcl_warnings)

######## Distributed rendering: the ranks of an MPI job (only with MPI)
if(PHONGCL_MPI)
    add_library(phongcl_distributed STATIC host/distributed/mpi_job.cpp)
    target_link_libraries(phongcl_distributed PUBLIC phongcl_core MPI::MPI_CXX PRIVATE phongcl_warnings)
endif()

######## The command-line program: main.cpp dispatches to one file per subcommand (host/cli/)
add_executable(phongcl
    host/main.cpp
    host/cli/error_report.cpp
    host/cli/render_command.cpp
    host/cli/shade_command.cpp
    host/cli/info_command.cpp
    host/cli/compare_command.cpp
)
target_link_libraries(phongcl PRIVATE phongcl_core phongcl_warnings)
if(PHONGCL_MPI)
    # The same subcommands as the ranks of an MPI job.
    target_sources(phongcl PRIVATE
        host/cli/mpi_rank.cpp
        host/cli/mpi_render_command.cpp
        host/cli/mpi_shade_command.cpp
        host/cli/rank_steps.cpp
        host/cli/rank_timings.cpp
    )
    target_link_libraries(phongcl PRIVATE phongcl_distributed)
    target_compile_definitions(phongcl PRIVATE PHONGCL_MPI=1)
endif()
install(TARGETS phongcl)

######## Tests
if(PHONGCL_BUILD_TESTS)
    find_package(Catch2 2 REQUIRED)           # catch2 (2.13)
    include(CTest)
    include(Catch)
    add_executable(phongcl_tests
        tests/test_main.cpp
        tests/test_stage_layering.cpp
        tests/test_cli.cpp
        tests/test_cli_robustness.cpp
        tests/test_image_io.cpp
        tests/test_render.cpp
        tests/test_frame_sequence.cpp
        tests/test_frame_sequence_cli.cpp
        tests/test_band_split.cpp
        tests/test_scene.cpp
        tests/test_scene_robustness.cpp
        tests/test_obj_loader.cpp
        tests/test_obj_robustness.cpp
        tests/test_transforms.cpp
        tests/test_vertex_normals.cpp
        tests/test_normal_cap_sums.cpp
        tests/test_primitives.cpp
        tests/test_scene_meshes.cpp
        tests/test_clipping.cpp
        tests/test_raster_coverage.cpp
        tests/test_raster_interpolation.cpp
        tests/test_depth_test.cpp
        tests/test_worker_pool.cpp
        tests/test_shading_points.cpp
        tests/test_gbuffer_exr.cpp
        tests/test_gbuffer_robustness.cpp
        tests/test_gbuffer_materials.cpp
        tests/test_gbuffer_planes.cpp
        tests/test_back_materials.cpp
        tests/test_image_formats.cpp
        tests/shading_test_support.cpp
        tests/shading_conditioning.cpp
        tests/test_shading_conditioning.cpp
        tests/test_shading_inputs.cpp
        tests/test_reference_shader.cpp
        tests/test_shading_hand_values.cpp
        tests/test_kernel_vs_reference.cpp
        tests/test_kernel_robustness.cpp
        tests/test_half_gbuffer.cpp
        tests/test_kernel_specialization.cpp
        tests/test_kernel_rewrites.cpp
        tests/test_light_culling.cpp
        tests/test_clamp_shortcut.cpp
        tests/test_cl_light_bounder.cpp
        tests/test_culling_outlook.cpp
        tests/test_approximate_kernels.cpp
        tests/test_lecture_scenes.cpp
        tests/test_gallery_scenes.cpp
    )
    target_link_libraries(phongcl_tests PRIVATE phongcl_core phongcl_warnings Catch2::Catch2
        nlohmann_json::nlohmann_json)
    target_compile_definitions(phongcl_tests PRIVATE
        PHONGCL_SCENE_DIR="${CMAKE_SOURCE_DIR}/scenes"
        PHONGCL_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data"
        PHONGCL_HOST_DIR="${CMAKE_SOURCE_DIR}/host"
        PHONGCL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
        PHONGCL_CLI="$<TARGET_FILE:phongcl>")
    add_dependencies(phongcl_tests phongcl)
    # The MPI jobs' tests: mpirun with 1, 2 and 3 ranks on this machine (tests/test_mpi.cpp).
    if(PHONGCL_MPI)
        target_sources(phongcl_tests PRIVATE tests/test_mpi.cpp)
        target_compile_definitions(phongcl_tests PRIVATE PHONGCL_MPIEXEC="${MPIEXEC_EXECUTABLE}")
    endif()
    # The soak: a short run among the tests (tests/test_soak.cpp), the long one as its own
    # program, phongcl_soak (scripts/soak.sh), on the same code.
    add_library(phongcl_soak_support STATIC tests/soak.cpp)
    target_link_libraries(phongcl_soak_support PUBLIC phongcl_core PRIVATE phongcl_warnings)
    target_compile_definitions(phongcl_soak_support PRIVATE PHONGCL_SCENE_DIR="${CMAKE_SOURCE_DIR}/scenes")
    add_executable(phongcl_soak tests/soak_main.cpp)
    target_link_libraries(phongcl_soak PRIVATE phongcl_soak_support phongcl_warnings)
    target_compile_definitions(phongcl_soak PRIVATE PHONGCL_CLI="$<TARGET_FILE:phongcl>")
    add_dependencies(phongcl_soak phongcl)
    target_sources(phongcl_tests PRIVATE tests/test_soak.cpp)
    target_link_libraries(phongcl_tests PRIVATE phongcl_soak_support)
    # CTest's entries are made at the end of this file, once every test source is listed.
endif()

######## Benchmarks
if(PHONGCL_BUILD_BENCH)
    # What the benchmark programs and their tests share: ceilings, peers, statistics, output.
    add_library(phongcl_bench_support STATIC
        bench/accuracy.cpp
        bench/ceilings.cpp
        bench/cpp_loop_shader.cpp
        bench/csv_writer.cpp
        bench/machine.cpp
        bench/measurement.cpp
        bench/progress.cpp
        bench/statistics.cpp
        bench/synthetic.cpp
    )
    target_include_directories(phongcl_bench_support PUBLIC ${CMAKE_SOURCE_DIR})
    target_link_libraries(phongcl_bench_support PUBLIC phongcl_core Threads::Threads PRIVATE phongcl_warnings)
    # The C++ peer is compiled as a user who wants speed would compile it; only this library
    # gets -march=native, so the engine itself stays portable. -fno-math-errno changes no
    # result (only whether sqrt/pow set errno) but lets GCC vectorize loops holding a sqrt.
    target_compile_options(phongcl_bench_support PRIVATE -O3 -march=native -fno-math-errno)

    # The benchmark program's own parts: options, methods, scenes, the runner. Not -march=native:
    # only the C++ peer is compiled as its user would compile it.
    add_library(phongcl_bench_harness STATIC
        bench/bench_methods.cpp
        bench/bench_options.cpp
        bench/bench_runner.cpp
        bench/bench_scenes.cpp
        bench/many_lights.cpp
        bench/frames.cpp
        bench/pixel_sample.cpp
        bench/stability.cpp
        bench/stability_cases.cpp
        bench/thread_child.cpp
    )
    target_link_libraries(phongcl_bench_harness PUBLIC phongcl_bench_support
                          PRIVATE nlohmann_json::nlohmann_json phongcl_warnings)

    # phongcl_bench: the one benchmark program (issue 5); see bench/NOTES.md and the README.
    add_executable(phongcl_bench bench/bench_main.cpp)
    target_link_libraries(phongcl_bench PRIVATE phongcl_bench_harness phongcl_warnings)
    target_compile_definitions(phongcl_bench PRIVATE
        PHONGCL_SCENE_DIR="${CMAKE_SOURCE_DIR}/scenes"
        PHONGCL_PLOT_SCRIPT="${CMAKE_SOURCE_DIR}/bench/plot.py"
        PHONGCL_BENCH_RESULTS_DIR="${CMAKE_SOURCE_DIR}/bench/results"
        PHONGCL_CLI_PATH="$<TARGET_FILE:phongcl>")  # the frame part spawns it
    add_dependencies(phongcl_bench phongcl)

    # phongcl_bench_culling: one culled frame split into its stages (bench/NOTES.md, "Many lights").
    add_executable(phongcl_bench_culling bench/culling_profile_main.cpp)
    target_link_libraries(phongcl_bench_culling PRIVATE phongcl_bench_harness phongcl_warnings)
    target_compile_definitions(phongcl_bench_culling PRIVATE PHONGCL_SCENE_DIR="${CMAKE_SOURCE_DIR}/scenes")

    add_executable(phongcl_bench_ceilings bench/ceilings_main.cpp)
    target_link_libraries(phongcl_bench_ceilings PRIVATE phongcl_bench_support phongcl_warnings)

    # The harness's own tests join the one test program; they need the library above.
    if(PHONGCL_BUILD_TESTS)
        target_sources(phongcl_tests PRIVATE
            tests/test_bench_support.cpp
            tests/test_cpp_loop_shader.cpp
            tests/test_cpp_loop_shader_values.cpp
            tests/test_plot_script.cpp
        )
        target_link_libraries(phongcl_tests PRIVATE phongcl_bench_support)
        target_compile_definitions(phongcl_tests PRIVATE PHONGCL_PLOT_SCRIPT="${CMAKE_SOURCE_DIR}/bench/plot.py")
    endif()
    # The benchmark program's tests, including a --quick run of it, so it never rots.
    if(PHONGCL_BUILD_TESTS)
        target_sources(phongcl_tests PRIVATE tests/test_bench_program.cpp tests/test_stability.cpp)
        target_link_libraries(phongcl_tests PRIVATE phongcl_bench_harness)
        target_compile_definitions(phongcl_tests PRIVATE PHONGCL_BENCH="$<TARGET_FILE:phongcl_bench>")
        add_dependencies(phongcl_tests phongcl_bench)
    endif()
    # The older single-purpose programs: one stage each, on the same support library.
    add_executable(phongcl_bench_raster bench/bench_raster.cpp)
    target_link_libraries(phongcl_bench_raster PRIVATE phongcl_bench_support phongcl_warnings)
    target_compile_definitions(phongcl_bench_raster PRIVATE PHONGCL_SCENE_DIR="${CMAKE_SOURCE_DIR}/scenes")
    add_executable(phongcl_bench_shade bench/bench_shade.cpp)
    target_link_libraries(phongcl_bench_shade PRIVATE phongcl_bench_support phongcl_warnings)
endif()

######## CTest entries: one process per test file, the slow sweeps apart
# Most of the suite's time is PoCL building kernel programs (about 1 s each with an empty
# kernel cache), and the runtime keeps them per process. One CTest entry per test file runs
# that file's test cases in one process, so they build each program once and share it; a
# failure still names its test case (Catch's report) and the entry names the file. One test
# case alone: build/phongcl_tests "its name".
# Test cases tagged [slow] (the long random sweeps, the benchmark's --quick run) are left out
# of those entries and get one CTest entry each, labelled `slow`:
#   ctest --test-dir build -j2 -LE slow    the quick set (the README's command)
#   ctest --test-dir build -j2 -L slow     the slow sweeps (CI runs both)
# COST only orders the start (the longest first, so two jobs finish together); CTest keeps
# the times it measures and orders by those from its second run. Seconds, cold, measured.
set(_phongcl_test_cost_test_shading_hand_values 57)
set(_phongcl_test_cost_test_light_culling 64)
set(_phongcl_test_cost_test_clamp_shortcut 40)
set(_phongcl_test_cost_test_half_gbuffer 47)
set(_phongcl_test_cost_test_approximate_kernels 45)
set(_phongcl_test_cost_test_render 41)
set(_phongcl_test_cost_test_plot_script 40)
set(_phongcl_test_cost_test_kernel_vs_reference 29)
set(_phongcl_test_cost_test_kernel_specialization 27)
set(_phongcl_test_cost_test_bench_program 23)
set(_phongcl_test_cost_test_stability 20)
set(_phongcl_test_cost_test_lecture_scenes 20)
set(_phongcl_test_cost_test_gallery_scenes 19)
set(_phongcl_test_cost_test_mpi 70)
set(_phongcl_test_cost_test_cli_robustness 14)
set(_phongcl_test_cost_test_cli 12)
set(_phongcl_test_cost_test_soak 10)
if(PHONGCL_BUILD_TESTS)
    get_target_property(_phongcl_test_sources phongcl_tests SOURCES)
    foreach(_source IN LISTS _phongcl_test_sources)
        get_filename_component(_stem "${_source}" NAME_WE)
        # Read here, so a test case added or tagged [slow] makes CMake look again.
        set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_source}")
        file(READ "${_source}" _text)
        string(REGEX MATCHALL "(^|\n)TEST_CASE\\(" _cases "${_text}")
        string(REGEX MATCHALL "\\[slow\\]" _slow "${_text}")
        list(LENGTH _cases _case_count)
        list(LENGTH _slow _slow_count)
        if(_case_count EQUAL 0 OR _case_count EQUAL _slow_count)
            continue()  # no test cases, or only slow ones
        endif()
        # --filenames-as-tags tags every test case with its file's name: [#test_cli] for
        # tests/test_cli.cpp. --warn NoTests fails an entry that matches no test case.
        add_test(NAME "tests/${_stem}.cpp"
                 COMMAND phongcl_tests --filenames-as-tags --warn NoTests "[#${_stem}]~[slow]"
                 WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
        if(DEFINED _phongcl_test_cost_${_stem})
            set_tests_properties("tests/${_stem}.cpp" PROPERTIES COST ${_phongcl_test_cost_${_stem}})
        endif()
    endforeach()
    # Under PHONGCL_SANITIZE, LeakSanitizer's reports from inside the OpenCL platform's kernel
    # compiler (PoCL, LLVM, Clang: no frame of ours) are suppressed by this file, which names only
    # those libraries; every entry, and every phongcl a test starts, inherits the variable.
    # intercept_tls_get_addr=0: GCC 12's LeakSanitizer records a bogus range for a dynamically
    # loaded library's thread-local block (0x3c49-0x800004d4b, seen with PoCL's cache in a
    # fresh folder) and crashes scanning it at exit ("Tracer caught signal 11"), after every
    # test passed; without the interception it scans the same threads' static TLS and stacks.
    set(_phongcl_test_environment "")
    if(PHONGCL_SANITIZE)
        set(_phongcl_test_environment ENVIRONMENT
            "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/sanitizers/lsan.supp:print_suppressions=0:intercept_tls_get_addr=0")
        get_property(_phongcl_quick_tests DIRECTORY PROPERTY TESTS)
        set_tests_properties(${_phongcl_quick_tests} PROPERTIES ${_phongcl_test_environment})
    endif()
    catch_discover_tests(phongcl_tests TEST_SPEC "[slow]" PROPERTIES LABELS slow COST 200
                         ${_phongcl_test_environment})
endif()

######## Fuzz targets (libFuzzer, clang only): scripts/run-fuzzers.sh builds and runs them
option(PHONGCL_BUILD_FUZZERS "Build the libFuzzer targets for the input readers (needs clang)" OFF)
if(PHONGCL_BUILD_FUZZERS)
    add_subdirectory(fuzz)
endif()
