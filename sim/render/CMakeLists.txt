# sim_render: offscreen pictures of a model (EGL surfaceless on Mesa, PNG by lodepng); headers in
# render/include/humsynth/sim/. Apart from humsynth::sim so programs that never render do not link
# EGL; one GL platform only, since MuJoCo's GL loader takes EGL first when a binary links both EGL
# and OSMesa (MUJOCO_NOTES.md). INTERNAL: not in the installed package, whose consumers would
# otherwise need EGL and lodepng found for them as well.
find_package(OpenGL REQUIRED COMPONENTS EGL)
# Debian's liblodepng-dev ships no CMake config or pkg-config file: an imported target by hand.
find_path(HUMSYNTH_LODEPNG_INCLUDE_DIR lodepng.h REQUIRED)
find_library(HUMSYNTH_LODEPNG_LIBRARY lodepng REQUIRED)
add_library(humsynth_lodepng INTERFACE IMPORTED GLOBAL)
target_include_directories(humsynth_lodepng INTERFACE ${HUMSYNTH_LODEPNG_INCLUDE_DIR})
target_link_libraries(humsynth_lodepng INTERFACE ${HUMSYNTH_LODEPNG_LIBRARY})

humsynth_add_library(sim_render INTERNAL
  SOURCES
    src/egl_context.cc
    src/image.cc
    src/motion_pictures.cc
    src/offscreen_renderer.cc
  PUBLIC_LIBS humsynth::sim
  PRIVATE_LIBS OpenGL::EGL humsynth_lodepng
)
# The pictures pose the avatar exactly as the kinematic replay does, through sim's internals.
target_include_directories(humsynth_sim_render PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
