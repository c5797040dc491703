#include <humsynth/synth/synthesis/joint_observability.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace humsynth::synth {
namespace {

constexpr double kDegree = ObservabilityThresholds::kDegree;

std::string Format(const char* format, double a) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, a);
  return buffer;
}

std::string Degrees(double rad) { return Format("%.1f°", rad / kDegree); }
std::string Millimetres(double m) { return Format("%.1f mm", 1e3 * m); }

std::string Direction(const Eigen::Vector3d& d) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "(%.2f, %.2f, %.2f)", d.x(), d.y(), d.z());
  return buffer;
}

double Range(const HingeRange& r) { return r.max - r.min; }

}  // namespace

std::vector<std::string> ObservabilityStatements(const JointSolution& solution,
                                                 const ObservabilityThresholds& thresholds) {
  std::vector<std::string> out;
  const Joint& joint = solution.joint;
  const JointType type = joint.type;
  if (type == JointType::kRigid) {
    const ErrorPair& turn = solution.errors.rotation_rad;
    if (turn.rms > thresholds.rigid_motion_rad) {
      out.push_back("rigid, yet its segments turn " + Degrees(turn.rms) + " rms (up to " +
                    Degrees(turn.max) + ") against each other: every segment beyond it inherits " +
                    "that error; fit it as a joint with a topology file such as {\"format\": " +
                    "\"humsynth.topology/1\", \"joints\": {\"" + joint.name + "\": \"S\"}}");
    }
    return out;
  }
  const JointUncertainty& u = solution.uncertainty;

  if (type == JointType::kRevolute) {
    out.push_back(
        "the centre along the hinge axis is never observable: the point reported is the one "
        "nearest the segments' midpoint");
  }
  double largest = 0.0;
  for (const HingeRange& r : solution.ranges) largest = std::max(largest, Range(r));
  if (largest < thresholds.still_rad) {
    out.push_back("barely moved: " + joint.name + " turned at most " + Degrees(largest) +
                  " about any hinge; this motion determines nothing about it");
  } else {
    if (type != JointType::kSpherical) {
      for (const HingeRange& r : solution.ranges) {
        if (Range(r) >= thresholds.axis_range_rad) continue;
        out.push_back("hinge " + r.hinge + " moved only " + Degrees(Range(r)) + " (from " +
                      Degrees(r.min) + " to " + Degrees(r.max) +
                      "): its axis is not determined by this motion");
      }
    }
    if (type == JointType::kUniversal) {
      for (const HingeRange& r : solution.ranges) {
        if (Range(r) >= thresholds.centre_range_rad) continue;
        out.push_back("the T centre needs rotation about both axes; " + r.hinge + " turned only " +
                      Degrees(Range(r)));
      }
    }
  }
  if (type != JointType::kRevolute && u.centre_m > thresholds.centre_sigma_m) {
    out.push_back("centre uncertain by ±" + Millimetres(u.centre_m) + " along " +
                  Direction(u.centre_direction));
  }
  if (type == JointType::kRevolute && u.line_m > thresholds.centre_sigma_m) {
    out.push_back("axis position uncertain by ±" + Millimetres(u.line_m) + " across the axis");
  }
  const std::vector<std::string> hinges = joint.HingeNames();
  for (std::size_t k = 0; k < u.axes_rad.size() && k < hinges.size(); ++k) {
    if (u.axes_rad[k] <= thresholds.axis_sigma_rad) continue;
    out.push_back("axis of " + hinges[k] + " uncertain by ±" + Degrees(u.axes_rad[k]));
  }
  if (u.undetermined_directions > 0) {
    out.push_back(std::to_string(u.undetermined_directions) +
                  " direction(s) of the structure are not determined at all (the σ's cover the "
                  "rest)");
  }
  if (type == JointType::kSpherical) {
    if (std::string gimbal = GimbalStatement(solution.gimbal_margin_rad, thresholds);
        !gimbal.empty()) {
      out.push_back(std::move(gimbal));
    }
  }
  return out;
}

std::string GimbalStatement(double margin_rad, const ObservabilityThresholds& thresholds) {
  if (!(margin_rad < thresholds.gimbal_margin_rad)) return {};
  return "the S decomposition came within " + Degrees(margin_rad) + " of gimbal lock";
}

}  // namespace humsynth::synth
