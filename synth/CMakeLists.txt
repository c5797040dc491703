# synth: dual quaternions, joints, capture input, segment frames and the synthesis itself.
# Depends on nothing of ours; Eigen is public (it is in the headers); nlohmann_json and Ceres stay
# private.
# The marker-set files of markersets/ are compiled in, so the program needs no data folder.
file(GLOB humsynth_markerset_files CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/markersets/*.json")
set(HUMSYNTH_EMBEDDED_MARKERSETS "")
foreach(file IN LISTS humsynth_markerset_files)
  file(READ "${file}" content)
  string(APPEND HUMSYNTH_EMBEDDED_MARKERSETS "      R\"humsynth(${content})humsynth\",\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${file}")
endforeach()
configure_file(src/embedded_marker_sets.cc.in
               "${CMAKE_CURRENT_BINARY_DIR}/embedded_marker_sets.cc" @ONLY)

humsynth_add_library(synth
  SOURCES
    src/asf_amc.cc
    src/atomic_file.cc
    src/body_model.cc
    src/convergence_callback.cc
    src/bvh.cc
    src/c3d_reader.cc
    src/c3d_writer.cc
    src/csv_reader.cc
    "${CMAKE_CURRENT_BINARY_DIR}/embedded_marker_sets.cc"
    src/error_metric.cc
    src/example_chains.cc
    src/heap.cc
    src/joint_estimate.cc
    src/joint_ik.cc
    src/joint_models.cc
    src/joint_observability.cc
    src/joint_residual.cc
    src/joint_synthesis.cc
    src/reference_pose.cc
    src/marker_capture.cc
    src/marker_capture_reader.cc
    src/marker_set.cc
    src/performer.cc
    src/performer_files.cc
    src/projected_samples_cost.cc
    src/sample_block_cost.cc
    src/segment_fit.cc
    src/segments_csv_reader.cc
    src/skeleton.cc
    src/skeleton_comparison.cc
    src/skeleton_synthesis.cc
    src/trajectory.cc
    src/trajectory_reader.cc
    src/two_marker_segments.cc
    src/segment_frames.cc
    src/topology_comparison.cc
    src/trc.cc
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS nlohmann_json::nlohmann_json Ceres::ceres
)
