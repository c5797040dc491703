#include <humsynth/synth/model/world_markers.h>

namespace humsynth::synth {

int WorldMarkers::find(std::string_view label) const {
  for (std::size_t k = 0; k < labels.size(); ++k) {
    if (labels[k] == label) return static_cast<int>(k);
  }
  return -1;
}

}  // namespace humsynth::synth
