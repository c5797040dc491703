#include <humsynth/synth/base/atomic_file.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/io/skeleton_json.h>

#include <nlohmann/json.hpp>
#include <set>

#include "base/internal/text_format.h"

namespace humsynth::synth {
namespace {

using Json = nlohmann::ordered_json;

Json Vec(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

Json Pose(const DualQuaterniond& pose) {
  const Eigen::Quaterniond& q = pose.rotation();
  return Json{{"position", Vec(pose.translation())},
              {"quaternion", Json::array({q.w(), q.x(), q.y(), q.z()})}};
}

Json Pair(const ErrorPair& e) { return Json{{"rms", e.rms}, {"max", e.max}}; }

// Reading with messages that name the field: "skeleton.json: joints[3].center: expected ...".
class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void Fail(const std::string& where, const std::string& what) const {
    throw InputError(path_ + ": " + where + ": " + what);
  }
  const Json& Field(const Json& object, const char* key, const std::string& where) const {
    if (!object.is_object() || !object.contains(key))
      Fail(where, std::string("missing \"") + key + "\"");
    return object.at(key);
  }
  std::string String(const Json& object, const char* key, const std::string& where) const {
    const Json& v = Field(object, key, where);
    if (!v.is_string()) Fail(where + "." + key, "expected a string");
    return v.get<std::string>();
  }
  double Number(const Json& v, const std::string& where) const {
    if (!v.is_number()) Fail(where, "expected a number");
    return v.get<double>();
  }
  Eigen::Vector3d Vector(const Json& v, const std::string& where) const {
    if (!v.is_array() || v.size() != 3) Fail(where, "expected [x, y, z]");
    return {Number(v[0], where + "[0]"), Number(v[1], where + "[1]"), Number(v[2], where + "[2]")};
  }
  DualQuaterniond Pose(const Json& v, const std::string& where) const {
    const Eigen::Vector3d p = Vector(Field(v, "position", where), where + ".position");
    const Json& q = Field(v, "quaternion", where);
    if (!q.is_array() || q.size() != 4) Fail(where + ".quaternion", "expected [qw, qx, qy, qz]");
    const std::string w = where + ".quaternion";
    const Eigen::Quaterniond r(Number(q[0], w + "[0]"), Number(q[1], w + "[1]"),
                               Number(q[2], w + "[2]"), Number(q[3], w + "[3]"));
    // Unit within what 17 written digits and a hand edit keep; normalised after.
    if (std::abs(r.norm() - 1.0) > 1e-6) Fail(w, "expected a unit quaternion");
    return DualQuaterniond::FromRotationTranslation(r.normalized(), p);
  }
  ErrorPair Errors(const Json& v, const std::string& where) const {
    return {Number(Field(v, "rms", where), where + ".rms"),
            Number(Field(v, "max", where), where + ".max")};
  }

 private:
  std::string path_;
};

// `markers`: label → {segment, local, site}, read in the file's order (ordered_json keeps it).
void ReadMarkers(const Reader& r, const Json& markers, Skeleton& skeleton) {
  if (!markers.is_object())
    r.Fail("markers", "expected an object of label → {segment, local, site}");
  std::set<std::string> segments, sites;
  for (const SegmentDef& s : skeleton.segments) segments.insert(s.name);
  for (const auto& [label, m] : markers.items()) {
    const std::string where = "markers[\"" + label + "\"]";
    if (label.empty()) r.Fail(where, "expected a marker label, got an empty one");
    SkeletonMarker marker;
    marker.label = label;
    marker.segment = r.String(m, "segment", where);
    if (!segments.count(marker.segment)) {
      r.Fail(where + ".segment", "'" + marker.segment + "' is not a segment of this skeleton");
    }
    marker.local = r.Vector(r.Field(m, "local", where), where + ".local");
    marker.site = r.String(m, "site", where);
    if (!IsMarkerSiteName(marker.site)) {
      r.Fail(where + ".site", "'" + marker.site +
                                  "' is not a marker site name (marker_ and then letters, digits, "
                                  "'_', '.' or '-')");
    }
    if (!sites.insert(marker.site).second) {
      r.Fail(where + ".site", "'" + marker.site + "' is another marker's site too");
    }
    skeleton.markers.push_back(std::move(marker));
  }
}

}  // namespace

std::string SkeletonToJson(const Skeleton& skeleton) {
  Json doc;
  doc["format"] = "humsynth.skeleton/1";
  doc["units"] = {{"length", "m"}, {"angle", "rad"}, {"time", "s"}};
  doc["source"] = skeleton.source;
  doc["reference_frame"] = {{"index", skeleton.reference_frame},
                            {"time", skeleton.reference_time_s}};
  doc["segments"] = Json::array();
  for (const SegmentDef& s : skeleton.segments) {
    Json segment{{"name", s.name}, {"parent", s.parent}};
    if (auto site = skeleton.frame_sites.find(s.name); site != skeleton.frame_sites.end()) {
      segment["frame"] = Pose(site->second);
    }
    doc["segments"].push_back(std::move(segment));
  }
  doc["joints"] = Json::array();
  for (const SkeletonJoint& j : skeleton.joints) {
    Json joint;
    joint["name"] = j.name;
    joint["type"] = std::string(JointTypeName(j.type));
    joint["parent"] = j.parent;
    joint["child"] = j.child;
    joint["center"] = Vec(j.center);
    joint["axes"] = Json::array();
    for (const Eigen::Vector3d& axis : j.axes) joint["axes"].push_back(Vec(axis));
    if (j.error) {
      joint["error"] = {{"dq", Pair(j.error->dq)},
                        {"position_m", Pair(j.error->position_m)},
                        {"rotation_rad", Pair(j.error->rotation_rad)}};
    }
    joint["frames_used"] = j.frames_used;
    joint["solve_seconds"] = j.solve_seconds;
    joint["hinge_ranges"] = Json::array();
    for (const HingeRange& r : j.hinge_ranges) {
      joint["hinge_ranges"].push_back({{"hinge", r.hinge}, {"min", r.min}, {"max", r.max}});
    }
    if (j.uncertainty) {
      const JointUncertainty& u = *j.uncertainty;
      joint["uncertainty"] = {{"centre_m", u.centre_m},
                              {"centre_direction", Vec(u.centre_direction)},
                              {"axes_rad", u.axes_rad},
                              {"line_m", u.line_m},
                              {"undetermined_directions", u.undetermined_directions}};
    }
    joint["observability"] = j.observability;
    doc["joints"].push_back(std::move(joint));
  }
  if (!skeleton.markers.empty()) {
    // Keyed by label, in the skeleton's order (the marker set's); ordered_json keeps it.
    Json markers = Json::object();
    for (const SkeletonMarker& m : skeleton.markers) {
      markers[m.label] = {{"segment", m.segment}, {"local", Vec(m.local)}, {"site", m.site}};
    }
    doc["markers"] = std::move(markers);
  }
  return doc.dump(2) + "\n";
}

Skeleton ParseSkeleton(const std::string& text, const std::string& path) {
  const Json doc = internal::ParseJson<Json>(text, path);
  const Reader r(path);
  if (r.String(doc, "format", "top level") != "humsynth.skeleton/1") {
    r.Fail("format", "expected \"humsynth.skeleton/1\"");
  }
  Skeleton skeleton;
  if (doc.contains("source") && doc["source"].is_string()) skeleton.source = doc["source"];
  const Json& ref = r.Field(doc, "reference_frame", "top level");
  skeleton.reference_frame =
      static_cast<int>(r.Number(r.Field(ref, "index", "reference_frame"), "reference_frame.index"));
  skeleton.reference_time_s =
      r.Number(r.Field(ref, "time", "reference_frame"), "reference_frame.time");
  const Json& segments = r.Field(doc, "segments", "top level");
  if (!segments.is_array()) r.Fail("segments", "expected a list");
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::string where = "segments[" + std::to_string(i) + "]";
    skeleton.segments.push_back(
        {r.String(segments[i], "name", where), r.String(segments[i], "parent", where)});
    if (segments[i].contains("frame")) {
      skeleton.frame_sites[skeleton.segments.back().name] =
          r.Pose(segments[i]["frame"], where + ".frame");
    }
  }
  const Json& joints = r.Field(doc, "joints", "top level");
  if (!joints.is_array()) r.Fail("joints", "expected a list");
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const Json& j = joints[i];
    const std::string where = "joints[" + std::to_string(i) + "]";
    SkeletonJoint joint;
    joint.name = r.String(j, "name", where);
    joint.type = ParseJointType(r.String(j, "type", where), path + ": " + where + ".type");
    joint.parent = r.String(j, "parent", where);
    joint.child = r.String(j, "child", where);
    joint.center = r.Vector(r.Field(j, "center", where), where + ".center");
    const Json& axes = r.Field(j, "axes", where);
    if (!axes.is_array()) r.Fail(where + ".axes", "expected a list of [x, y, z]");
    for (std::size_t k = 0; k < axes.size(); ++k) {
      joint.axes.push_back(r.Vector(axes[k], where + ".axes[" + std::to_string(k) + "]"));
    }
    try {
      joint.joint().Validate(1e-6);
    } catch (const std::invalid_argument& e) {
      r.Fail(where, e.what());
    }
    if (j.contains("error")) {
      const Json& e = j["error"];
      joint.error = JointErrors{
          r.Errors(r.Field(e, "dq", where + ".error"), where + ".error.dq"),
          r.Errors(r.Field(e, "position_m", where + ".error"), where + ".error.position_m"),
          r.Errors(r.Field(e, "rotation_rad", where + ".error"), where + ".error.rotation_rad")};
    }
    if (j.contains("frames_used")) {
      joint.frames_used = static_cast<int>(r.Number(j["frames_used"], where + ".frames_used"));
    }
    if (j.contains("solve_seconds")) {
      joint.solve_seconds = r.Number(j["solve_seconds"], where + ".solve_seconds");
    }
    if (j.contains("hinge_ranges") && j["hinge_ranges"].is_array()) {
      for (std::size_t k = 0; k < j["hinge_ranges"].size(); ++k) {
        const Json& h = j["hinge_ranges"][k];
        const std::string w = where + ".hinge_ranges[" + std::to_string(k) + "]";
        joint.hinge_ranges.push_back({r.String(h, "hinge", w), r.Number(r.Field(h, "min", w), w),
                                      r.Number(r.Field(h, "max", w), w)});
      }
    }
    if (j.contains("uncertainty")) {
      const Json& u = j["uncertainty"];
      const std::string w = where + ".uncertainty";
      JointUncertainty uncertainty;
      uncertainty.centre_m = r.Number(r.Field(u, "centre_m", w), w + ".centre_m");
      uncertainty.centre_direction =
          r.Vector(r.Field(u, "centre_direction", w), w + ".centre_direction");
      const Json& axes_rad = r.Field(u, "axes_rad", w);
      if (!axes_rad.is_array()) r.Fail(w + ".axes_rad", "expected a list of numbers");
      for (std::size_t k = 0; k < axes_rad.size(); ++k) {
        uncertainty.axes_rad.push_back(
            r.Number(axes_rad[k], w + ".axes_rad[" + std::to_string(k) + "]"));
      }
      uncertainty.line_m = r.Number(r.Field(u, "line_m", w), w + ".line_m");
      uncertainty.undetermined_directions = static_cast<int>(
          r.Number(r.Field(u, "undetermined_directions", w), w + ".undetermined_directions"));
      joint.uncertainty = uncertainty;
    }
    if (j.contains("observability") && j["observability"].is_array()) {
      for (const Json& o : j["observability"]) {
        if (o.is_string()) joint.observability.push_back(o);
      }
    }
    skeleton.joints.push_back(std::move(joint));
  }
  if (doc.contains("markers")) ReadMarkers(r, doc["markers"], skeleton);
  return skeleton;
}

Skeleton ReadSkeleton(const std::string& path) { return ParseSkeleton(ReadFileBytes(path), path); }

void WriteSkeleton(const std::string& path, const Skeleton& skeleton) {
  WriteFileAtomically(path, SkeletonToJson(skeleton));
}

}  // namespace humsynth::synth
