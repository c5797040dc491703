// BVH (Biovision hierarchy): HIERARCHY with ROOT / JOINT / End Site blocks, then MOTION with one
// line of channel values per frame.
//
// Pose of a joint (this reader's contract, and what the tests check by hand):
//   T_world_joint = T_world_parent · Translation(offset) · C_1 · C_2 · … · C_n
// with C_k the joint's channels in file order: a translation along the named axis (file units ×
// metres_per_unit) or a right-handed rotation by the value in degrees about the named local axis.
// So "Zrotation Xrotation Yrotation" is R = Rz · Rx · Ry (intrinsic, first listed outermost).

#include <humsynth/synth/base/atomic_file.h>
#include <humsynth/synth/model/body_model.h>
#include <humsynth/synth/capture/bvh.h>
#include <humsynth/synth/base/input_error.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <system_error>

#include "base/internal/text_format.h"

namespace humsynth::synth {
namespace {

constexpr double kDegree = M_PI / 180.0;
constexpr int kMaxDepth = 256;  // deeper nesting is not a skeleton; stops runaway recursion

struct Token {
  std::string_view text;
  int line = 0;
};

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f'; }

/// Whitespace-separated tokens of the hierarchy, braces always on their own, with line numbers.
class Scanner {
 public:
  explicit Scanner(std::string_view text) : text_(text) {}

  bool next(Token& token) {
    skipSpace();
    if (pos_ >= text_.size()) return false;
    const std::size_t start = pos_;
    if (text_[pos_] == '{' || text_[pos_] == '}') {
      ++pos_;
    } else {
      while (pos_ < text_.size() && !IsSpace(text_[pos_]) && text_[pos_] != '{' &&
             text_[pos_] != '}') {
        ++pos_;
      }
    }
    token = {text_.substr(start, pos_ - start), line_};
    return true;
  }
  bool peek(Token& token) {
    const std::size_t pos = pos_;
    const int line = line_;
    const bool ok = next(token);
    pos_ = pos;
    line_ = line;
    return ok;
  }
  std::size_t pos() const { return pos_; }
  int line() const { return line_; }

