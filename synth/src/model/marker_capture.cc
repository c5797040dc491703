#include <humsynth/synth/model/marker_capture.h>

namespace humsynth::synth {

std::string_view MarkerLabel(std::string_view label) {
  const std::size_t colon = label.rfind(':');
  return colon == std::string_view::npos ? label : label.substr(colon + 1);
}

int MarkerCapture::MarkerIndex(std::string_view label) const {
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (types[i] == PointType::kMarker && MarkerLabel(labels[i]) == label) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

}  // namespace humsynth::synth
