# report: the plots and the page of report.html, drawn by the program itself: SVG line plots and
# grouped bar charts, base64, and a self-contained HTML page, as pure functions from numbers and
# words to text. It depends on nothing of ours, on purpose: it knows plots, not skeletons, so the
# app turns skeleton.json and tracking.json into series and labels, and the drawing is tested on
# its own (tests/report). Built like the other modules but INTERNAL (not installed): it is the
# program's presentation, not an API the package promises.
humsynth_add_library(report INTERNAL
  SOURCES
    src/bar_chart.cc
    src/base64.cc
    src/html_page.cc
    src/internal/plot_layout.cc
    src/internal/svg_writer.cc
    src/line_plot.cc
    src/nice_ticks.cc
    src/xml_escape.cc
  PRECOMPILE <string> <vector>
)
target_include_directories(humsynth_report PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
