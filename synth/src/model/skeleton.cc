#include <humsynth/synth/model/skeleton.h>

#include <algorithm>
#include <stdexcept>

namespace humsynth::synth {

const SkeletonJoint* Skeleton::find(const std::string& name) const {
  for (const SkeletonJoint& joint : joints) {
    if (joint.name == name) return &joint;
  }
  return nullptr;
}

std::vector<std::string> Skeleton::HingeNames() const {
  std::vector<std::string> names;
  for (const SkeletonJoint& joint : joints) {
    for (std::string& hinge : joint.joint().HingeNames()) names.push_back(std::move(hinge));
  }
  return names;
}

int Skeleton::Dof() const {
  int n = 0;
  for (const SkeletonJoint& joint : joints) n += DegreesOfFreedom(joint.type);
  return n;
}

Eigen::Vector3d Skeleton::BodyOrigin(const std::string& segment) const {
  for (const SkeletonJoint& joint : joints) {
    if (joint.child == segment) return joint.center;
  }
  const bool root = !segments.empty() && segments.front().name == segment;
  if (!root) throw std::invalid_argument("BodyOrigin: " + segment + " is not in the skeleton");
  const auto site = frame_sites.find(segment);
  if (site != frame_sites.end()) return site->second.translation();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int children = 0;
  for (const SkeletonJoint& joint : joints) {
    if (joint.parent == segment) sum += joint.center, ++children;
  }
  return children ? Eigen::Vector3d(sum / children) : Eigen::Vector3d::Zero();
}

Eigen::Vector3d Skeleton::MarkerReference(const SkeletonMarker& marker) const {
  return BodyOrigin(marker.segment) + marker.local;
}

std::string MarkerSiteName(const std::string& label, const std::vector<std::string>& taken) {
  std::string base = "marker_";
  for (char c : label) {
    const bool keep = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                      c == '_' || c == '.' || c == '-';
    base += keep ? c : '_';
  }
  std::string name = base;
  for (int k = 2; std::find(taken.begin(), taken.end(), name) != taken.end(); ++k) {
    name = base + "_" + std::to_string(k);
  }
  return name;
}

bool IsMarkerSiteName(const std::string& site) {
  const std::string prefix = "marker_";
  auto kept = [](char c) {  // the characters MarkerSiteName keeps
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '.' || c == '-';
  };
  return site.size() > prefix.size() && site.compare(0, prefix.size(), prefix) == 0 &&
         std::all_of(site.begin(), site.end(), kept);
}

}  // namespace humsynth::synth
