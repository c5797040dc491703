#include "internal/tracking_measure.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace humsynth::sim::internal {
namespace {

// rms, 95th percentile and largest of `values` (reordered); zeros when there are none.
struct Spread {
  double rms = 0.0, p95 = 0.0, max = 0.0;
};

Spread SpreadOf(std::vector<double>& values) {
  Spread s;
  if (values.empty()) return s;
  double sum_squares = 0.0;
  for (double v : values) sum_squares += v * v;
  s.rms = std::sqrt(sum_squares / values.size());
  // Nearest rank: the smallest value with at least 95 % of the samples at or below it.
  const std::size_t rank = static_cast<std::size_t>(std::ceil(0.95 * values.size())) - 1;
  std::nth_element(values.begin(), values.begin() + rank, values.end());
  s.p95 = values[rank];
  s.max = *std::max_element(values.begin(), values.end());
  return s;
}

// Accumulates one summary's samples.
struct Pool {
  std::vector<double> position;
  synth::ErrorStatistics rotation, dq;

  void Add(const synth::DisplacementError& e) {
    position.push_back(e.position_m);
    rotation.Add(e.rotation_rad);
    dq.Add(e.dq);
  }

  TrackingSummary Summary() {
    TrackingSummary s;
    s.frames = static_cast<int>(position.size());
    if (position.empty()) return s;
    const Spread spread = SpreadOf(position);
    s.pos_rms_m = spread.rms;
    s.pos_p95_m = spread.p95;
    s.pos_max_m = spread.max;
    s.rot_rms_rad = rotation.Rms();
    s.rot_max_rad = rotation.max();
    s.dq_rms = dq.Rms();
    return s;
  }
};

// Accumulates one marker summary's distances.
struct DistancePool {
  std::vector<double> distances;

  MarkerSummary Summary() {
    MarkerSummary s;
    s.frames = static_cast<int>(distances.size());
    const Spread spread = SpreadOf(distances);
    s.rms_m = spread.rms;
    s.p95_m = spread.p95;
    s.max_m = spread.max;
    return s;
  }
};

void SummariseMarkers(ReplayRun& run) {
  const std::size_t n = run.markers.size();
  if (n == 0) return;
  DistancePool all;
  std::vector<DistancePool> markers(n);
  std::map<std::string, DistancePool> segments;
  for (const MarkerTarget& m : run.markers) segments[m.segment];  // also those never seen
  for (std::size_t i = 0; i < run.marker_errors.size(); ++i) {
    const double d = run.marker_errors[i];
    if (std::isnan(d)) continue;
    all.distances.push_back(d);
    markers[i % n].distances.push_back(d);
    segments[run.markers[i % n].segment].distances.push_back(d);
  }
  run.marker_summary = all.Summary();
  for (std::size_t k = 0; k < n; ++k) run.per_marker[run.markers[k].label] = markers[k].Summary();
  for (auto& [segment, pool] : segments) run.marker_segments[segment] = pool.Summary();
}

}  // namespace

void ReadSitePoses(const ReplayBinding& b, const mjData& data, SitePoses& poses) {
  const mjModel& m = *b.model;
  const std::size_t targets = b.targets.size();
  poses.resize(targets + b.marker_site.size() + 1);
  for (std::size_t k = 0; k < targets; ++k) poses[k] = SitePose(m, data, b.target_site[k]);
  for (std::size_t k = 0; k < b.marker_site.size(); ++k) {
    const mjtNum* p = data.site_xpos + 3 * b.marker_site[k];
    poses[targets + k] = synth::DualQuaterniond::FromTranslation(Eigen::Vector3d(p[0], p[1], p[2]));
  }
  poses.back() = b.pelvis_site >= 0 ? SitePose(m, data, b.pelvis_site) : synth::DualQuaterniond();
}

