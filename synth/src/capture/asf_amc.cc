#include <humsynth/synth/capture/asf_amc.h>
#include <humsynth/synth/base/atomic_file.h>
#include <humsynth/synth/model/body_model.h>
#include <humsynth/synth/base/input_error.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace humsynth::synth {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
// More bones or frames than this is a corrupt file, not a capture (CMU has 31 bones).
constexpr int kMaxBones = 1000;

// Lines of a text file with their 1-based numbers, comments (#) and blank lines skipped.
struct TextLine {
  int number;
  std::vector<std::string> words;
};

std::vector<TextLine> Lines(std::string_view text) {
  std::vector<TextLine> lines;
  int number = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    ++number;
    std::string line(text.substr(start, end - start));
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream in(line);
    TextLine l{number, {}};
    for (std::string w; in >> w;) l.words.push_back(w);
    if (!l.words.empty()) lines.push_back(std::move(l));
    start = end + 1;
  }
  return lines;
}

[[noreturn]] void Fail(const std::string& path, int line, const std::string& what) {
  throw InputError(path + ": line " + std::to_string(line) + ": " + what);
}

double Number(const std::string& word, const std::string& path, int line) {
  char* end = nullptr;
  const double v = std::strtod(word.c_str(), &end);
  if (end == word.c_str() || *end != '\0' || !std::isfinite(v)) {
    Fail(path, line, "'" + word + "' is not a finite number");
  }
  return v;
}

