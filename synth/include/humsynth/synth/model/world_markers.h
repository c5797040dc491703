#pragma once

/// The captured markers in the Z-up world (docs/file-formats.md, "Units, frames, conventions"):
/// what the marker fit solves for and the marker error compares the model with. Only markers a
/// segment's cluster names, each once; points invented during framing (a two-marker segment's
/// virtual joint centre) are never among them.

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace humsynth::synth {

struct WorldMarkers {
  double rate_hz = 0.0;
  std::vector<std::string> labels;  ///< as the marker set names them (no `Subject:` prefix)
  /// Frame-major: positions[frame * labels.size() + marker]. Metres; NaN where missing.
  std::vector<Eigen::Vector3d> positions;

  int MarkerCount() const { return static_cast<int>(labels.size()); }
  int FrameCount() const {
    return labels.empty() ? 0 : static_cast<int>(positions.size() / labels.size());
  }
  const Eigen::Vector3d& position(int frame, int marker) const {
    return positions[static_cast<std::size_t>(frame) * labels.size() + marker];
  }
  Eigen::Vector3d& position(int frame, int marker) {
    return positions[static_cast<std::size_t>(frame) * labels.size() + marker];
  }
  bool Visible(int frame, int marker) const { return !position(frame, marker).hasNaN(); }
  /// Index of `label`, or -1.
  int find(std::string_view label) const;
};

}  // namespace humsynth::synth