 private:
  void skipSpace() {
    while (pos_ < text_.size() && IsSpace(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

bool ParseFinite(std::string_view s, double& value) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  return ec == std::errc() && end == s.data() + s.size() && std::isfinite(value);
}

bool ChannelFromName(std::string_view name, BvhChannel& channel) {
  static constexpr std::pair<std::string_view, BvhChannel> kNames[] = {
      {"Xposition", BvhChannel::kXposition}, {"Yposition", BvhChannel::kYposition},
      {"Zposition", BvhChannel::kZposition}, {"Xrotation", BvhChannel::kXrotation},
      {"Yrotation", BvhChannel::kYrotation}, {"Zrotation", BvhChannel::kZrotation}};
  for (const auto& [n, c] : kNames) {
    if (n == name) {
      channel = c;
      return true;
    }
  }
  return false;
}

Eigen::Vector3d ChannelAxis(BvhChannel channel) {
  switch (channel) {
    case BvhChannel::kXposition:
    case BvhChannel::kXrotation:
      return Eigen::Vector3d::UnitX();
    case BvhChannel::kYposition:
    case BvhChannel::kYrotation:
      return Eigen::Vector3d::UnitY();
    case BvhChannel::kZposition:
    case BvhChannel::kZrotation:
      break;
  }
  return Eigen::Vector3d::UnitZ();
}

bool IsRotation(BvhChannel channel) {
  return channel == BvhChannel::kXrotation || channel == BvhChannel::kYrotation ||
         channel == BvhChannel::kZrotation;
}

class HierarchyParser {
 public:
  HierarchyParser(Scanner& scanner, const std::string& path, BvhMotion& motion)
      : scanner_(scanner), path_(path), motion_(motion) {}

  /// Reads from HIERARCHY up to and including MOTION.
  void parse() {
    Token token;
    if (!scanner_.next(token) || token.text != "HIERARCHY") {
      fail(token.line > 0 ? token.line : 1,
           "expected 'HIERARCHY' to start a BVH file, got '" + std::string(token.text) + "'");
    }
    while (true) {
      if (!scanner_.next(token)) {
        fail(scanner_.line(), "the file ends before its MOTION section");
      }
      if (token.text == "MOTION") break;
      if (token.text != "ROOT") {
        fail(token.line, "expected ROOT or MOTION, got '" + std::string(token.text) + "'");
      }
      parseJoint(token, -1, false, 0);
    }
    if (motion_.joints.empty()) fail(token.line, "MOTION before any ROOT joint");
  }

 private:
  [[noreturn]] void fail(int line, const std::string& what) const {
    throw InputError(path_ + ": line " + std::to_string(line) + ": " + what);
  }

  double number(const char* what, const std::string& joint) {
    Token token;
    if (!scanner_.next(token)) fail(scanner_.line(), std::string("the file ends inside ") + what);
    double value = 0.0;
    if (!ParseFinite(token.text, value)) {
      fail(token.line, std::string(what) + " of " + joint + ": '" + std::string(token.text) +
                           "' is not a finite number");
    }
    return value;
  }

  void parseJoint(const Token& keyword, int parent, bool end_site, int depth) {
    if (depth > kMaxDepth) fail(keyword.line, "joints nested more than 256 deep");
    Token token;
    BvhJoint joint;
    joint.parent = parent;
    joint.end_site = end_site;
    if (end_site) {
      if (!scanner_.next(token) || token.text != "Site") {
        fail(keyword.line, "expected 'End Site'");
      }
      joint.name = motion_.joints[parent].name + "_end";
    } else {
      if (!scanner_.next(token) || token.line != keyword.line || token.text == "{" ||
          token.text == "}") {
        fail(keyword.line, std::string(keyword.text) + " without a name");
      }
      joint.name = std::string(token.text);
    }
    const std::string what = end_site ? "End Site of " + motion_.joints[parent].name
                                      : std::string(keyword.text) + " " + joint.name;
    if (!scanner_.next(token) || token.text != "{") {
      fail(token.line ? token.line : keyword.line,
           "expected '{' after " + what + ", got '" + std::string(token.text) + "'");
    }
    const int opened = token.line;
    const int index = static_cast<int>(motion_.joints.size());
    motion_.joints.push_back(joint);
    while (true) {
      if (!scanner_.next(token)) {
        fail(scanner_.line(),
             "missing '}' closing " + what + " (opened at line " + std::to_string(opened) + ")");
      }
      if (token.text == "}") return;
      if (token.text == "OFFSET") {
        Eigen::Vector3d offset;
        for (int axis = 0; axis < 3; ++axis) offset[axis] = number("OFFSET", what);
        motion_.joints[index].offset = offset;
      } else if (token.text == "CHANNELS") {
        if (end_site) fail(token.line, "CHANNELS inside " + what);
        parseChannels(token, index, what);
      } else if (token.text == "JOINT") {
        if (end_site) fail(token.line, "JOINT inside " + what);
        parseJoint(token, index, false, depth + 1);
      } else if (token.text == "End") {
        if (end_site) fail(token.line, "End Site inside " + what);
        parseJoint(token, index, true, depth + 1);
      } else if (token.text == "MOTION" || token.text == "ROOT") {
        fail(token.line, "missing '}' closing " + what + " (opened at line " +
                             std::to_string(opened) + ") before " + std::string(token.text));
      } else {
        fail(token.line, "unexpected '" + std::string(token.text) + "' in " + what);
      }
    }
  }

  void parseChannels(const Token& keyword, int index, const std::string& what) {
    Token token;
    if (!scanner_.next(token) || token.line != keyword.line) {
      fail(keyword.line, "CHANNELS without a count in " + what);
    }
    double count = 0.0;
    if (!ParseFinite(token.text, count) || count != std::floor(count) || count < 0 || count > 6) {
      fail(token.line,
           "CHANNELS count '" + std::string(token.text) + "' in " + what + " is not 0 to 6");
    }
    BvhJoint& joint = motion_.joints[index];
    if (!joint.channels.empty()) fail(keyword.line, "a second CHANNELS line in " + what);
    const int n = static_cast<int>(count);
    for (int i = 0; i < n; ++i) {
      if (!scanner_.peek(token) || token.line != keyword.line) {
        fail(keyword.line, "CHANNELS says " + std::to_string(n) + " but the line lists " +
                               std::to_string(i) + " channel names (" + what + ")");
      }
      scanner_.next(token);
      BvhChannel channel;
      if (!ChannelFromName(token.text, channel)) {
        fail(token.line, "unknown channel name '" + std::string(token.text) + "' in " + what +
                             " (expected X/Y/Z position or rotation)");
      }
      joint.channels.push_back(channel);
    }
    BvhChannel extra;
    if (scanner_.peek(token) && token.line == keyword.line) {
      if (ChannelFromName(token.text, extra)) {
        fail(keyword.line, "CHANNELS says " + std::to_string(n) +
                               " but the line lists more channel names (" + what + ")");
      }
      fail(token.line, "unexpected '" + std::string(token.text) + "' after the " +
                           std::to_string(n) + " channels of " + what);
    }
    joint.first_channel = motion_.channel_count;
    motion_.channel_count += n;
  }

  Scanner& scanner_;
  const std::string& path_;
  BvhMotion& motion_;
};

/// Length units a BVH skeleton is written in, for the guess from its standing height.
struct LengthUnit {
  const char* name;
  double metres;
};
constexpr LengthUnit kLengthUnits[] = {
    {"metres", 1.0},
    {"centimetres", 0.01},
    {"millimetres", 0.001},
    {"inches", 0.0254},
    // The CMU ASF unit: `length 0.45` means 0.45 units per inch.
    {"the CMU ASF unit (1/0.45 in = 0.05644 m)", 0.0254 / 0.45},
};

/// The extent of the rest pose (all channels zero: offsets only), in file units.
double RestHeight(const BvhMotion& motion) {
  std::vector<Eigen::Vector3d> position(motion.joints.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (std::size_t j = 0; j < motion.joints.size(); ++j) {
    const BvhJoint& joint = motion.joints[j];
    position[j] = joint.parent < 0 ? joint.offset : position[joint.parent] + joint.offset;
    lo = lo.cwiseMin(position[j]);
    hi = hi.cwiseMax(position[j]);
  }
  // The tallest extent is the height for a standing pose (a T-pose's arm span is about the same).
  return (hi - lo).maxCoeff();
}

std::string Shortest(double value) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return ec == std::errc() ? std::string(buffer, end) : std::string("?");
}

/// The joint's pose in its parent's frame at `frame`.
void LocalPose(const BvhMotion& motion, int frame, int j, Eigen::Quaterniond& q,
               Eigen::Vector3d& t) {
  const BvhJoint& joint = motion.joints[j];
  q.setIdentity();
  t = joint.offset;
  const double* v = motion.values.data() + static_cast<std::size_t>(frame) * motion.channel_count +
                    joint.first_channel;
  for (std::size_t i = 0; i < joint.channels.size(); ++i) {
    const BvhChannel channel = joint.channels[i];
    const Eigen::Vector3d axis = ChannelAxis(channel);
    if (IsRotation(channel)) {
      q = q * Eigen::Quaterniond(Eigen::AngleAxisd(v[i] * kDegree, axis));
    } else {
      t += q * (axis * (v[i] * motion.metres_per_unit));
    }
  }
}

/// world ← joint for every joint at `frame` (parents come before children).
void AllJointPoses(const BvhMotion& motion, int frame, std::vector<Eigen::Quaterniond>& q,
                   std::vector<Eigen::Vector3d>& t) {
  q.resize(motion.joints.size());
  t.resize(motion.joints.size());
  for (std::size_t j = 0; j < motion.joints.size(); ++j) {
    Eigen::Quaterniond q_local;
    Eigen::Vector3d t_local;
    LocalPose(motion, frame, static_cast<int>(j), q_local, t_local);
    const int parent = motion.joints[j].parent;
    if (parent < 0) {
      q[j] = q_local;
      t[j] = t_local;
    } else {
      q[j] = q[parent] * q_local;
      t[j] = q[parent] * t_local + t[parent];
    }
  }
}

}  // namespace

int BvhMotion::JointIndex(std::string_view name) const {
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].name == name) return static_cast<int>(j);
  }
  return -1;
}

DualQuaterniond BvhMotion::JointPose(int frame, int joint) const {
  if (frame < 0 || frame >= frame_count) {
    throw std::invalid_argument(path + ": frame " + std::to_string(frame) + " is outside 0.." +
                                std::to_string(frame_count - 1));
  }
  if (joint < 0 || joint >= static_cast<int>(joints.size())) {
    throw std::invalid_argument(path + ": joint " + std::to_string(joint) + " is outside 0.." +
                                std::to_string(joints.size()) + "-1");
  }
  // T = T_world_parent · T_parent_joint, walked from the joint up to its root.
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (int j = joint; j >= 0; j = joints[j].parent) {
    Eigen::Quaterniond q_local;
    Eigen::Vector3d t_local;
    LocalPose(*this, frame, j, q_local, t_local);
    t = q_local * t + t_local;
    q = q_local * q;
  }
  return DualQuaterniond::FromRotationTranslation(q.normalized(), t);
}

BvhMotion ReadBvh(const std::string& path, double metres_per_unit) {
  return ParseBvh(ReadFileBytes(path), path, metres_per_unit);
}

BvhMotion ParseBvh(std::string_view text, const std::string& path, double metres_per_unit) {
  if (!(metres_per_unit >= 0.0) || !std::isfinite(metres_per_unit)) {
    throw InputError(path + ": metres per unit " + Shortest(metres_per_unit) +
                     " is not positive (0 guesses it from the skeleton's height)");
  }
  BvhMotion motion;
  motion.path = path;
  Scanner scanner(text);
  HierarchyParser(scanner, path, motion).parse();

  auto fail = [&](int line, const std::string& what) {
    throw InputError(path + ": line " + std::to_string(line) + ": " + what);
  };

  // Frames: N
  Token token;
  if (!scanner.next(token) || token.text != "Frames:") {
    fail(token.line ? token.line : scanner.line(),
         "expected 'Frames:' after MOTION, got '" + std::string(token.text) + "'");
  }
  const int frames_line = token.line;
  double frames = 0.0;
  if (!scanner.next(token) || !ParseFinite(token.text, frames) || frames < 0 ||
      frames != std::floor(frames)) {
    fail(frames_line, "Frames: '" + std::string(token.text) + "' is not a frame count");
  }
  // Every frame needs at least 2 bytes per channel ("0 "): refuse counts the text cannot hold
  // before anything is sized from them.
  const double bytes_left = static_cast<double>(text.size() - scanner.pos());
  if (frames > 2e9 || frames * std::max(motion.channel_count, 1) * 2.0 > bytes_left + 2.0) {
    fail(frames_line, "Frames: " + std::string(token.text) + " with " +
                          std::to_string(motion.channel_count) + " channels cannot fit in the " +
                          Shortest(bytes_left) + " bytes that follow");
  }
  motion.frame_count = static_cast<int>(frames);

  // Frame Time: t
  Token frame_token;
  if (!scanner.next(frame_token) || frame_token.text != "Frame" || !scanner.next(token) ||
      token.text != "Time:") {
    fail(frame_token.line ? frame_token.line : scanner.line(), "expected 'Frame Time:'");
  }
  const int time_line = token.line;
  if (!scanner.next(token) || token.line != time_line ||
      !ParseFinite(token.text, motion.frame_time_s)) {
    fail(time_line, "Frame Time: '" + std::string(token.text) + "' is not a finite number");
  }
  if (motion.frame_time_s <= 0.0) {
    fail(time_line, "Frame Time: " + std::string(token.text) + " s is not positive");
  }

  // One line of channel_count values per frame. The rest of the Frame Time line must be blank.
  std::size_t pos = scanner.pos();
  int line_number = time_line;
  const std::size_t per_frame = static_cast<std::size_t>(motion.channel_count);
  motion.values.reserve(static_cast<std::size_t>(motion.frame_count) * per_frame);
  int lines_read = 0;
  bool first = true;
  while (pos < text.size() || first) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    const int number = first ? time_line : ++line_number;
    const bool trailing_of_time_line = first;
    first = false;
    // Split on whitespace and parse.
    std::size_t i = 0;
    std::size_t count = 0;
    const std::size_t before = motion.values.size();
    while (true) {
      while (i < line.size() && IsSpace(line[i])) ++i;
      if (i >= line.size()) break;
      std::size_t j = i;
      while (j < line.size() && !IsSpace(line[j])) ++j;
      const std::string_view cell = line.substr(i, j - i);
      if (trailing_of_time_line)
        fail(number, "unexpected '" + std::string(cell) + "' after Frame Time");
      if (lines_read >= motion.frame_count) {
        fail(number, "more lines of values than Frames: " + std::to_string(motion.frame_count));
      }
      double value = 0.0;
      if (!ParseFinite(cell, value)) {
        fail(number, "value " + std::to_string(count + 1) + ": '" + std::string(cell) +
                         "' is not a finite number");
      }
      if (count >= per_frame) {
        fail(number,
             "expected " + std::to_string(per_frame) + " values (one per channel), got more");
      }
      motion.values.push_back(value);
      ++count;
      i = j;
    }
    if (count == 0) continue;  // blank line
    if (count != per_frame) {
      motion.values.resize(before);
      fail(number, "expected " + std::to_string(per_frame) + " values (one per channel), got " +
                       std::to_string(count));
    }
    ++lines_read;
  }
  if (lines_read != motion.frame_count) {
    fail(line_number, "Frames: " + std::to_string(motion.frame_count) + " (line " +
                          std::to_string(frames_line) + ") but the file ends after " +
                          std::to_string(lines_read) + " lines of values");
  }

