# The command-line program: parses options and calls the libraries; only main catches.
# The commands themselves are a static library of the program's own (not installed), so the tests
# can drive the batch plan, the staging folder and the report without a child process.
add_library(humsynth_commands STATIC batch_command.cc batch_index.cc child_jobs.cc
  command_options.cc demo_command.cc generate_command.cc inspect_command.cc render_command.cc
  replay_command.cc run_command.cc run_report.cc run_summary.cc self_check.cc staging_folder.cc
  synth_command.cc)
target_include_directories(humsynth_commands PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
# report.html's plots and page (report/ needs none of the other libraries).
target_link_libraries(humsynth_commands
  PUBLIC humsynth::sim humsynth::report CLI11::CLI11 nlohmann_json::nlohmann_json)
humsynth_set_warnings(humsynth_commands)
# `humsynth render` and report.html's pictures, drawn headless (links EGL through sim_render).
target_link_libraries(humsynth_commands PUBLIC humsynth::sim_render)

# How a process that synthesizes sets up the C library (the heap), shared with the benchmarks.
add_library(humsynth_process STATIC heap.cc)
target_include_directories(humsynth_process PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
humsynth_set_warnings(humsynth_process)

add_executable(humsynth main.cc)
target_link_libraries(humsynth PRIVATE humsynth_commands humsynth_process)
target_compile_definitions(humsynth PRIVATE HUMSYNTH_VERSION="${PROJECT_VERSION}")
humsynth_set_warnings(humsynth)
