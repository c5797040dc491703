# synth: dual quaternions, joints, capture input, segment frames and the synthesis itself.
# Depends on nothing of ours; Eigen is public (it is in the headers), Ceres stays private.
humsynth_add_library(synth
  SOURCES
    src/error_metric.cc
    src/example_chains.cc
    src/joint_models.cc
  PUBLIC_LIBS Eigen3::Eigen
)
