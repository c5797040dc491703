#include <humsynth/synth/model/example_chains.h>

#include <Eigen/Geometry>

namespace humsynth::synth {
namespace {

// The world axes turned by small rotations about x, y and z (radians): an orthonormal,
// right-handed triad that is deliberately not axis-aligned.
std::vector<Eigen::Vector3d> TiltedTriad(double rx, double ry, double rz) {
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  return {r.col(0), r.col(1), r.col(2)};
}

Joint MakeJoint(std::string name, JointType type, const Eigen::Vector3d& center,
                std::vector<Eigen::Vector3d> axes) {
  Joint joint{std::move(name), type, center, std::move(axes)};
  joint.Validate();
  return joint;
}

}  // namespace

Chain ExampleLeftArm() {
  const auto shoulder_axes = TiltedTriad(0.05, -0.08, 0.12);
  // Elbow: flexion about an axis near +Y, then pronation about the forearm (near −Z).
  const auto elbow = TiltedTriad(0.10, 0.0, -0.07);
  const auto wrist = TiltedTriad(0.0, 0.06, 0.15);
  return Chain{
      "arm_l",
      {MakeJoint("shoulder_l", JointType::kSpherical, {0.02, 0.19, 1.43}, shoulder_axes),
       MakeJoint("elbow_l", JointType::kUniversal, {0.01, 0.21, 1.13}, {elbow[1], -elbow[2]}),
       MakeJoint("wrist_l", JointType::kRevolute, {0.03, 0.22, 0.87}, {wrist[1]})}};
}

Chain ExampleLeftLeg() {
  const auto hip_axes = TiltedTriad(-0.04, 0.03, 0.09);
  const auto knee = TiltedTriad(0.02, 0.0, 0.05);
  const auto ankle = TiltedTriad(0.08, 0.0, -0.12);
  return Chain{"leg_l",
               {MakeJoint("hip_l", JointType::kSpherical, {0.0, 0.09, 0.93}, hip_axes),
                MakeJoint("knee_l", JointType::kUniversal, {0.01, 0.10, 0.51}, {knee[1], -knee[2]}),
                MakeJoint("ankle_l", JointType::kRevolute, {-0.01, 0.11, 0.08}, {ankle[1]})}};
}

}  // namespace humsynth::synth
