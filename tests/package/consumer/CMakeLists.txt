# A project outside humsynth that uses the installed package the way the README says to.
cmake_minimum_required(VERSION 3.25)
project(humsynth_consumer LANGUAGES CXX)

find_package(humsynth 0.1 REQUIRED)

add_executable(humsynth_consumer main.cc)
target_link_libraries(humsynth_consumer PRIVATE
  humsynth::synth humsynth::mjcf_export humsynth::sim)
target_compile_options(humsynth_consumer PRIVATE -Wall -Wextra -Wpedantic)
