#pragma once

/// Line plots of quantities over time (tracking error per chain, hinge angles, joint torques) as
/// self-contained SVG.

#include <string>
#include <vector>

namespace humsynth::report {

/// One line: y over x, pairwise. A pair with a NaN or infinite value is a gap (a segment not
/// tracked in that frame): the line stops before it and starts again after it, and a sample alone
/// between two gaps is drawn as a dot.
struct Series {
  std::string name;  ///< legend text; no legend when every series is unnamed
  std::vector<double> x;
  std::vector<double> y;
  std::string colour;  ///< any SVG colour; empty takes the next of the palette
};

/// An axis' words: drawn as "label (unit)", e.g. "time (s)".
struct AxisTitle {
  std::string label;
  std::string unit;
};

struct LinePlot {
  std::string title;
  AxisTitle x;
  AxisTitle y;
  std::vector<Series> series;
  int width = 720;  ///< px
  int height = 320;
};

/// `plot` as one `<svg>` element, without XML declaration so HTML can inline it: axes whose nice
/// ticks (NiceTicks) enclose every finite sample, grid lines, the title, a legend column at the
/// right, one `<path class="series">` per series (with its name as tooltip), and "no data" when
/// nothing is finite. No fonts beyond the generic sans-serif, no scripts, no links. Throws
/// std::invalid_argument when a series' x and y differ in length or the size is below 160 × 120.
std::string LinePlotSvg(const LinePlot& plot);

}  // namespace humsynth::report
