#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/model/joint_models.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace humsynth::synth {

int DegreesOfFreedom(JointType type) {
  switch (type) {
    case JointType::kRevolute:
      return 1;
    case JointType::kUniversal:
      return 2;
    case JointType::kSpherical:
      return 3;
    case JointType::kRigid:
      return 0;
  }
  return 0;
}

std::string_view JointTypeName(JointType type) {
  switch (type) {
    case JointType::kRevolute:
      return "R";
    case JointType::kUniversal:
      return "T";
    case JointType::kSpherical:
      return "S";
    case JointType::kRigid:
      return "rigid";
  }
  return "rigid";
}

JointType ParseJointType(std::string_view name, std::string_view where) {
  for (JointType type :
       {JointType::kRevolute, JointType::kUniversal, JointType::kSpherical, JointType::kRigid}) {
    if (name == JointTypeName(type)) return type;
  }
  std::ostringstream message;
  message << where << ": unknown joint type '" << name << "' (expected R, T, S or rigid)";
  throw InputError(message.str());
}

void Joint::Validate(double tol) const {
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument("joint '" + name + "' (" + std::string(JointTypeName(type)) +
                                "): " + what);
  };
  if (static_cast<int>(axes.size()) != Dof()) {
    fail("expected " + std::to_string(Dof()) + " axes, got " + std::to_string(axes.size()));
  }
  for (std::size_t k = 0; k < axes.size(); ++k) {
    if (std::abs(axes[k].norm() - 1.0) > tol) {
      fail("axis " + std::to_string(k + 1) + " has length " + std::to_string(axes[k].norm()));
    }
    for (std::size_t j = 0; j < k; ++j) {
      if (std::abs(axes[j].dot(axes[k])) > tol) {
        fail("axes " + std::to_string(j + 1) + " and " + std::to_string(k + 1) +
             " are not perpendicular (dot " + std::to_string(axes[j].dot(axes[k])) + ")");
      }
    }
  }
  if (type == JointType::kSpherical && (axes[0].cross(axes[1]) - axes[2]).norm() > tol) {
    fail("axes are not right-handed (g3 must equal g1 x g2)");
  }
}

std::vector<std::string> Joint::HingeNames() const {
  if (Dof() == 1) return {name};
  std::vector<std::string> names;
  for (int k = 1; k <= Dof(); ++k) names.push_back(name + "_" + std::to_string(k));
  return names;
}

DualQuaterniond Joint::Displacement(const double* angles) const {
  switch (type) {
    case JointType::kRevolute:
      return RevoluteDisplacement(center, axes[0], angles[0]);
    case JointType::kUniversal:
      return UniversalDisplacement(center, axes[0], axes[1], angles[0], angles[1]);
    case JointType::kSpherical:
      return SphericalDisplacement(center, axes[0], axes[1], axes[2], angles[0], angles[1],
                                   angles[2]);
    case JointType::kRigid:
      break;
  }
  return DualQuaterniond::Identity();
}

int Chain::Dof() const {
  int n = 0;
  for (const Joint& joint : joints) n += joint.Dof();
  return n;
}

std::vector<DualQuaterniond> LinkDisplacements(const Chain& chain, const DualQuaterniond& base,
                                               const std::vector<double>& angles) {
  if (static_cast<int>(angles.size()) != chain.Dof()) {
    throw std::invalid_argument("chain '" + chain.name + "': expected " +
                                std::to_string(chain.Dof()) + " angles, got " +
                                std::to_string(angles.size()));
  }
  std::vector<DualQuaterniond> links;
  links.reserve(chain.joints.size());
  DualQuaterniond q = base;
  const double* theta = angles.data();
  for (const Joint& joint : chain.joints) {
    q = q * joint.Displacement(theta);
    theta += joint.Dof();
    links.push_back(q);
  }
  return links;
}

}  // namespace humsynth::synth
