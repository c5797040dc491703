# synth: dual quaternions, joints, capture input, segment frames and the synthesis itself.
# Depends on nothing of ours; Eigen is public (it is in the headers); nlohmann_json and Ceres stay
# private.
humsynth_add_library(synth
  SOURCES
    src/atomic_file.cc
    src/body_model.cc
    src/bvh.cc
    src/c3d_reader.cc
    src/c3d_writer.cc
    src/error_metric.cc
    src/example_chains.cc
    src/joint_models.cc
    src/marker_capture.cc
    src/marker_capture_reader.cc
    src/marker_set.cc
    src/performer.cc
    src/performer_files.cc
    src/segment_fit.cc
    src/skeleton.cc
    src/trajectory.cc
    src/two_marker_segments.cc
    src/segment_frames.cc
    src/trc.cc
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS nlohmann_json::nlohmann_json
)
