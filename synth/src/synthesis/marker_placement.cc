#include <humsynth/synth/synthesis/marker_placement.h>

#include <limits>
#include <string>

namespace humsynth::synth {
namespace {

struct Placement {
  Eigen::Vector3d in_frame = Eigen::Vector3d::Zero();  // in the segment's captured frame
  double spread_m = std::numeric_limits<double>::infinity();
};

// The marker's mean position in the track's frame and the rms spread about it, over the frames
// where both are seen; spread stays infinite when there are none.
Placement Place(const SegmentTrack& track, const WorldMarkers& markers, int marker) {
  Placement out;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double sum_squares = 0.0;
  int n = 0;
  const int frames = std::min<int>(markers.FrameCount(), static_cast<int>(track.pose.size()));
  for (int f = 0; f < frames; ++f) {
    if (!track.tracked[f] || !markers.Visible(f, marker)) continue;
    const Eigen::Vector3d local = track.pose[f].conjugate().transformPoint(markers.position(f, marker));
    sum += local;
    sum_squares += local.squaredNorm();
    ++n;
  }
  if (n == 0) return out;
  out.in_frame = sum / n;
  out.spread_m = std::sqrt(std::max(0.0, sum_squares / n - out.in_frame.squaredNorm()));
  return out;
}

}  // namespace

std::vector<SkeletonMarker> PlaceMarkers(const Skeleton& skeleton, const SegmentFrames& frames) {
  std::vector<SkeletonMarker> out;
  std::vector<std::string> sites;
  for (int m = 0; m < frames.markers.MarkerCount(); ++m) {
    const std::string& label = frames.markers.labels[m];
    const SegmentDef* best_segment = nullptr;
    Placement best;
    for (const SegmentDef& segment : skeleton.segments) {
      const SegmentTrack* track = frames.find(segment.name);
      if (!track || !skeleton.frame_sites.count(segment.name)) continue;
      bool listed = false;
      for (const std::string& l : track->markers) listed = listed || l == label;
      if (!listed) continue;
      const Placement p = Place(*track, frames.markers, m);
      if (p.spread_m < best.spread_m) best = p, best_segment = &segment;
    }
    if (!best_segment) continue;
    SkeletonMarker marker;
    marker.label = label;
    marker.segment = best_segment->name;
    marker.local = skeleton.frame_sites.at(marker.segment).transformPoint(best.in_frame) -
                   skeleton.BodyOrigin(marker.segment);
    marker.site = MarkerSiteName(label, sites);
    sites.push_back(marker.site);
    out.push_back(std::move(marker));
  }
  return out;
}

}  // namespace humsynth::synth
