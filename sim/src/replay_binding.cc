#include "internal/replay_binding.h"

#include <humsynth/synth/model/body_model.h>
#include <humsynth/synth/base/input_error.h>

#include <cmath>
#include <set>

namespace humsynth::sim::internal {
namespace {

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::string Name(const mjModel& m, mjtObj type, int id) {
  const char* name = mj_id2name(&m, type, id);
  return name ? name : "#" + std::to_string(id);
}

// The distal segment of each chain end (docs/file-formats.md).
const std::vector<std::pair<std::string, std::string>>& ChainEnds() {
  static const std::vector<std::pair<std::string, std::string>> ends = {{"head_end", "head"},
                                                                        {"hand_l_end", "hand_l"},
                                                                        {"hand_r_end", "hand_r"},
                                                                        {"foot_l_end", "foot_l"},
                                                                        {"foot_r_end", "foot_r"}};
  return ends;
}

void BindJoints(ReplayBinding& b) {
  const mjModel& m = *b.model;
  const std::string where = b.files.trajectory + " and " + b.files.model;
  const int root = mj_name2id(&m, mjOBJ_JOINT, "root");
  if (root < 0 || m.jnt_type[root] != mjJNT_FREE ||
      Name(m, mjOBJ_BODY, m.jnt_bodyid[root]) != "pelvis") {
    throw InputError(
        b.files.model +
        ": no free joint 'root' on body 'pelvis' (the avatar of docs/file-formats.md)");
  }
  b.root_qpos = m.jnt_qposadr[root];
  b.root_dof = m.jnt_dofadr[root];

  std::set<std::string> in_trajectory(b.trajectory.hinges.begin(), b.trajectory.hinges.end());
  std::vector<std::string> missing_in_model, missing_in_trajectory, unexpected;
  for (int j = 0; j < m.njnt; ++j) {
    if (j == root) continue;
    const std::string name = Name(m, mjOBJ_JOINT, j);
    if (m.jnt_type[j] != mjJNT_HINGE) {
      unexpected.push_back(name);
    } else if (!in_trajectory.count(name)) {
      missing_in_trajectory.push_back(name);
    }
  }
  for (const std::string& hinge : b.trajectory.hinges) {
    const int j = mj_name2id(&m, mjOBJ_JOINT, hinge.c_str());
    if (j < 0 || m.jnt_type[j] != mjJNT_HINGE) {
      missing_in_model.push_back(hinge);
      continue;
    }
    b.hinge_qpos.push_back(m.jnt_qposadr[j]);
    b.hinge_dof.push_back(m.jnt_dofadr[j]);
  }
  std::string problems;
  if (!missing_in_model.empty()) {
    problems +=
        " trajectory columns with no hinge of that name in the model: " + Join(missing_in_model) +
        ";";
  }
  if (!missing_in_trajectory.empty()) {
    problems += " model hinges with no trajectory column: " + Join(missing_in_trajectory) + ";";
  }
  if (!unexpected.empty()) {
    problems += " joints that are neither the free root nor hinges: " + Join(unexpected) + ";";
  }
  if (!problems.empty()) {
    problems.pop_back();
    throw InputError(where + " do not match:" + problems);
  }
}

void BindActuators(ReplayBinding& b) {
  const mjModel& m = *b.model;
  std::set<std::string> hinges(b.trajectory.hinges.begin(), b.trajectory.hinges.end());
  std::vector<std::string> extra;
  for (int a = 0; a < m.nu; ++a) {
    if (!hinges.count(Name(m, mjOBJ_ACTUATOR, a))) extra.push_back(Name(m, mjOBJ_ACTUATOR, a));
  }
  if (!extra.empty()) {
    throw InputError(b.files.model + ": actuators named for no column of " + b.files.trajectory +
                     ": " + Join(extra));
  }
  for (std::size_t h = 0; h < b.trajectory.hinges.size(); ++h) {
    const std::string& hinge = b.trajectory.hinges[h];
    const int a = mj_name2id(&m, mjOBJ_ACTUATOR, hinge.c_str());
    b.hinge_actuator.push_back(a);
    if (a < 0) {
      b.missing_actuators.push_back(hinge);
      continue;
    }
    const int joint = mj_name2id(&m, mjOBJ_JOINT, hinge.c_str());
    const mjtNum* gain = m.actuator_gainprm + a * mjNGAIN;
    const mjtNum* bias = m.actuator_biasprm + a * mjNBIAS;
    // A position servo on its own hinge: force = kp·(ctrl − q) [− kv·q̇], with unit gear.
    const bool servo = m.actuator_trntype[a] == mjTRN_JOINT && m.actuator_trnid[2 * a] == joint &&
                       m.actuator_gear[6 * a] == 1.0 && m.actuator_gaintype[a] == mjGAIN_FIXED &&
                       m.actuator_biastype[a] == mjBIAS_AFFINE &&
                       m.actuator_dyntype[a] == mjDYN_NONE && gain[0] > 0 && bias[0] == 0 &&
                       bias[1] == -gain[0] && bias[2] <= 0;
    if (!servo) {
      throw InputError(b.files.model + ": actuator '" + hinge +
                       "' is not a position servo on hinge '" + hinge +
                       "' (expected <position> or <general> with kp·(ctrl − q) − kv·q̇, gear 1)");
    }
  }
}

void BindSites(ReplayBinding& b) {
  const mjModel& m = *b.model;
  b.pelvis_site = mj_name2id(&m, mjOBJ_SITE, "pelvis_frame");
  if (b.pelvis_site < 0 || Name(m, mjOBJ_BODY, m.site_bodyid[b.pelvis_site]) != "pelvis") {
    throw InputError(b.files.model +
                     ": no site 'pelvis_frame' on body 'pelvis' (the trajectory's root is that "
                     "frame's pose)");
  }
  b.body_from_pelvis_site = SiteInBody(m, b.pelvis_site);
  b.pelvis_track = b.segments.find("pelvis");

  for (const synth::SegmentDef& def : synth::Segments()) {
    const synth::SegmentTrack* track = b.segments.find(def.name);
    const int site = mj_name2id(&m, mjOBJ_SITE, (def.name + "_frame").c_str());
    if (!track && site >= 0) {
      b.notes.push_back(def.name + ": not tracked in " + b.files.segments + ", not compared");
    } else if (track && site < 0) {
      b.notes.push_back(def.name + ": tracked but the model has no site " + def.name +
                        "_frame (its chain was left out of the skeleton), not compared");
    }
    if (!track || site < 0) continue;
    TrackingTarget t;
    t.name = def.name;
    t.site = def.name + "_frame";
    t.segment = def.name;
    b.targets.push_back(t);
    b.target_site.push_back(site);
    b.target_track.push_back(track);
  }
  for (const auto& [end, segment] : ChainEnds()) {
    const int site = mj_name2id(&m, mjOBJ_SITE, end.c_str());
    const int frame_site = mj_name2id(&m, mjOBJ_SITE, (segment + "_frame").c_str());
    const synth::SegmentTrack* track = b.segments.find(segment);
    if (site < 0 || frame_site < 0 || !track) continue;
    if (m.site_bodyid[site] != m.site_bodyid[frame_site]) {
      b.notes.push_back(end + ": not on the body of " + segment +
                        "_frame, so no fixed offset to the capture; not compared");
      continue;
    }
    TrackingTarget t;
    t.name = end;
    t.site = end;
    t.segment = segment;
    t.end = true;
    // Both sites ride on one body, so (segment frame ← end) is constant: the model's own offset.
    t.offset = SiteInBody(m, frame_site).conjugate() * SiteInBody(m, site);
    b.targets.push_back(t);
    b.target_site.push_back(site);
    b.target_track.push_back(track);
  }
}

// Each marker of the model bound to its site and its captured marker; the ones that cannot be
// compared are said in the notes, without naming files (a run in memory and a replay of its
// folder say the same).
void BindMarkers(ReplayBinding& b) {
  const mjModel& m = *b.model;
  const synth::WorldMarkers& captured = b.markers.captured;
  if (captured.MarkerCount() == 0) return;
  std::set<int> named;
  for (const synth::SkeletonMarker& marker : b.markers.on_model) {
    const int site = mj_name2id(&m, mjOBJ_SITE, marker.site.c_str());
    if (site >= 0) named.insert(site);
    const int index = captured.find(marker.label);
    if (site < 0) {
      b.notes.push_back("marker " + marker.label + ": the model has no site " + marker.site +
                        ", not compared");
      continue;
    }
    if (index < 0) {
      b.notes.push_back("marker " + marker.label +
                        ": not among the captured markers, not compared");
      continue;
    }
    b.marker_targets.push_back(
        {marker.label, marker.site, Name(m, mjOBJ_BODY, m.site_bodyid[site])});
    b.marker_site.push_back(site);
    b.marker_captured.push_back(index);
  }
  for (int site = 0; site < m.nsite; ++site) {
    const std::string name = Name(m, mjOBJ_SITE, site);
    if (name.rfind("marker_", 0) == 0 && !named.count(site)) {
      b.notes.push_back("site " + name + ": no captured marker is said to be on it, not compared");
    }
  }
}

void CheckMarkerFrames(const ReplayBinding& b) {
  const synth::WorldMarkers& captured = b.markers.captured;
  if (captured.MarkerCount() == 0) return;
  const synth::Trajectory& t = b.trajectory;
  if (captured.FrameCount() != t.FrameCount()) {
    throw InputError(b.files.trajectory + " has " + std::to_string(t.FrameCount()) +
                     " frames but " + b.files.markers + " has " +
                     std::to_string(captured.FrameCount()) + ": they must come from one capture");
  }
  const int n_frames = t.FrameCount();
  if (n_frames >= 2 && captured.rate_hz > 0) {
    // Both files write time = frame / rate, so their spans agree to rounding.
    const double span = t.time_s.back() - t.time_s.front();
    const double expected = (n_frames - 1) / captured.rate_hz;
    if (std::abs(span - expected) > 1e-6 * (1.0 + span)) {
      throw InputError(b.files.trajectory + " spans " + std::to_string(span) + " s but " +
                       b.files.markers + " " + std::to_string(expected) +
                       " s: they must come from one capture");
    }
  }
}

void CheckFrames(const ReplayBinding& b) {
  const synth::Trajectory& t = b.trajectory;
  if (t.FrameCount() == 0) throw InputError(b.files.trajectory + ": no frames");
  if (b.segments.frame_count != t.FrameCount()) {
    throw InputError(b.files.trajectory + " has " + std::to_string(t.FrameCount()) +
                     " frames but " + b.files.segments + " has " +
                     std::to_string(b.segments.frame_count) + ": they must come from one capture");
  }
  const int n_frames = t.FrameCount();
  if (n_frames >= 2 && b.segments.rate_hz > 0) {
    // Both files write time = frame / rate, so their spans agree to rounding.
    const double span = t.time_s.back() - t.time_s.front();
    const double expected = (n_frames - 1) / b.segments.rate_hz;
    if (std::abs(span - expected) > 1e-6 * (1.0 + span)) {
      throw InputError(b.files.trajectory + " spans " + std::to_string(span) + " s but " +
                       b.files.segments + " " + std::to_string(expected) +
                       " s: they must come from one capture");
    }
  }
  const std::size_t n = t.hinges.size();
  for (int f = 0; f < t.FrameCount(); ++f) {
    for (std::size_t h = 0; h < n; ++h) {
      if (!std::isfinite(t.angles[f * n + h])) {
        // Caught here: a NaN in ctrl makes MuJoCo zero every control, silently.
        throw InputError(b.files.trajectory + ": frame " + std::to_string(f) + " (line " +
                         std::to_string(f + 2) + "), column " + std::to_string(9 + h) + " (" +
                         t.hinges[h] + "): no angle; the replay needs every hinge in every frame");
      }
    }
  }
}

}  // namespace

synth::DualQuaterniond SiteInBody(const mjModel& model, int site) {
  const mjtNum* q = model.site_quat + 4 * site;
  const mjtNum* p = model.site_pos + 3 * site;
  return synth::DualQuaterniond::FromRotationTranslation(
      Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized(), Eigen::Vector3d(p[0], p[1], p[2]));
}

void Bind(ReplayBinding& b) {
  CheckFrames(b);
  CheckMarkerFrames(b);
  BindJoints(b);
  BindActuators(b);
  BindSites(b);
  BindMarkers(b);
}

}  // namespace humsynth::sim::internal
