# The command-line program: parses options and calls the libraries; only main catches.
add_executable(humsynth main.cc generate_command.cc inspect_command.cc render_command.cc
  replay_command.cc self_check.cc synth_command.cc)
target_link_libraries(humsynth PRIVATE humsynth::sim CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(humsynth PRIVATE HUMSYNTH_VERSION="${PROJECT_VERSION}")
humsynth_set_warnings(humsynth)
# report.html's plots and page (report/ needs none of the other libraries).
target_link_libraries(humsynth PRIVATE humsynth::report)
# `humsynth render`: the report's pictures, drawn headless (links EGL through sim_render).
target_link_libraries(humsynth PRIVATE humsynth::sim_render)
