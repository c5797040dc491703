# The installed package as another project sees it; run by ctest as `cmake -P` (see
# CMakeLists.txt beside this file). Installs the build into a fresh prefix, checks what landed
# there, then configures, builds and runs consumer/ against that prefix alone, with the compiler
# and flags of the build under test (so the sanitizer build links its instrumented archives).
cmake_minimum_required(VERSION 3.25)

foreach(var HUMSYNTH_BUILD_DIR HUMSYNTH_SOURCE_DIR CONSUMER_SOURCE_DIR WORK_DIR GENERATOR
            CXX_COMPILER HUMSYNTH_VERSION)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "build_consumer.cmake: -D${var}=... is required")
  endif()
endforeach()

set(prefix "${WORK_DIR}/prefix")
set(consumer_build "${WORK_DIR}/consumer-build")
# Fresh every run: a file a previous run installed must not stand in for one this build no longer
# installs.
file(REMOVE_RECURSE "${WORK_DIR}")

function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE output
                  ERROR_VARIABLE output)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${step} failed (${status}):\n${output}")
  endif()
  set(output "${output}" PARENT_SCOPE)
endfunction()

set(config_args "")
if(CONFIG)
  set(config_args --config "${CONFIG}")
endif()
run("cmake --install" "${CMAKE_COMMAND}" --install "${HUMSYNTH_BUILD_DIR}" --prefix "${prefix}"
    ${config_args})

# What a user of the package needs is there, and nothing of the build's insides.
foreach(file
    include/humsynth/synth/math/dual_quaternion.h include/humsynth/mjcf_export/chain_mjcf.h
    include/humsynth/sim/mujoco_model.h bin/humsynth)
  if(NOT EXISTS "${prefix}/${file}")
    message(FATAL_ERROR "not installed: ${file}")
  endif()
endforeach()
file(GLOB_RECURSE config_files "${prefix}/*humsynthConfig.cmake")
file(GLOB_RECURSE version_files "${prefix}/*humsynthConfigVersion.cmake")
if(NOT config_files OR NOT version_files)
  message(FATAL_ERROR "humsynthConfig.cmake or humsynthConfigVersion.cmake not installed")
endif()
file(GLOB_RECURSE leaked RELATIVE "${prefix}" "${prefix}/*")
list(FILTER leaked INCLUDE REGEX "(^|/)internal/|\\.(cc|in)$")
if(leaked)
  message(FATAL_ERROR "installed but private (internal headers, sources, generated files):\n"
                      "${leaked}")
endif()
# A relocatable package names no path of the machine that built it.
file(GLOB_RECURSE cmake_files "${prefix}/*.cmake")
foreach(file IN LISTS cmake_files)
  file(READ "${file}" text)
  foreach(tree "${HUMSYNTH_SOURCE_DIR}" "${HUMSYNTH_BUILD_DIR}")
    string(FIND "${text}" "${tree}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "${file} names ${tree}: the package would not survive being moved")
    endif()
  endforeach()
endforeach()

run("installed humsynth --version" "${prefix}/bin/humsynth" --version)
if(NOT output STREQUAL "humsynth ${HUMSYNTH_VERSION}\n")
  message(FATAL_ERROR "installed humsynth --version printed '${output}'")
endif()

string(REPLACE "|" ";" prefix_path "${PREFIX_PATH}")
run("configure the consumer" "${CMAKE_COMMAND}" -S "${CONSUMER_SOURCE_DIR}" -B "${consumer_build}"
    -G "${GENERATOR}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_BUILD_TYPE=${CONFIG}"
    "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${EXE_LINKER_FLAGS}"
    "-DCMAKE_PREFIX_PATH=${prefix};${prefix_path}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
file(STRINGS "${consumer_build}/CMakeCache.txt" found REGEX "^humsynth_DIR:")
string(FIND "${found}" "${prefix}/" at)
if(NOT at GREATER -1)
  message(FATAL_ERROR "the consumer found humsynth elsewhere than the test prefix: ${found}")
endif()
run("build the consumer" "${CMAKE_COMMAND}" --build "${consumer_build}")
run("run the consumer" "${consumer_build}/humsynth_consumer")
message(STATUS "consumer against ${prefix}:\n${output}")
