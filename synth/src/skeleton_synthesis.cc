#include <humsynth/synth/atomic_file.h>
#include <humsynth/synth/input_error.h>
#include <humsynth/synth/joint_observability.h>
#include <humsynth/synth/skeleton_synthesis.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>

namespace humsynth::synth {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void Cell(std::string& out, double value) {
  out += ',';
  if (std::isnan(value)) return;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  out += buffer;
}

// Fills NaN runs of a series by linear interpolation between the nearest known values (held
// constant before the first and after the last); returns how many values were filled.
int Interpolate(std::vector<double>& series, std::size_t stride, std::size_t offset,
                std::size_t count) {
  int filled = 0;
  std::size_t last = count;  // index of the last known value, count = none yet
  for (std::size_t i = 0; i < count; ++i) {
    const double v = series[i * stride + offset];
    if (std::isnan(v)) continue;
    const std::size_t from = last == count ? 0 : last + 1;
    for (std::size_t j = from; j < i; ++j) {
      const double a = last == count ? v : series[last * stride + offset];
      const double t = last == count ? 1.0 : double(j - last) / double(i - last);
      series[j * stride + offset] = a + t * (v - a);
      ++filled;
    }
    last = i;
  }
  if (last != count) {
    for (std::size_t j = last + 1; j < count; ++j) {
      series[j * stride + offset] = series[last * stride + offset];
      ++filled;
    }
  }
  return filled;
}

}  // namespace

JointType Topology::typeOf(const JointDef& joint) const {
  const auto it = types.find(joint.name);
  return it == types.end() ? joint.type : it->second;
}

Topology ParseTopology(const std::string& text, const std::string& path) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path + ": byte " + std::to_string(e.byte) + ": not valid JSON (" + e.what() +
                     ")");
  }
  if (!doc.is_object() || doc.value("format", std::string()) != "humsynth.topology/1") {
    throw InputError(path + ": \"format\" must be \"humsynth.topology/1\"");
  }
  if (!doc.contains("joints") || !doc["joints"].is_object()) {
    throw InputError(path + ": \"joints\" must be an object from joint name to R, T, S or rigid");
  }
  Topology topology;
  for (const auto& [name, type] : doc["joints"].items()) {
    bool known = false;
    for (const JointDef& joint : DefaultJoints()) known = known || joint.name == name;
    if (!known) throw InputError(path + ": joints: unknown joint '" + name + "'");
    if (!type.is_string())
      throw InputError(path + ": joints." + name + ": expected R, T, S or rigid");
    topology.types[name] = ParseJointType(type.get<std::string>(), path + ": joints." + name);
  }
  return topology;
}

Topology ReadTopology(const std::string& path) { return ParseTopology(ReadFileBytes(path), path); }