Eigen::Matrix3d EulerXyz(const Eigen::Vector3d& degrees) {
  return (Eigen::AngleAxisd(degrees.z() * kDeg, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(degrees.y() * kDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(degrees.x() * kDeg, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

int DofIndex(const std::string& word) {
  static const char* kNames[] = {"rx", "ry", "rz", "tx", "ty", "tz"};
  std::string lower = word;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  for (int i = 0; i < 6; ++i) {
    if (lower == kNames[i]) return i;
  }
  return -1;
}

}  // namespace

int AsfSkeleton::BoneIndex(std::string_view name) const {
  for (std::size_t i = 0; i < bones.size(); ++i) {
    if (bones[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

AsfSkeleton ParseAsf(std::string_view text, const std::string& path) {
  AsfSkeleton skeleton;
  skeleton.path = path;
  AsfBone root;
  root.name = "root";
  std::vector<AsfBone> bones;
  std::vector<std::pair<std::string, std::string>> edges;  // parent, child
  const std::vector<TextLine> lines = Lines(text);
  std::string section;
  bool in_bone = false;
  AsfBone bone;
  double length_unit = 0.45;
  int bone_line = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const TextLine& l = lines[i];
    const std::string& key = l.words[0];
    if (key[0] == ':') {
      section = key;
      if (section == ":units" || section == ":root" || section == ":bonedata" ||
          section == ":hierarchy" || section == ":documentation") {
        continue;
      }
      continue;  // :version, :name and others carry nothing we use
    }
    if (section == ":units") {
      if (key == "length" && l.words.size() >= 2) length_unit = Number(l.words[1], path, l.number);
      if (key == "angle" && l.words.size() >= 2 && l.words[1] != "deg") {
        Fail(path, l.number, "angles in '" + l.words[1] + "': only degrees are supported");
      }
    } else if (section == ":root") {
      if (key == "order") {
        for (std::size_t w = 1; w < l.words.size(); ++w) {
          const int dof = DofIndex(l.words[w]);
          if (dof < 0) Fail(path, l.number, "unknown root channel '" + l.words[w] + "'");
          root.dof.push_back(dof);
        }
      } else if (key == "axis" && l.words.size() >= 2 && l.words[1] != "XYZ") {
        Fail(path, l.number, "root axis order '" + l.words[1] + "': only XYZ is supported");
      }
    } else if (section == ":bonedata") {
      if (key == "begin") {
        if (in_bone) Fail(path, l.number, "'begin' inside a bone (missing 'end')");
        in_bone = true;
        bone = AsfBone{};
        bone_line = l.number;
      } else if (key == "end") {
        if (!in_bone) Fail(path, l.number, "'end' without 'begin'");
        if (bone.name.empty()) Fail(path, bone_line, "bone without a name");
        if (!(bone.direction.norm() > 0.5))
          Fail(path, bone_line, "bone '" + bone.name + "' has no direction");
        bone.direction.normalize();
        bones.push_back(bone);
        if (bones.size() > kMaxBones) Fail(path, l.number, "more than 1000 bones");
        in_bone = false;
      } else if (!in_bone) {
        Fail(path, l.number, "'" + key + "' outside a bone's begin … end");
      } else if (key == "name" && l.words.size() >= 2) {
        bone.name = l.words[1];
      } else if (key == "direction" && l.words.size() >= 4) {
        bone.direction = {Number(l.words[1], path, l.number), Number(l.words[2], path, l.number),
                          Number(l.words[3], path, l.number)};
      } else if (key == "length" && l.words.size() >= 2) {
        bone.length_m = Number(l.words[1], path, l.number);
      } else if (key == "axis" && l.words.size() >= 4) {
        if (l.words.size() >= 5 && l.words[4] != "XYZ") {
          Fail(path, l.number, "axis order '" + l.words[4] + "': only XYZ is supported");
        }
        bone.axis =
            EulerXyz({Number(l.words[1], path, l.number), Number(l.words[2], path, l.number),
                      Number(l.words[3], path, l.number)});
      } else if (key == "dof") {
        for (std::size_t w = 1; w < l.words.size(); ++w) {
          const int dof = DofIndex(l.words[w]);
          if (dof < 0)
            Fail(path, l.number, "unknown dof '" + l.words[w] + "' of bone '" + bone.name + "'");
          bone.dof.push_back(dof);
        }
      }
      // id, limits, bodymass, cofmass: not needed.
    } else if (section == ":hierarchy") {
      if (key == "begin" || key == "end") continue;
      for (std::size_t w = 1; w < l.words.size(); ++w) edges.emplace_back(key, l.words[w]);
    }
  }
  if (in_bone) Fail(path, lines.empty() ? 1 : lines.back().number, "the last bone has no 'end'");
  if (bones.empty()) throw InputError(path + ": no :bonedata bones: not an ASF skeleton");
  if (edges.empty()) throw InputError(path + ": no :hierarchy: the bones are not connected");
  if (!(length_unit > 0)) throw InputError(path + ": :units length must be positive");
  skeleton.metres_per_unit = 0.0254 / length_unit;

  // Order the bones parents first from the root, following the hierarchy.
  skeleton.bones.push_back(root);
  for (std::size_t done = 0; done < skeleton.bones.size(); ++done) {
    const std::string parent = skeleton.bones[done].name;
    for (const auto& [p, child] : edges) {
      if (p != parent) continue;
      const auto it = std::find_if(bones.begin(), bones.end(),
                                   [&](const AsfBone& b) { return b.name == child; });
      if (it == bones.end()) {
        throw InputError(path + ": :hierarchy names bone '" + child + "', which :bonedata lacks");
      }
      if (skeleton.BoneIndex(child) >= 0) {
        throw InputError(path + ": :hierarchy lists bone '" + child + "' twice");
      }
      AsfBone b = *it;
      b.parent = static_cast<int>(done);
      b.length_m *= skeleton.metres_per_unit;
      skeleton.bones.push_back(b);
    }
  }
  if (skeleton.bones.size() != bones.size() + 1) {
    skeleton.notes.push_back(std::to_string(bones.size() + 1 - skeleton.bones.size()) +
                             " bones are not reachable from the root in :hierarchy: ignored");
  }
  return skeleton;
}

AsfSkeleton ReadAsf(const std::string& path) { return ParseAsf(ReadFileBytes(path), path); }

AmcMotion ParseAmc(std::string_view text, const std::string& path, const AsfSkeleton& skeleton,
                   double rate_hz) {
  if (!(rate_hz > 0)) throw InputError(path + ": the frame rate must be positive");
  AmcMotion motion;
  motion.path = path;
  motion.rate_hz = rate_hz;
  const std::vector<TextLine> lines = Lines(text);
  for (const TextLine& l : lines) {
    const std::string& key = l.words[0];
    if (key[0] == ':') continue;  // :FULLY-SPECIFIED, :DEGREES
    if (std::isdigit(static_cast<unsigned char>(key[0]))) {
      if (l.words.size() != 1) Fail(path, l.number, "a frame number line holds one number");
      const double n = Number(key, path, l.number);
      if (n != static_cast<double>(motion.frame_count + 1)) {
        Fail(path, l.number,
             "frame " + key + " follows frame " + std::to_string(motion.frame_count) +
                 " (frames must count up from 1)");
      }
      motion.values.emplace_back(skeleton.bones.size());
      ++motion.frame_count;
      continue;
    }
    if (motion.frame_count == 0)
      Fail(path, l.number, "'" + key + "' before the first frame number");
    const int bone = skeleton.BoneIndex(key);
    if (bone < 0)
      Fail(path, l.number, "bone '" + key + "' is not in the skeleton " + skeleton.path);
    const std::size_t expected = skeleton.bones[bone].dof.size();
    if (l.words.size() - 1 != expected) {
      Fail(path, l.number,
           "bone '" + key + "' has " + std::to_string(expected) + " dof, the line gives " +
               std::to_string(l.words.size() - 1) + " values");
    }
    std::vector<double>& values = motion.values.back()[bone];
    values.clear();
    for (std::size_t w = 1; w < l.words.size(); ++w)
      values.push_back(Number(l.words[w], path, l.number));
  }
  if (motion.frame_count == 0) throw InputError(path + ": no frames: not an AMC motion");
  // A bone missing from a frame keeps its rest pose; say so once.
  int missing = 0;
  for (const auto& frame : motion.values) {
    for (std::size_t b = 0; b < frame.size(); ++b) {
      missing += frame[b].size() != skeleton.bones[b].dof.size();
    }
  }
  if (missing > 0) {
    motion.notes.push_back(std::to_string(missing) +
                           " bone lines missing across frames: those bones "
                           "keep their rest pose there");
  }
  motion.notes.push_back("AMC has no frame rate: " + std::to_string(rate_hz) + " Hz assumed");
  return motion;
}

AmcMotion ReadAmc(const std::string& path, const AsfSkeleton& skeleton, double rate_hz) {
  return ParseAmc(ReadFileBytes(path), path, skeleton, rate_hz);
}

std::string FindAsfFor(const std::string& amc_path) {
  namespace fs = std::filesystem;
  const fs::path amc(amc_path);
  const fs::path same = fs::path(amc).replace_extension(".asf");
  if (fs::exists(same)) return same.string();
  std::vector<fs::path> asfs;
  const fs::path dir = amc.has_parent_path() ? amc.parent_path() : fs::path(".");
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(dir, error)) {
    std::string e = entry.path().extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
    if (e == ".asf") asfs.push_back(entry.path());
  }
  if (asfs.size() == 1) return asfs[0].string();
  const std::string stem = amc.stem().string();
  const std::string subject = stem.substr(0, stem.find('_'));
  std::vector<fs::path> matching;
  for (const fs::path& p : asfs) {
    const std::string s = p.stem().string();
    if (s.rfind(subject, 0) == 0 &&
        (s.size() == subject.size() ||
         !std::isdigit(static_cast<unsigned char>(s[subject.size()])))) {
      matching.push_back(p);
    }
  }
  if (matching.size() == 1) return matching[0].string();
  throw InputError(amc_path + ": cannot tell which .asf skeleton goes with it (" +
                   std::to_string(matching.empty() ? asfs.size() : matching.size()) +
                   " candidates in " + dir.string() + "); put <name>.asf beside it");
}

std::vector<DualQuaterniond> BonePoses(const AsfSkeleton& skeleton, const AmcMotion& motion,
                                       int frame) {
  const std::size_t n = skeleton.bones.size();
  std::vector<Eigen::Matrix3d> rotation(n);
  std::vector<Eigen::Vector3d> start(n), end(n);
  for (std::size_t b = 0; b < n; ++b) {
    const AsfBone& bone = skeleton.bones[b];
    const std::vector<double>& v = motion.values[frame][b];
    Eigen::Vector3d angles = Eigen::Vector3d::Zero();
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < v.size() && k < bone.dof.size(); ++k) {
      if (bone.dof[k] < 3)
        angles[bone.dof[k]] = v[k];
      else
        translation[bone.dof[k] - 3] = v[k];
    }
    const Eigen::Matrix3d local = bone.axis * EulerXyz(angles) * bone.axis.transpose();
    if (bone.parent < 0) {
      rotation[b] = local;
      start[b] = translation * skeleton.metres_per_unit;
      end[b] = start[b];
    } else {
      rotation[b] = rotation[bone.parent] * local;
      start[b] = end[bone.parent];
      end[b] = start[b] + rotation[b] * (bone.direction * bone.length_m);
    }
  }
  std::vector<DualQuaterniond> poses(n);
  for (std::size_t b = 0; b < n; ++b) {
    poses[b] = DualQuaterniond::FromRotationTranslation(
        Eigen::Quaterniond(rotation[b]).normalized(), start[b]);
  }
  return poses;
}

std::vector<std::pair<std::string, std::string>> CmuAsfMapping() {
  return {{"pelvis", "root"},          {"thorax", "thorax"},     {"head", "head"},
          {"upper_arm_l", "lhumerus"}, {"forearm_l", "lradius"}, {"hand_l", "lhand"},
          {"upper_arm_r", "rhumerus"}, {"forearm_r", "rradius"}, {"hand_r", "rhand"},
          {"thigh_l", "lfemur"},       {"shank_l", "ltibia"},    {"foot_l", "lfoot"},
          {"thigh_r", "rfemur"},       {"shank_r", "rtibia"},    {"foot_r", "rfoot"}};
}

SegmentFrames SegmentFramesFromAsfAmc(const AsfSkeleton& skeleton, const AmcMotion& motion, char up,
                                      int reference_frame) {
  if (reference_frame < 0 || reference_frame >= motion.frame_count) {
    throw InputError(motion.path + ": --reference-frame " + std::to_string(reference_frame) +
                     " is outside the capture's frames 0.." +
                     std::to_string(motion.frame_count - 1));
  }
  const Eigen::Quaterniond to_world(UpAxisRotation(up));
  const DualQuaterniond world = DualQuaterniond::FromRotation(to_world);
  SegmentFrames out;
  out.source = motion.path;
  out.rate_hz = motion.rate_hz;
  out.frame_count = motion.frame_count;
  out.reference_frame = reference_frame;
  std::vector<std::vector<DualQuaterniond>> poses(motion.frame_count);
  for (int f = 0; f < motion.frame_count; ++f) poses[f] = BonePoses(skeleton, motion, f);
  for (const SegmentDef& segment : Segments()) {
    std::string bone_name;
    for (const auto& [s, b] : CmuAsfMapping()) {
      if (s == segment.name) bone_name = b;
    }
    const int bone = skeleton.BoneIndex(bone_name);
    if (bone < 0) {
      out.messages.push_back(segment.name + ": bone '" + bone_name + "' not in " + skeleton.path);
      continue;
    }
    SegmentTrack track;
    track.name = segment.name;
    track.tracked.assign(motion.frame_count, 1);
    track.residual_m.assign(motion.frame_count, 0.0);
    // World-aligned at the reference: keep the bone's origin, undo its reference rotation.
    const Eigen::Quaterniond ref =
        (to_world * poses[reference_frame][bone].rotation()).normalized();
    for (int f = 0; f < motion.frame_count; ++f) {
      const DualQuaterniond p = world * poses[f][bone];
      track.pose.push_back(DualQuaterniond::FromRotationTranslation(
          (p.rotation() * ref.conjugate()).normalized(), p.translation()));
    }
    out.segments.push_back(std::move(track));
  }
  return out;
}

}  // namespace humsynth::synth
