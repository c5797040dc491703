# sim: replay in MuJoCo and tracking error. MuJoCo is public: mjModel/mjData appear in the API.
humsynth_add_library(sim
  SOURCES
    src/chain_kinematics.cc
    src/mujoco_model.cc
  PUBLIC_LIBS humsynth::mjcf_export mujoco::mujoco
)
