# mjcf_export: skeletons to MuJoCo MJCF. tinyxml2 is an implementation detail (PRIVATE).
humsynth_add_library(mjcf_export
  SOURCES
    src/chain_mjcf.cc
  PUBLIC_LIBS humsynth::synth
  PRIVATE_LIBS tinyxml2::tinyxml2
)
