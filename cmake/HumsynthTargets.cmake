# Helpers shared by every humsynth target: warnings on our own code only, one way to add a library
# (built, aliased and installed alike) and one way to add a test.

include(GNUInstallDirs)

# Warnings go on our targets, never globally, so third-party headers stay quiet.
function(humsynth_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(HUMSYNTH_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# Precompiled headers: Eigen and GoogleTest take seconds to parse in each of ~130 files, twice in
# CI (release and sanitizers) on two cores; parsed once per target instead. A target that does
# not see Eigen (report) names its own with PRECOMPILE. CMAKE_DISABLE_PRECOMPILE_HEADERS=ON turns
# it off.
set(HUMSYNTH_COMMON_HEADERS <Eigen/Core> <Eigen/Geometry> <string> <vector>)

# humsynth_add_library(<module> [INTERNAL] SOURCES ... PUBLIC_LIBS ... PRIVATE_LIBS ...
#                      [PRECOMPILE <header>...])
# Creates humsynth_<module> with the alias humsynth::<module>; public headers live in
# <module>/include/humsynth/<module>/. Unless INTERNAL, the library and every header under that
# include folder go into the installed package (cmake/HumsynthPackage.cmake), exported as
# humsynth::<module> — the same name inside this build and in a project that calls
# find_package(humsynth), so code and CMake move between the two unchanged.
function(humsynth_add_library module)
  cmake_parse_arguments(ARG "INTERNAL" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS;PRECOMPILE" ${ARGN})
  if(NOT ARG_PRECOMPILE)
    set(ARG_PRECOMPILE ${HUMSYNTH_COMMON_HEADERS})
  endif()
  set(target humsynth_${module})
  add_library(${target} ${ARG_SOURCES})
  add_library(humsynth::${module} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${module})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # The public headers use C++17 (string_view, optional), so a consumer needs it too.
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
  humsynth_set_warnings(${target})
  target_precompile_headers(${target} PRIVATE ${ARG_PRECOMPILE})
  if(NOT ARG_INTERNAL)
    install(TARGETS ${target} EXPORT humsynthTargets
      ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
      LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
      RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endfunction()

# humsynth_add_test(<name> SOURCES ... LIBS ... [PRECOMPILE <header>...])
# Links gmock_main and registers every TEST with CTest; the test's working directory is the build
# folder of the test so nothing lands in the source tree.
function(humsynth_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;PRECOMPILE" ${ARGN})
  if(NOT ARG_PRECOMPILE)
    set(ARG_PRECOMPILE ${HUMSYNTH_COMMON_HEADERS})
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gmock_main)
  humsynth_set_warnings(${name})
  target_precompile_headers(${name} PRIVATE ${ARG_PRECOMPILE} <gmock/gmock.h> <gtest/gtest.h>)
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "HUMSYNTH_SHARED_DIR=${HUMSYNTH_SHARED_DIR}")
endfunction()
