#pragma once

/// Which joint type does the data ask for: every joint whose two
/// segments are tracked fitted as rigid, R, T and S, its errors set against its degrees of
/// freedom, so a user sees whether e.g. a shoulder really needs three concurrent axes.
///
/// `topologies.json` (`"format": "humsynth.topologies/1"`), SI units like every file:
/// ```
/// {"format": "humsynth.topologies/1",
///  "units": {"length": "m", "angle": "rad"},
///  "source": "capture.c3d", "reference_frame": 0,
///  "joints": [{"name": "shoulder_l", "parent": "thorax", "child": "upper_arm_l",
///              "topology_type": "S", "frames_used": 600,
///              "fits": [{"type": "R", "dof": 1, "converged": true, "iterations": 12,
///                        "error": {"dq": {"rms": …, "max": …}, "position_m": {…},
///                                  "rotation_rad": {…}},
///                        "uncertainty": {"centre_m": …, …} (absent for rigid),
///                        "observability": ["…"]}, …]}, …],
///  "messages": ["wrist_r: left out, …"]}
/// ```
/// `topology_type` is the type the run's topology gives the joint; errors are over the frames
/// where both segments are tracked, position errors at the child segment's origin (as in
/// skeleton.json).

#include <humsynth/synth/synthesis/joint_synthesis.h>
#include <humsynth/synth/model/segment_frames.h>
#include <humsynth/synth/synthesis/skeleton_synthesis.h>

#include <string>
#include <vector>

namespace humsynth::synth {

/// One joint fitted as one type.
struct TopologyFit {
  JointType type = JointType::kRigid;
  int dof = 0;
  JointErrors errors;
  JointSolveReport report;
  JointUncertainty uncertainty;
  std::vector<std::string> observability;
};

struct JointTopologyComparison {
  std::string name;
  std::string parent;
  std::string child;
  JointType topology_type = JointType::kRigid;  ///< the type the topology gives it
  int frames_used = 0;
  std::vector<TopologyFit> fits;  ///< in the order of the requested types

  /// The fit of `type`, or nullptr when it was not requested.
  const TopologyFit* find(JointType type) const;
};

struct TopologyComparison {
  std::string source;
  int reference_frame = 0;
  std::vector<JointTopologyComparison> joints;  ///< DefaultJoints() order
  std::vector<std::string> messages;            ///< joints left out and why
};

/// Fits every joint of the default topology whose parent and child are both tracked together in
/// at least 3 frames as each of `types` (EstimateJoint + SolveJoint, each joint on its own, not
/// hierarchically: the joints' relative motions do not depend on the other joints' fits).
TopologyComparison CompareTopologies(const SegmentFrames& frames,
                                     const JointSynthesisOptions& options = {},
                                     const Topology& topology = {},
                                     const std::vector<JointType>& types = {
                                         JointType::kRigid, JointType::kRevolute,
                                         JointType::kUniversal, JointType::kSpherical});

/// topologies.json text (format above).
std::string TopologyComparisonToJson(const TopologyComparison& comparison);
/// TopologyComparisonToJson written atomically.
void WriteTopologyComparison(const std::string& path, const TopologyComparison& comparison);
/// A table for people: per joint and type the dof, position mm rms, rotation deg rms and ε rms.
std::string TopologyComparisonTable(const TopologyComparison& comparison);

}  // namespace humsynth::synth