SynthesisResult SynthesizeSkeleton(const SegmentFrames& frames, const SynthesisOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  options.joint.Validate();
  SynthesisResult out;
  if (!frames.find("pelvis")) {
    throw InputError(frames.source +
                     ": the pelvis is not tracked, and humsynth's skeleton hangs "
                     "from it (the root); check the marker set's pelvis markers");
  }
  Skeleton& skeleton = out.skeleton;
  skeleton.source = frames.source;
  skeleton.reference_frame = frames.reference_frame;
  skeleton.reference_time_s = frames.rate_hz > 0 ? frames.reference_frame / frames.rate_hz : 0.0;
  skeleton.segments.push_back({"pelvis", ""});
  auto in_skeleton = [&](const std::string& segment) {
    for (const SegmentDef& s : skeleton.segments) {
      if (s.name == segment) return true;
    }
    return false;
  };

  // Parents come before children in DefaultJoints(), so each chain is solved from its base.
  for (const JointDef& def : DefaultJoints()) {
    if (!in_skeleton(def.parent)) {
      if (frames.find(def.child)) {
        out.messages.push_back(def.name + ": left out, its parent segment " + def.parent +
                               " is not in the skeleton");
      }
      continue;
    }
    if (!frames.find(def.child)) {
      out.messages.push_back(def.name + ": left out, " + def.child + " is not tracked");
      continue;
    }
    const JointType type = options.topology.typeOf(def);
    const JointMotion motion = RelativeJointMotion(frames, def.parent, def.child);
    if (motion.relative.size() < 3) {
      out.messages.push_back(def.name + ": left out, " + def.parent + " and " + def.child +
                             " are tracked together in only " +
                             std::to_string(motion.relative.size()) + " frames");
      continue;
    }
    const JointEstimate initial = EstimateJoint(def.name, type, motion);
    JointSolution solution = SolveJoint(def.name, type, motion, initial, options.joint);

    SkeletonJoint joint;
    joint.name = def.name;
    joint.type = type;
    joint.parent = def.parent;
    joint.child = def.child;
    joint.center = solution.joint.center;
    joint.axes = solution.joint.axes;
    joint.error = solution.errors;
    joint.frames_used = static_cast<int>(solution.frames.size());
    joint.solve_seconds = solution.report.seconds;
    joint.hinge_ranges = solution.ranges;
    if (type != JointType::kRigid) {
      joint.uncertainty = solution.uncertainty;
      if (!solution.report.converged) {
        joint.observability.push_back("the solver stopped before converging: " +
                                      solution.report.message);
      }
      for (std::string& statement : ObservabilityStatements(solution)) {
        joint.observability.push_back(std::move(statement));
      }
    }
    skeleton.joints.push_back(std::move(joint));
    skeleton.segments.push_back({def.child, def.parent});
    out.solutions.push_back(std::move(solution));
  }

  // Trajectories for every capture frame.
  Trajectory& t = out.trajectory;
  t.hinges = skeleton.hingeNames();
  const int n = frames.frame_count;
  const std::size_t h = t.hinges.size();
  t.time_s.resize(n);
  t.root.resize(n);
  t.angles.assign(static_cast<std::size_t>(n) * h, kNaN);
  const SegmentTrack* pelvis = frames.find("pelvis");
  const DualQuaterniond unknown(Eigen::Quaterniond(kNaN, kNaN, kNaN, kNaN),
                                Eigen::Quaterniond(kNaN, kNaN, kNaN, kNaN));
  for (int f = 0; f < n; ++f) {
    t.time_s[f] = frames.rate_hz > 0 ? f / frames.rate_hz : f;
    t.root[f] = pelvis->tracked[f] ? pelvis->pose[f] : unknown;
  }
  std::size_t column = 0;
  for (const JointSolution& s : out.solutions) {
    const int dof = s.joint.dof();
    for (std::size_t i = 0; i < s.frames.size(); ++i) {
      for (int k = 0; k < dof; ++k) {
        t.angles[static_cast<std::size_t>(s.frames[i]) * h + column + k] = s.angles[i * dof + k];
      }
    }
    int filled = 0;
    for (int k = 0; k < dof; ++k) filled += Interpolate(t.angles, h, column + k, n);
    if (filled > 0) {
      out.messages.push_back(s.joint.name + ": " + std::to_string(filled / std::max(dof, 1)) +
                             " frames without both segments tracked: angles interpolated");
    }
    column += dof;
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

std::string SegmentFramesToCsv(const SegmentFrames& frames) {
  std::string out = "time";
  for (const SegmentDef& s : Segments()) {
    for (const char* c : {"_x", "_y", "_z", "_qw", "_qx", "_qy", "_qz"}) out += "," + s.name + c;
  }
  out += '\n';
  for (int f = 0; f < frames.frame_count; ++f) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", frames.rate_hz > 0 ? f / frames.rate_hz : f);
    out += buffer;
    for (const SegmentDef& s : Segments()) {
      const SegmentTrack* track = frames.find(s.name);
      if (!track || !track->tracked[f]) {
        out += ",,,,,,,";
        continue;
      }
      const Eigen::Vector3d p = track->pose[f].translation();
      const Eigen::Quaterniond& q = track->pose[f].rotation();
      for (double v : {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()}) Cell(out, v);
    }
    out += '\n';
  }
  return out;
}

void WriteSegmentFrames(const std::string& path, const SegmentFrames& frames) {
  WriteFileAtomically(path, SegmentFramesToCsv(frames));
}

}  // namespace humsynth::synth
