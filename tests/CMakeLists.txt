# Tests mirror the modules. Each links only what its module may see.
add_library(humsynth_test_support INTERFACE)
target_include_directories(humsynth_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(humsynth_test_support INTERFACE humsynth::synth GTest::gtest)
target_compile_definitions(humsynth_test_support INTERFACE
  HUMSYNTH_DEFAULT_SHARED_DIR="${HUMSYNTH_SHARED_DIR}")

humsynth_add_test(synth_test
  SOURCES
    synth/asf_amc_test.cc
    synth/autodiff_test.cc
    synth/bvh_test.cc
    synth/c3d_test.cc
    synth/dual_quaternion_test.cc
    synth/error_metric_test.cc
    synth/joint_estimate_test.cc
    synth/joint_models_test.cc
    synth/joint_observability_test.cc
    synth/joint_synthesis_test.cc
    synth/marker_set_test.cc
    synth/performer_test.cc
    synth/segment_fit_test.cc
    synth/shared_segment_frames_test.cc
    synth/skeleton_synthesis_test.cc
    synth/skeleton_test.cc
    synth/topology_comparison_test.cc
    synth/trc_test.cc
  LIBS humsynth::synth humsynth_test_support Ceres::ceres nlohmann_json::nlohmann_json)

humsynth_add_test(mjcf_export_test
  SOURCES mjcf_export/chain_mjcf_test.cc
  LIBS humsynth::mjcf_export humsynth_test_support tinyxml2::tinyxml2)

humsynth_add_test(sim_test
  SOURCES
    sim/chain_kinematics_test.cc
    sim/mujoco_model_test.cc
  LIBS humsynth::sim humsynth_test_support)

humsynth_add_test(app_test
  SOURCES app/cli_test.cc
  LIBS GTest::gtest)
target_compile_definitions(app_test PRIVATE
  HUMSYNTH_BINARY="$<TARGET_FILE:humsynth>" HUMSYNTH_VERSION="${PROJECT_VERSION}")
add_dependencies(app_test humsynth)

# The installed package: a consumer project built against cmake --install's output.
add_subdirectory(package)

# report draws SVG and HTML; the tests read them back with a real XML parser.
humsynth_add_test(report_test
  SOURCES
    report/bar_chart_test.cc
    report/base64_test.cc
    report/html_page_test.cc
    report/line_plot_test.cc
    report/nice_ticks_test.cc
    report/xml_escape_test.cc
  LIBS humsynth::report tinyxml2::tinyxml2 GTest::gtest)
target_include_directories(report_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
