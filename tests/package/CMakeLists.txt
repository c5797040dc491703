# The installed package, tested as another project would use it: ctest installs
# this build into a prefix under the build folder and builds consumer/ against it with this
# build's compiler and flags (so sanitized archives would get a sanitized consumer). It takes
# 7-25 s in release here, mostly configuring and compiling main.cc.
string(REPLACE ";" "|" prefix_path "${CMAKE_PREFIX_PATH}")  # a list would split the argument
add_test(NAME package_consumer
  COMMAND "${CMAKE_COMMAND}"
    "-DHUMSYNTH_BUILD_DIR=${PROJECT_BINARY_DIR}"
    "-DHUMSYNTH_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "-DHUMSYNTH_VERSION=${PROJECT_VERSION}"
    "-DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer"
    "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test"
    "-DCONFIG=$<CONFIG>"
    "-DGENERATOR=${CMAKE_GENERATOR}"
    "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
    "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
    "-DEXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    "-DPREFIX_PATH=${prefix_path}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/build_consumer.cmake")
set_tests_properties(package_consumer PROPERTIES TIMEOUT 300 LABELS package)
# Under the sanitizer preset the package is the same and the consumer would only re-run code that
# the sanitized unit tests already cover, for 30-70 s of CI's longest step: it is listed there as
# "Not Run (Disabled)" instead.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  set_tests_properties(package_consumer PROPERTIES DISABLED TRUE)
endif()