  // Length unit.
  if (metres_per_unit == 0.0) {
    const double height = RestHeight(motion);
    if (!(height > 0.0)) {
      metres_per_unit = 1.0;
      motion.notes.push_back(
          "the skeleton has no extent to guess its length unit from: took "
          "metres");
    } else {
      // The unit that makes the rest pose closest (in ratio) to a 1.7 m person.
      const LengthUnit* best = &kLengthUnits[0];
      for (const LengthUnit& unit : kLengthUnits) {
        if (std::fabs(std::log(height * unit.metres / 1.7)) <
            std::fabs(std::log(height * best->metres / 1.7))) {
          best = &unit;
        }
      }
      metres_per_unit = best->metres;
      motion.notes.push_back("guessed the length unit from the rest pose's height of " +
                             Shortest(std::round(height * 100) / 100) +
                             " file units: " + best->name + ", a " +
                             Shortest(std::round(height * best->metres * 100) / 100) +
                             " m skeleton (pass the unit explicitly if that is wrong)");
    }
  }
  motion.metres_per_unit = metres_per_unit;
  for (BvhJoint& joint : motion.joints) joint.offset *= metres_per_unit;
  return motion;
}

BvhMapping CmuBvhMapping() {
  // In the CMU conversion each BVH joint sits at the proximal end of the ASF bone it rotates:
  // LeftHip is at the hip centre and turns the femur, LeftKnee turns the tibia, LeftAnkle the
  // foot. Chest2 carries the collars and the neck (the thorax); lowerneck, at the same point,
  // only turns the neck. lhand sits at the wrist (offset 0 from LeftWrist) below it, so its frame
  // carries every rotation that moves the hand.
  return {{{"pelvis", "Hips"},
           {"thorax", "Chest2"},
           {"head", "Head"},
           {"upper_arm_l", "LeftShoulder"},
           {"forearm_l", "LeftElbow"},
           {"hand_l", "lhand"},
           {"upper_arm_r", "RightShoulder"},
           {"forearm_r", "RightElbow"},
           {"hand_r", "rhand"},
           {"thigh_l", "LeftHip"},
           {"shank_l", "LeftKnee"},
           {"foot_l", "LeftAnkle"},
           {"thigh_r", "RightHip"},
           {"shank_r", "RightKnee"},
           {"foot_r", "RightAnkle"}}};
}

