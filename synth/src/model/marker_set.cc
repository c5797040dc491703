#include <humsynth/synth/model/marker_set.h>

#include <algorithm>

namespace humsynth::synth {

const std::vector<std::string>* MarkerSet::find(const std::string& segment) const {
  for (const auto& [name, labels] : segments) {
    if (name == segment) return &labels;
  }
  return nullptr;
}

std::vector<std::string> MarkerSet::AllLabels() const {
  std::vector<std::string> all;
  for (const auto& [name, labels] : segments) {
    for (const std::string& label : labels) {
      if (std::find(all.begin(), all.end(), label) == all.end()) all.push_back(label);
    }
  }
  return all;
}

}  // namespace humsynth::synth
