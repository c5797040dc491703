# The command-line program: parses options and calls the libraries; only main catches.
add_executable(humsynth main.cc batch_command.cc batch_index.cc child_jobs.cc command_options.cc
  demo_command.cc generate_command.cc inspect_command.cc replay_command.cc run_command.cc
  run_report.cc run_summary.cc self_check.cc staging_folder.cc synth_command.cc)
target_link_libraries(humsynth PRIVATE humsynth::sim CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(humsynth PRIVATE HUMSYNTH_VERSION="${PROJECT_VERSION}")
humsynth_set_warnings(humsynth)
# report.html's plots and page (report/ needs none of the other libraries).
target_link_libraries(humsynth PRIVATE humsynth::report)