BvhMapping ReadBvhMapping(const std::string& path) {
  const std::string text = ReadFileBytes(path);
  const nlohmann::json json = internal::ParseJson(text, path);
  if (!json.is_object()) throw InputError(path + ": expected a JSON object at the top");
  const auto format = json.find("format");
  if (format == json.end() || !format->is_string() || *format != "humsynth.bvhmap/1") {
    throw InputError(path + ": \"format\" must be \"humsynth.bvhmap/1\", got " +
                     (format == json.end() ? std::string("nothing") : format->dump()));
  }
  const auto segments = json.find("segments");
  if (segments == json.end() || !segments->is_object()) {
    throw InputError(path + ": \"segments\" must be an object from segment name to BVH joint");
  }
  BvhMapping mapping;
  for (const auto& [segment, joint] : segments->items()) {
    if (SegmentIndex(segment) < 0) {
      throw InputError(path + ": segments: unknown segment \"" + segment +
                       "\" (expected pelvis, thorax, head, upper_arm_l, …, foot_r)");
    }
    if (!joint.is_string()) {
      throw InputError(path + ": segments: \"" + segment +
                       "\" must name a BVH joint (a string), got " + joint.dump());
    }
    mapping.segment_joint.emplace_back(segment, joint.get<std::string>());
  }
  return mapping;
}

