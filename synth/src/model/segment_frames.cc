#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/model/segment_frames.h>

#include <algorithm>

namespace humsynth::synth {

int SegmentTrack::TrackedCount() const {
  return static_cast<int>(std::count(tracked.begin(), tracked.end(), std::uint8_t{1}));
}

const SegmentTrack* SegmentFrames::find(std::string_view name) const {
  for (const SegmentTrack& track : segments) {
    if (track.name == name) return &track;
  }
  return nullptr;
}

Eigen::Matrix3d UpAxisRotation(char up) {
  Eigen::Matrix3d r;
  switch (up) {
    case 'z':
      return Eigen::Matrix3d::Identity();
    case 'y':  // +90° about x: (x, y, z) → (x, −z, y)
      r << 1, 0, 0, 0, 0, -1, 0, 1, 0;
      return r;
    case 'x':  // −90° about y: (x, y, z) → (−z, y, x)
      r << 0, 0, -1, 0, 1, 0, 1, 0, 0;
      return r;
    default:
      throw InputError(std::string("unknown up axis '") + up + "' (expected x, y or z)");
  }
}

}  // namespace humsynth::synth
