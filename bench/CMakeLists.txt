# Google Benchmark programs. Each prints throughput and, at the end, ratios against a baseline
# measured in the same process (this machine is shared and noisy).
function(humsynth_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  humsynth_set_warnings(${name})
endfunction()

humsynth_add_benchmark(kinematics_bench SOURCES kinematics_bench.cc LIBS humsynth::synth)
humsynth_add_benchmark(segment_frames_bench SOURCES segment_frames_bench.cc LIBS humsynth::synth)
humsynth_add_benchmark(marker_ik_bench SOURCES marker_ik_bench.cc LIBS humsynth::synth)
humsynth_add_benchmark(trc_bench SOURCES trc_bench.cc LIBS humsynth::synth)
humsynth_add_benchmark(c3d_bench SOURCES c3d_bench.cc LIBS humsynth::synth)
# The solver experiments rebuild joint_synthesis.cc's Ceres problem, so this one links Ceres too.
humsynth_add_benchmark(synthesis_bench SOURCES synthesis_bench.cc
                       LIBS humsynth::synth Ceres::ceres humsynth_process)

humsynth_add_benchmark(refinement_bench SOURCES refinement_bench.cc LIBS humsynth::synth)

humsynth_add_benchmark(replay_bench SOURCES replay_bench.cc LIBS humsynth::sim)

# The paper's study (Fig. 6, Fig. 7 and its claims) on generated and real captures: a plain program.
add_executable(paper_study paper_study.cc)
target_link_libraries(paper_study PRIVATE humsynth::synth)
target_compile_definitions(paper_study PRIVATE
  HUMSYNTH_DEFAULT_SHARED_DIR="${HUMSYNTH_SHARED_DIR}")
humsynth_set_warnings(paper_study)

# Accuracy against the truth with and without the child offset and reference fit, over seeds.
add_executable(reference_noise_study reference_noise_study.cc)
target_link_libraries(reference_noise_study PRIVATE humsynth::synth)
humsynth_set_warnings(reference_noise_study)

humsynth_add_benchmark(render_bench SOURCES render_bench.cc LIBS humsynth::sim_render)
