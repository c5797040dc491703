# The installed package: `cmake --install` puts the three libraries, their public
# headers, the humsynth program and a relocatable humsynthConfig.cmake under the prefix, so another
# CMake project can find_package(humsynth) and link humsynth::synth, humsynth::mjcf_export and
# humsynth::sim. The libraries and headers are registered where they are made, in
# humsynth_add_library; this file adds the program and the package files. tests/package/ builds a
# consumer against an installed copy.

include(CMakePackageConfigHelpers)

set(HUMSYNTH_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/humsynth" CACHE STRING
    "Where humsynthConfig.cmake is installed, relative to the prefix")

install(TARGETS humsynth RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Static archives (the default) need their private dependencies found by the consumer too; shared
# libraries need a run path so the installed program and libraries find each other wherever the
# prefix is moved.
set(HUMSYNTH_PACKAGE_STATIC FALSE)
foreach(module synth mjcf_export sim)
  get_target_property(type humsynth_${module} TYPE)
  if(type STREQUAL "STATIC_LIBRARY")
    set(HUMSYNTH_PACKAGE_STATIC TRUE)
  else()
    set_target_properties(humsynth_${module} PROPERTIES INSTALL_RPATH "$ORIGIN")
  endif()
endforeach()
if(NOT HUMSYNTH_PACKAGE_STATIC)
  file(RELATIVE_PATH bin_to_lib "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${CMAKE_INSTALL_LIBDIR}")
  set_target_properties(humsynth PROPERTIES INSTALL_RPATH "$ORIGIN/${bin_to_lib}")
endif()

install(EXPORT humsynthTargets
  NAMESPACE humsynth::
  FILE humsynthTargets.cmake
  DESTINATION ${HUMSYNTH_INSTALL_CMAKEDIR})

configure_package_config_file(cmake/humsynthConfig.cmake.in
  "${PROJECT_BINARY_DIR}/humsynthConfig.cmake"
  INSTALL_DESTINATION ${HUMSYNTH_INSTALL_CMAKEDIR})
# Before 1.0 a minor version may change the API, so only the same minor version is compatible.
write_basic_package_version_file("${PROJECT_BINARY_DIR}/humsynthConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES
    "${PROJECT_BINARY_DIR}/humsynthConfig.cmake"
    "${PROJECT_BINARY_DIR}/humsynthConfigVersion.cmake"
  DESTINATION ${HUMSYNTH_INSTALL_CMAKEDIR})