SegmentFrames SegmentFramesFromBvh(const BvhMotion& motion, const BvhMapping& mapping, char up,
                                   int reference_frame) {
  const Eigen::Matrix3d R_world_file = UpAxisRotation(up);
  const Eigen::Quaterniond q_world_file(R_world_file);
  if (reference_frame < 0 || reference_frame >= motion.frame_count) {
    throw InputError(motion.path + ": reference frame " + std::to_string(reference_frame) +
                     " is outside the capture's frames 0.." +
                     std::to_string(motion.frame_count - 1));
  }
  SegmentFrames frames;
  frames.source = motion.path;
  frames.rate_hz = motion.RateHz();
  frames.frame_count = motion.frame_count;
  frames.reference_frame = reference_frame;

  for (const auto& [segment, joint] : mapping.segment_joint) {
    if (SegmentIndex(segment) < 0) {
      frames.messages.push_back("the mapping names an unknown segment '" + segment + "': ignored");
    }
  }
  std::vector<int> joint_of;  // per selected segment
  for (const SegmentDef& def : Segments()) {
    const auto entry = std::find_if(mapping.segment_joint.begin(), mapping.segment_joint.end(),
                                    [&](const auto& pair) { return pair.first == def.name; });
    if (entry == mapping.segment_joint.end()) {
      frames.messages.push_back(def.name + ": no BVH joint mapped to it: left out");
      continue;
    }
    const int j = motion.JointIndex(entry->second);
    if (j < 0) {
      frames.messages.push_back(def.name + ": joint '" + entry->second + "' is not in " +
                                motion.path + ": left out");
      continue;
    }
    SegmentTrack track;
    track.name = def.name;
    track.pose.resize(motion.frame_count);
    track.tracked.assign(motion.frame_count, 1);
    track.residual_m.assign(motion.frame_count, 0.0);
    frames.segments.push_back(std::move(track));
    joint_of.push_back(j);
  }
  if (frames.segments.empty()) return frames;

  std::vector<Eigen::Quaterniond> q;
  std::vector<Eigen::Vector3d> t;
  // R_world_joint at the reference frame, inverted once per segment.
  std::vector<Eigen::Quaterniond> q_reference_inverse(joint_of.size());
  AllJointPoses(motion, reference_frame, q, t);
  for (std::size_t s = 0; s < joint_of.size(); ++s) {
    q_reference_inverse[s] = (q_world_file * q[joint_of[s]]).conjugate();
  }
  for (int f = 0; f < motion.frame_count; ++f) {
    AllJointPoses(motion, f, q, t);
    for (std::size_t s = 0; s < joint_of.size(); ++s) {
      const int j = joint_of[s];
      // R_world_segment = R_world_joint(f) · R_world_joint(ref)⁻¹: world-aligned at ref.
      const Eigen::Quaterniond r = ((q_world_file * q[j]) * q_reference_inverse[s]).normalized();
      frames.segments[s].pose[f] = DualQuaterniond::FromRotationTranslation(r, R_world_file * t[j]);
    }
  }
  return frames;
}

}  // namespace humsynth::synth