void InterpolatePoses(const SitePoses& before, const SitePoses& after, double alpha,
                      SitePoses& poses) {
  poses.resize(before.size());
  for (std::size_t k = 0; k < before.size(); ++k) {
    const Eigen::Vector3d p =
        before[k].translation() + alpha * (after[k].translation() - before[k].translation());
    poses[k] = synth::DualQuaterniond::FromRotationTranslation(
        before[k].rotation().slerp(alpha, after[k].rotation()), p);
  }
}

void MeasureFrame(const ReplayBinding& b, const SitePoses& poses, int frame, RootMode root,
                  ReplayRun& run) {
  const double nan = std::nan("");
  const bool pelvis_known = b.pelvis_track && b.pelvis_track->tracked[frame];
  synth::DualQuaterniond sim_from_world, capture_from_world;
  if (root == RootMode::kFixed && pelvis_known) {
    sim_from_world = poses.back().conjugate();
    capture_from_world = b.pelvis_track->pose[frame].conjugate();
  }
  for (std::size_t k = 0; k < b.targets.size(); ++k) {
    const synth::SegmentTrack& track = *b.target_track[k];
    if (!track.tracked[frame] || (root == RootMode::kFixed && !pelvis_known)) {
      run.errors.push_back({nan, nan, nan});
      continue;
    }
    synth::DualQuaterniond captured = track.pose[frame];
    if (b.targets[k].end) captured = captured * b.targets[k].offset;
    const synth::DualQuaterniond& simulated = poses[k];
    // Driven compares in the world: no frame change, and two products fewer per site.
    run.errors.push_back(
        root == RootMode::kFixed
            ? synth::CompareDisplacements(sim_from_world * simulated, capture_from_world * captured)
            : synth::CompareDisplacements(simulated, captured));
  }
  const synth::WorldMarkers& markers = b.markers.captured;
  for (std::size_t k = 0; k < b.marker_site.size(); ++k) {
    const int index = b.marker_captured[k];
    if (!markers.Visible(frame, index) || (root == RootMode::kFixed && !pelvis_known)) {
      run.marker_errors.push_back(nan);
      continue;
    }
    const Eigen::Vector3d simulated = poses[b.targets.size() + k].translation();
    const Eigen::Vector3d& captured = markers.position(frame, index);
    run.marker_errors.push_back(root == RootMode::kFixed
                                    ? (sim_from_world.transformPoint(simulated) -
                                       capture_from_world.transformPoint(captured))
                                          .norm()
                                    : (simulated - captured).norm());
  }
}

void Summarise(ReplayRun& run) {
  const std::size_t n = run.targets.size();
  std::vector<Pool> pools(n);
  // Each target feeds its own pool and at most one chain's.
  std::map<std::string, Pool> chains;
  std::vector<Pool*> chain_of(n, nullptr);
  for (const auto& [chain, members] : TrackingChains()) {
    for (std::size_t k = 0; k < n; ++k) {
      if (std::find(members.begin(), members.end(), run.targets[k].name) != members.end()) {
        chain_of[k] = &chains[chain];
      }
    }
  }
  for (std::size_t i = 0; i < run.errors.size(); ++i) {
    const synth::DisplacementError& e = run.errors[i];
    if (std::isnan(e.position_m)) continue;
    pools[i % n].Add(e);
    if (Pool* chain = chain_of[i % n]) chain->Add(e);
  }
  for (auto& [chain, pool] : chains) run.chains[chain] = pool.Summary();
  for (std::size_t k = 0; k < n; ++k) {
    (run.targets[k].end ? run.ends : run.segments)[run.targets[k].name] = pools[k].Summary();
  }
  SummariseMarkers(run);
}

std::vector<TorqueSummary> TorqueAccumulator::Summary() const {
  std::vector<TorqueSummary> out(peak_.size());
  for (std::size_t h = 0; h < out.size(); ++h) {
    out[h].peak_nm = peak_[h];
    out[h].rms_nm = samples_ > 0 ? std::sqrt(sum_squares_[h] / samples_) : 0.0;
  }
  return out;
}

}  // namespace humsynth::sim::internal
