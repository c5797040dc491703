#include <humsynth/synth/base/atomic_file.h>
#include <humsynth/synth/model/body_model.h>
#include <humsynth/synth/synthesis/joint_observability.h>
#include <humsynth/synth/analysis/topology_comparison.h>

#include <cstdio>
#include <nlohmann/json.hpp>

namespace humsynth::synth {
namespace {

using Json = nlohmann::ordered_json;

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

Json Pair(const ErrorPair& e) { return Json{{"rms", e.rms}, {"max", e.max}}; }

}  // namespace

const TopologyFit* JointTopologyComparison::find(JointType type) const {
  for (const TopologyFit& fit : fits) {
    if (fit.type == type) return &fit;
  }
  return nullptr;
}

TopologyComparison CompareTopologies(const SegmentFrames& frames,
                                     const JointSynthesisOptions& options, const Topology& topology,
                                     const std::vector<JointType>& types) {
  options.Validate();
  TopologyComparison out;
  out.source = frames.source;
  out.reference_frame = frames.reference_frame;
  for (const JointDef& def : DefaultJoints()) {
    if (!frames.find(def.parent) || !frames.find(def.child)) {
      out.messages.push_back(def.name + ": left out, " +
                             (frames.find(def.parent) ? def.child : def.parent) +
                             " is not tracked");
      continue;
    }
    const JointMotion motion = RelativeJointMotion(frames, def.parent, def.child);
    if (std::string why = TooFewSamplesMessage(def.name, def.parent, def.child, motion);
        !why.empty()) {
      out.messages.push_back(std::move(why));
      continue;
    }
    JointTopologyComparison joint;
    joint.name = def.name;
    joint.parent = def.parent;
    joint.child = def.child;
    joint.topology_type = topology.TypeOf(def);
    joint.frames_used = static_cast<int>(motion.relative.size());
    for (const JointType type : types) {
      const JointSolution s =
          SolveJoint(def.name, type, motion, EstimateJoint(def.name, type, motion), options);
      joint.fits.push_back({type, DegreesOfFreedom(type), s.errors, s.report, s.uncertainty,
                            ObservabilityStatements(s)});
    }
    out.joints.push_back(std::move(joint));
  }
  return out;
}

std::string TopologyComparisonToJson(const TopologyComparison& comparison) {
  Json doc;
  doc["format"] = "humsynth.topologies/1";
  doc["units"] = {{"length", "m"}, {"angle", "rad"}};
  doc["source"] = comparison.source;
  doc["reference_frame"] = comparison.reference_frame;
  doc["joints"] = Json::array();
  for (const JointTopologyComparison& j : comparison.joints) {
    Json joint;
    joint["name"] = j.name;
    joint["parent"] = j.parent;
    joint["child"] = j.child;
    joint["topology_type"] = std::string(JointTypeName(j.topology_type));
    joint["frames_used"] = j.frames_used;
    joint["fits"] = Json::array();
    for (const TopologyFit& f : j.fits) {
      Json fit;
      fit["type"] = std::string(JointTypeName(f.type));
      fit["dof"] = f.dof;
      fit["converged"] = f.type == JointType::kRigid || f.report.converged;
      fit["iterations"] = f.report.iterations;
      fit["error"] = {{"dq", Pair(f.errors.dq)},
                      {"position_m", Pair(f.errors.position_m)},
                      {"rotation_rad", Pair(f.errors.rotation_rad)}};
      if (f.type != JointType::kRigid) {
        const JointUncertainty& u = f.uncertainty;
        fit["uncertainty"] = {
            {"centre_m", u.centre_m},
            {"centre_direction",
             {u.centre_direction.x(), u.centre_direction.y(), u.centre_direction.z()}},
            {"axes_rad", u.axes_rad},
            {"line_m", u.line_m},
            {"undetermined_directions", u.undetermined_directions}};
      }
      fit["observability"] = f.observability;
      joint["fits"].push_back(std::move(fit));
    }
    doc["joints"].push_back(std::move(joint));
  }
  doc["messages"] = comparison.messages;
  return doc.dump(2) + "\n";
}

void WriteTopologyComparison(const std::string& path, const TopologyComparison& comparison) {
  WriteFileAtomically(path, TopologyComparisonToJson(comparison));
}

std::string TopologyComparisonTable(const TopologyComparison& comparison) {
  std::string out;
  char line[160];
  std::snprintf(line, sizeof line, "%-11s %-5s %3s %10s %10s %10s %6s\n", "joint", "type", "dof",
                "pos mm", "rot deg", "eps rms", "");
  out += line;
  for (const JointTopologyComparison& j : comparison.joints) {
    for (const TopologyFit& f : j.fits) {
      const bool in_topology = f.type == j.topology_type;
      const bool stopped = f.type != JointType::kRigid && !f.report.converged;
      std::snprintf(line, sizeof line, "%-11s %-5s %3d %10.3f %10.3f %10.6f %6s\n", j.name.c_str(),
                    std::string(JointTypeName(f.type)).c_str(), f.dof,
                    1e3 * f.errors.position_m.rms, kRadToDeg * f.errors.rotation_rad.rms,
                    f.errors.dq.rms,
                    stopped       ? "(stopped)"
                    : in_topology ? "<- topology"
                                  : "");
      out += line;
    }
  }
  return out;
}

}  // namespace humsynth::synth
