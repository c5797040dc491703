#pragma once

/// A marker set (`humsynth.markerset/1` in docs/file-formats.md): which marker labels move with
/// each segment. Plain data, so framing needs no marker-set file reader; the built-in sets, the
/// file reader and the automatic choice are capture's (capture/marker_set.h).

#include <string>
#include <utility>
#include <vector>

namespace humsynth::synth {

struct MarkerSet {
  std::string name;
  /// (segment, labels) in Segments() order; a label may serve two segments.
  std::vector<std::pair<std::string, std::vector<std::string>>> segments;

  /// The labels of `segment`, or nullptr.
  const std::vector<std::string>* find(const std::string& segment) const;
  /// Every label once, in first-use order.
  std::vector<std::string> AllLabels() const;
};

}  // namespace humsynth::synth
