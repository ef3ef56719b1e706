cmake_minimum_required(VERSION 3.16)
project(zncc_depth LANGUAGES CXX)

# Self-supervised monocular depth learning and confidence estimation
# (Chen, Tang, John): cost functors, per-image optimisation, trainer, experiments.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ZDEPTH_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(ZDEPTH_NATIVE "Tune for the build machine (-march=native); CI builds and runs on one machine" ON)
option(ZDEPTH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ZDEPTH_BUILD_BENCHMARKS "Build the Google Benchmark drivers" ON)

find_package(Ceres 2.1 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d ximgproc)
find_package(gflags REQUIRED)
find_package(glog REQUIRED)
# JSON result files, read and written (src/io/json_reader.h, src/io/json_writer.h):
# Debian's header-only nlohmann-json3-dev.
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# Data-parallel training under mpirun (issue 14): on when an MPI is found (Debian's
# libopenmpi-dev); without it the same programs build and train as one process.
find_package(MPI COMPONENTS CXX QUIET)
option(ZDEPTH_MPI "Data-parallel training with MPI (src/distributed/)" ${MPI_CXX_FOUND})
if(ZDEPTH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "ZDEPTH_MPI=ON but no MPI was found: install libopenmpi-dev (scripts/setup.sh)")
endif()
message(STATUS "ZDEPTH_MPI: ${ZDEPTH_MPI}")

add_compile_options(-Wall -Wextra)
if(ZDEPTH_NATIVE)
  add_compile_options(-march=native)
endif()
if(ZDEPTH_SANITIZE)
  # -O1 keeps the sanitised suite fast enough for CI; the checks do not need -O3.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -O1 -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# Core library: image types, sampler, patch statistics, I/O, trainer. Every .cpp under
# src/ belongs to it, so a new concept is a new file and no list needs editing.
file(GLOB_RECURSE ZDEPTH_CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
add_library(zdepth_core STATIC ${ZDEPTH_CORE_SOURCES})
target_include_directories(zdepth_core PUBLIC ${PROJECT_SOURCE_DIR})
# The channel-blocked convolution a second time, on blocks of 16 channels (__m512;
# src/nn/conv_blocked_vector.h): its own namespaces (blocked16, lanes16), so both widths link
# into one library. Without AVX-512F its passes are stubs that say they are not available.
add_library(zdepth_blocked16 OBJECT
  src/nn/conv_blocked_layout.cpp src/nn/conv_blocked_direct.cpp src/nn/conv_winograd.cpp
  src/nn/conv_subkernels.cpp src/nn/conv_upsampled_fused.cpp)
target_include_directories(zdepth_blocked16 PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(zdepth_blocked16 PRIVATE ZDEPTH_BLOCK_LANES=16)
target_link_libraries(zdepth_blocked16 PRIVATE OpenMP::OpenMP_CXX)
target_sources(zdepth_core PRIVATE $<TARGET_OBJECTS:zdepth_blocked16>)
# Debian's libceres is built for baseline x86-64, where Eigen allocates with plain
# malloc (16-byte aligned). With -march=native (AVX-512) or ASan our Eigen would switch
# to its own aligned allocator and free Ceres-allocated matrices (e.g. GradientChecker's
# ProbeResults) with the wrong deallocator; pinning both keeps the two ABI-compatible.
target_compile_definitions(zdepth_core PUBLIC EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MALLOC_ALREADY_ALIGNED=1)
# nlohmann_json is PUBLIC because src/io/json_reader.h and json_writer.h include it: every
# experiment, test and benchmark linking zdepth_core (through zdepth_costs) gets it too.
target_link_libraries(zdepth_core PUBLIC
  Ceres::ceres Eigen3::Eigen ${OpenCV_LIBS} gflags glog::glog OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
if(ZDEPTH_MPI)
  target_compile_definitions(zdepth_core PUBLIC ZDEPTH_HAVE_MPI=1)
  target_link_libraries(zdepth_core PUBLIC MPI::MPI_CXX)
endif()

# The auto-differentiated Ceres cost functors are header-only.
add_library(zdepth_costs INTERFACE)
target_link_libraries(zdepth_costs INTERFACE zdepth_core)

# zdepth_add_experiment(<name> <sources...>) builds build/experiments/<name>.
function(zdepth_add_experiment name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE zdepth_costs)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/experiments)
endfunction()

# Each experiment is a folder experiments/<name>/ with its own CMakeLists.txt.
file(GLOB ZDEPTH_EXPERIMENT_LISTS CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/experiments/*/CMakeLists.txt)
# Their CMake build trees live under build/experiment_targets/, so that
# build/experiments/<name> can be the binary itself rather than a directory.
foreach(list_file ${ZDEPTH_EXPERIMENT_LISTS})
  get_filename_component(dir ${list_file} DIRECTORY)
  get_filename_component(name ${dir} NAME)
  add_subdirectory(${dir} ${CMAKE_BINARY_DIR}/experiment_targets/${name})
endforeach()

if(ZDEPTH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(ZDEPTH_BUILD_BENCHMARKS AND EXISTS ${PROJECT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
endif()
