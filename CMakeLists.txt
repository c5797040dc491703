cmake_minimum_required(VERSION 3.25)
project(humsynth VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Humanoid skeleton synthesis from motion capture with dual quaternions")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HUMSYNTH_WERROR "Treat compiler warnings on humsynth's own targets as errors (CI sets it)" OFF)
option(HUMSYNTH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HUMSYNTH_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" ON)

# Real captures recorded by others (read-only); tests that need them skip when the folder is absent.
set(HUMSYNTH_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH
    "Folder holding mocap/ and paper/ beside the repository")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(HumsynthTargets)

# Config packages and imported targets only (docs/development.md); all are Debian 12 packages.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(mujoco 2.2 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 REQUIRED)

# One library target per module; the only allowed dependencies are synth <- mjcf_export <- sim <- app
# and report <- app (report draws plots and pages and needs none of the others).
add_subdirectory(synth)
add_subdirectory(mjcf_export)
add_subdirectory(sim)
add_subdirectory(report)
add_subdirectory(app)

# What `cmake --install` puts under the prefix: the libraries, headers, program and CMake package.
include(HumsynthPackage)

if(HUMSYNTH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(HUMSYNTH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
