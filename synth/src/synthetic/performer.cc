#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/model/topology.h>
#include <humsynth/synth/synthetic/performer.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <random>

namespace humsynth::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr int kMarkersPerSegment = 4;

// One hinge's motion: θ(t) = Σ a·(sin(2πft + φ) − sin φ), zero at t = 0 so that frame 0 is the
// reference configuration, as docs/file-formats.md defines it.
struct Wave {
  double amplitude = 0.0;
  double frequency = 0.0;
  double phase = 0.0;
  double operator()(double t) const {
    return amplitude * (std::sin(2 * kPi * frequency * t + phase) - std::sin(phase));
  }
};

struct HingeMotion {
  std::array<Wave, 2> waves;
  double operator()(double t) const { return waves[0](t) + waves[1](t); }
};

class Random {
 public:
  explicit Random(std::uint64_t seed) : rng_(seed) {}
  double Uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  double Normal(double sigma) { return std::normal_distribution<double>(0.0, sigma)(rng_); }
  int Int(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  Eigen::Vector3d UnitVector() {
    Eigen::Vector3d v(Normal(1), Normal(1), Normal(1));
    return v.normalized();
  }
  // A rotation by `angle` about a random axis.
  Eigen::Matrix3d Tilt(double angle) {
    return Eigen::AngleAxisd(angle, UnitVector()).toRotationMatrix();
  }
  // `v` (unit) turned by exactly `angle` towards a random direction: about an axis ⟂ v.
  Eigen::Vector3d TiltAway(const Eigen::Vector3d& v, double angle) {
    Eigen::Vector3d axis = UnitVector();
    axis = (axis - axis.dot(v) * v).normalized();
    return Eigen::AngleAxisd(angle, axis) * v;
  }

 private:
  std::mt19937_64 rng_;
};

// Body landmarks at the reference pose (standing, facing +x, left towards +y, arms hanging
// slightly abducted), from segment-length fractions of height (Winter's anthropometric table),
// each length scaled by its own random factor.
struct Body {
  double height = 1.75;
  std::map<std::string, Eigen::Vector3d> joint;  // joint centres
  std::map<std::string, Eigen::Vector3d> tip;    // hand and foot ends, head top
};

Body MakeBody(Random& random) {
  Body b;
  const double h = b.height = random.Uniform(1.55, 1.95);
  auto len = [&](double fraction) { return fraction * h * random.Uniform(0.93, 1.07); };
  const double ankle_z = len(0.039);
  const double shank = len(0.246);
  const double thigh = len(0.245);
  const double hip_half = len(0.05);
  const double hip_z = ankle_z + shank + thigh;
  const double shoulder_z = hip_z + len(0.288);
  const double shoulder_half = len(0.11);
  const double upper_arm = len(0.186);
  const double forearm = len(0.146);
  const double hand = len(0.108);
  const double foot = len(0.152);
  const double abduction = random.Uniform(6, 12) * kDeg;

  b.joint["lumbar"] = {0.0, 0.0, hip_z + len(0.10)};
  b.joint["neck"] = {0.0, 0.0, shoulder_z + len(0.05)};
  b.tip["head"] = {0.0, 0.0, shoulder_z + len(0.05) + len(0.13)};
  for (const char side : {'l', 'r'}) {
    const std::string s(1, side);
    const double y = side == 'l' ? 1.0 : -1.0;
    const Eigen::Vector3d down(0.0, y * std::sin(abduction), -std::cos(abduction));
    b.joint["shoulder_" + s] = {0.0, y * shoulder_half, shoulder_z};
    b.joint["elbow_" + s] = b.joint["shoulder_" + s] + upper_arm * down;
    b.joint["wrist_" + s] = b.joint["elbow_" + s] + forearm * down;
    b.tip["hand_" + s] = b.joint["wrist_" + s] + hand * down;
    b.joint["hip_" + s] = {0.0, y * hip_half, hip_z};
    b.joint["knee_" + s] = {0.01 * h, y * hip_half, hip_z - thigh};
    b.joint["ankle_" + s] = {0.0, y * hip_half, ankle_z};
    b.tip["foot_" + s] = b.joint["ankle_" + s] + Eigen::Vector3d(0.75 * foot, 0.0, -0.6 * ankle_z);
  }
  return b;
}

// An S joint's triad: flexion about ≈ lateral (y), then ab/adduction about ≈ forward (x), then
// axial rotation about g1 × g2 ≈ −z, the whole triad turned by up to 15° (S axes are a free choice;
// this makes the truth not axis-aligned).
std::vector<Eigen::Vector3d> SphericalAxes(Random& random) {
  const Eigen::Matrix3d tilt = random.Tilt(random.Uniform(0, 15) * kDeg);
  const Eigen::Vector3d g1 = tilt * Eigen::Vector3d::UnitY();
  const Eigen::Vector3d g2 = tilt * Eigen::Vector3d::UnitX();
  return {g1, g2, g1.cross(g2)};
}

// The anatomical flexion axis (lateral, y) tilted by 3–12°: real elbows, knees, wrists and ankles
// are not aligned with the body planes.
Eigen::Vector3d TiltedFlexionAxis(Random& random) {
  return random.TiltAway(Eigen::Vector3d::UnitY(), random.Uniform(3, 12) * kDeg);
}

// A T joint: tilted flexion axis, then the long-axis rotation of the distal segment made exactly
// perpendicular to it.
std::vector<Eigen::Vector3d> UniversalAxes(Random& random, const Eigen::Vector3d& along) {
  const Eigen::Vector3d g1 = TiltedFlexionAxis(random);
  const Eigen::Vector3d d = random.TiltAway(along.normalized(), random.Uniform(3, 12) * kDeg);
  return {g1, (d - d.dot(g1) * g1).normalized()};
}

// Amplitudes (rad) of the hinges of each joint type, per motion.
struct MotionStyle {
  std::array<double, 3> s_head, s_arm, s_leg;
  std::array<double, 2> t_arm, t_leg;
  double r_arm, r_leg;
  double lo_hz, hi_hz;
};

MotionStyle StyleOf(PerformerMotion motion) {
  switch (motion) {
    case PerformerMotion::kWalk:
      return {{0.10, 0.08, 0.15},
              {0.30, 0.10, 0.12},
              {0.40, 0.08, 0.10},
              {0.30, 0.10},
              {0.50, 0.08},
              0.15,
              0.25,
              0.9,
              0.9};
    case PerformerMotion::kArms:
      return {{0.30, 0.30, 0.50},
              {1.00, 0.70, 0.70},
              {0.10, 0.05, 0.05},
              {0.90, 0.60},
              {0.10, 0.05},
              0.60,
              0.08,
              0.3,
              0.8};
    case PerformerMotion::kLegs:
      return {{0.20, 0.15, 0.20},
              {0.15, 0.10, 0.10},
              {0.80, 0.50, 0.50},
              {0.15, 0.10},
              {0.90, 0.30},
              0.10,
              0.40,
              0.3,
              0.8};
    case PerformerMotion::kWander:
      return {{0.40, 0.25, 0.60},
              {0.50, 0.30, 0.30},
              {0.45, 0.12, 0.15},
              {0.50, 0.30},
              {0.55, 0.10},
              0.30,
              0.30,
              0.3,
              0.8};
    case PerformerMotion::kDance:
      return {{0.50, 0.40, 0.70},
              {1.10, 0.80, 0.80},
              {0.80, 0.50, 0.50},
              {1.00, 0.60},
              {0.90, 0.30},
              0.60,
              0.40,
              0.4,
              1.2};
    case PerformerMotion::kRom:
      return {{0.60, 0.50, 0.80},
              {1.00, 0.80, 0.80},
              {0.80, 0.50, 0.50},
              {1.00, 0.70},
              {1.00, 0.40},
              0.70,
              0.45,
              0.2,
              0.7};
  }
  return StyleOf(PerformerMotion::kWalk);
}

bool IsGait(PerformerMotion m) {
  return m == PerformerMotion::kWalk || m == PerformerMotion::kWander;
}

// The root's displacement from the reference at time t: x ↦ R·(x − p0) + p(t).
struct RootMotion {
  PerformerMotion motion;
  double speed, stride_hz, turn_rate, bob, sway_hz;
  std::array<double, 3> tilt_amplitude;  // roll, pitch, yaw oscillation

  DualQuaterniond operator()(double t, const Eigen::Vector3d& p0) const {
    double yaw = tilt_amplitude[2] * std::sin(2 * kPi * sway_hz * t);
    Eigen::Vector3d p = p0;
    if (IsGait(motion)) {
      // Integrate the heading so a turning walker follows a curve.
      const double heading = turn_rate * t;
      const double distance = speed * t;
      if (std::abs(turn_rate) > 1e-9) {
        p += Eigen::Vector3d(std::sin(heading) / turn_rate * speed,
                             (1 - std::cos(heading)) / turn_rate * speed, 0.0);
      } else {
        p.x() += distance;
      }
      yaw += heading;
      p.z() += bob * (std::cos(4 * kPi * stride_hz * t) - 1.0);
    } else if (motion == PerformerMotion::kDance) {
      yaw += turn_rate * t;
      p.z() += bob * (std::cos(2 * kPi * 2 * sway_hz * t) - 1.0);
      p.x() += 0.3 * std::sin(2 * kPi * 0.5 * sway_hz * t);
    } else {
      p.y() += 0.02 * std::sin(2 * kPi * sway_hz * t);
    }
    const double roll = tilt_amplitude[0] * std::sin(2 * kPi * 1.3 * sway_hz * t);
    const double pitch = tilt_amplitude[1] * std::sin(2 * kPi * 0.7 * sway_hz * t + 0.5) -
                         tilt_amplitude[1] * std::sin(0.5);
    const Eigen::Quaterniond r = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
    return DualQuaterniond::FromRotationTranslation(r, p - (r * p0));
  }
};

RootMotion MakeRoot(PerformerMotion motion, const Body& body, Random& random) {
  RootMotion root{motion, 0, 0.9, 0, 0, 0.3, {0, 0, 0}};
  root.stride_hz = random.Uniform(0.85, 0.95);
  root.sway_hz = random.Uniform(0.25, 0.4);
  switch (motion) {
    case PerformerMotion::kWalk:
      root.speed = 0.75 * body.height * root.stride_hz;
      root.bob = 0.012;
      root.tilt_amplitude = {0.04, 0.03, 0.05};
      break;
    case PerformerMotion::kWander:
      root.speed = 0.5 * body.height * root.stride_hz;
      root.turn_rate = random.Uniform(0.3, 0.6) * (random.Uniform(0, 1) < 0.5 ? -1 : 1);
      root.bob = 0.01;
      root.tilt_amplitude = {0.05, 0.05, 0.1};
      break;
    case PerformerMotion::kDance:
      root.turn_rate = random.Uniform(0.8, 1.5);
      root.bob = 0.04;
      root.tilt_amplitude = {0.15, 0.2, 0.3};
      break;
    case PerformerMotion::kRom:
      // The trunk turns too, so every segment's motion is rich in the world.
      root.tilt_amplitude = {0.25, 0.3, 0.5};
      break;
    case PerformerMotion::kArms:
    case PerformerMotion::kLegs:
      root.tilt_amplitude = {0.02, 0.02, 0.05};
      break;
  }
  return root;
}

// Markers of one segment at the reference pose: spread along the segment from `from` to `to`
// and around it at distance `radius`, at four distinct angles so they are never collinear.
std::vector<Eigen::Vector3d> PlaceMarkers(Random& random, const Eigen::Vector3d& from,
                                          const Eigen::Vector3d& to, double radius) {
  const Eigen::Vector3d along = to - from;
  const Eigen::Vector3d axis = along.normalized();
  Eigen::Vector3d u = axis.unitOrthogonal();
  const Eigen::Vector3d v = axis.cross(u);
  std::vector<Eigen::Vector3d> markers;
  const double start = random.Uniform(0, 2 * kPi);
  for (int k = 0; k < kMarkersPerSegment; ++k) {
    const double angle = start + k * (2 * kPi / kMarkersPerSegment) + random.Uniform(-0.3, 0.3);
    const double s = random.Uniform(0.2, 0.8);
    const double r = radius * random.Uniform(0.8, 1.2);
    markers.push_back(from + s * along + r * (std::cos(angle) * u + std::sin(angle) * v));
  }
  return markers;
}

}  // namespace

std::string_view PerformerMotionName(PerformerMotion motion) {
  switch (motion) {
    case PerformerMotion::kWalk:
      return "walk";
    case PerformerMotion::kArms:
      return "arms";
    case PerformerMotion::kLegs:
      return "legs";
    case PerformerMotion::kWander:
      return "wander";
    case PerformerMotion::kDance:
      return "dance";
    case PerformerMotion::kRom:
      return "rom";
  }
  return "walk";
}

PerformerMotion ParsePerformerMotion(std::string_view name, std::string_view where) {
  for (PerformerMotion m :
       {PerformerMotion::kWalk, PerformerMotion::kArms, PerformerMotion::kLegs,
        PerformerMotion::kWander, PerformerMotion::kDance, PerformerMotion::kRom}) {
    if (name == PerformerMotionName(m)) return m;
  }
  throw InputError(std::string(where) + ": unknown motion '" + std::string(name) +
                   "' (expected walk, arms, legs, wander, dance or rom)");
}

void PerformerOptions::Validate() const {
  auto fail = [](const std::string& what) { throw InputError(what); };
  if (!(noise_mm >= 0 && noise_mm <= 100))
    fail("--noise must be 0..100 mm, got " + std::to_string(noise_mm));
  if (!(sta_mm_per_rad >= 0 && sta_mm_per_rad <= 100)) {
    fail("--sta must be 0..100 mm/rad, got " + std::to_string(sta_mm_per_rad));
  }
  if (!(gaps >= 0 && gaps <= 0.5))
    fail("--gaps must be a fraction 0..0.5, got " + std::to_string(gaps));
  if (frames < 2 || frames > 10'000'000)
    fail("--frames must be 2..10000000, got " + std::to_string(frames));
  if (!(rate_hz >= 1 && rate_hz <= 10000))
    fail("--rate must be 1..10000 Hz, got " + std::to_string(rate_hz));
}

namespace {

// The true skeleton at the reference pose: the joints of the paper's topology (the lumbar rigid:
// the trunk moves as one piece) at the body's joint centres, with axes drawn for each joint type.
Skeleton TrueSkeleton(const Body& body, const PerformerOptions& options, Random& random) {
  Skeleton truth;
  truth.source = "generated:" + std::string(PerformerMotionName(options.motion)) + ":seed" +
                 std::to_string(options.seed);
  truth.segments = Segments();
  const Topology paper = PaperTopology();
  for (const JointDef& def : DefaultJoints()) {
    SkeletonJoint joint;
    joint.name = def.name;
    joint.type = paper.TypeOf(def);
    joint.parent = def.parent;
    joint.child = def.child;
    joint.center = body.joint.at(def.name);
    const std::string side = def.name.substr(def.name.size() - 1);
    if (joint.type == JointType::kSpherical) {
      joint.axes = SphericalAxes(random);
    } else if (joint.type == JointType::kUniversal) {
      const std::string distal =
          def.name.rfind("elbow", 0) == 0 ? "wrist_" + side : "ankle_" + side;
      joint.axes = UniversalAxes(random, body.joint.at(distal) - joint.center);
    } else if (joint.type == JointType::kRevolute) {
      joint.axes = {TiltedFlexionAxis(random)};
    }
    joint.joint().Validate(1e-9);
    truth.joints.push_back(std::move(joint));
  }
  return truth;
}

// Hinge motions, one per hinge in the skeleton's hinge order. Gait couples the legs and arms to
// one stride phase.
std::vector<HingeMotion> HingeMotions(const Skeleton& truth, const MotionStyle& style,
                                      PerformerMotion motion, Random& random) {
  std::vector<HingeMotion> motions;
  const double stride_hz = random.Uniform(0.85, 0.95);
  for (const SkeletonJoint& joint : truth.joints) {
    const bool arm = joint.child.find("arm") != std::string::npos ||
                     joint.child.find("hand") != std::string::npos;
    const bool leg = joint.child.find("thigh") != std::string::npos ||
                     joint.child.find("shank") != std::string::npos ||
                     joint.child.find("foot") != std::string::npos;
    const double side_phase = joint.name.back() == 'r' ? kPi : 0.0;
    for (int h = 0; h < DegreesOfFreedom(joint.type); ++h) {
      double amplitude = 0.0;
      switch (joint.type) {
        case JointType::kSpherical:
          amplitude = (arm ? style.s_arm : leg ? style.s_leg : style.s_head)[h];
          break;
        case JointType::kUniversal:
          amplitude = (arm ? style.t_arm : style.t_leg)[h];
          break;
        case JointType::kRevolute:
          amplitude = arm ? style.r_arm : style.r_leg;
          break;
        case JointType::kRigid:
          break;
      }
      HingeMotion m;
      if (IsGait(motion) && (arm || leg) && h == 0) {
        // Flexion follows the stride; arms swing against the legs on the same side.
        const double phase =
            side_phase + (arm ? kPi : 0.0) + (joint.type == JointType::kUniversal ? 1.2 : 0.0);
        m.waves[0] = {amplitude, stride_hz, phase};
        m.waves[1] = {0.2 * amplitude, 2 * stride_hz, phase + 0.7};
      } else {
        m.waves[0] = {amplitude, random.Uniform(style.lo_hz, style.hi_hz),
                      random.Uniform(0, 2 * kPi)};
        m.waves[1] = {0.3 * amplitude, random.Uniform(style.lo_hz, style.hi_hz) * 1.7,
                      random.Uniform(0, 2 * kPi)};
      }
      motions.push_back(m);
    }
  }
  return motions;
}

using MarkerShapes = std::map<std::string, std::vector<Eigen::Vector3d>>;

// Markers at the reference pose, per segment.
MarkerShapes ReferenceMarkers(const Body& body, Random& random) {
  const double h = body.height;
  MarkerShapes reference;
  reference["pelvis"] =
      PlaceMarkers(random, body.joint.at("hip_l") * 0.5 + body.joint.at("hip_r") * 0.5,
                   body.joint.at("lumbar"), 0.09 * h);
  reference["thorax"] =
      PlaceMarkers(random, body.joint.at("lumbar") + Eigen::Vector3d(0, 0, 0.05 * h),
                   body.joint.at("neck"), 0.08 * h);
  reference["head"] = PlaceMarkers(random, body.joint.at("neck"), body.tip.at("head"), 0.055 * h);
  for (const char side : {'l', 'r'}) {
    const std::string s(1, side);
    reference["upper_arm_" + s] =
        PlaceMarkers(random, body.joint.at("shoulder_" + s), body.joint.at("elbow_" + s), 0.03 * h);
    reference["forearm_" + s] =
        PlaceMarkers(random, body.joint.at("elbow_" + s), body.joint.at("wrist_" + s), 0.025 * h);
    reference["hand_" + s] =
        PlaceMarkers(random, body.joint.at("wrist_" + s), body.tip.at("hand_" + s), 0.02 * h);
    reference["thigh_" + s] =
        PlaceMarkers(random, body.joint.at("hip_" + s), body.joint.at("knee_" + s), 0.045 * h);
    reference["shank_" + s] =
        PlaceMarkers(random, body.joint.at("knee_" + s), body.joint.at("ankle_" + s), 0.035 * h);
    reference["foot_" + s] =
        PlaceMarkers(random, body.joint.at("ankle_" + s), body.tip.at("foot_" + s), 0.03 * h);
  }
  return reference;
}

// One segment's markers in the capture.
struct SegmentMarkers {
  int segment;         // index into Segments()
  int proximal_joint;  // index into truth.joints, −1 for the pelvis
  int first_point;
  Eigen::Vector3d centroid;
  std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> sta;  // per marker: one direction per hinge
};

// Names every segment's markers in the capture and the marker set, places each segment's frame
// site at its markers' centroid, and draws the directions its markers' soft-tissue artefact
// moves them in.
std::vector<SegmentMarkers> AttachMarkers(const MarkerShapes& reference, Random& random,
                                          Performer& out) {
  MarkerCapture& capture = out.markers;
  Skeleton& truth = out.truth;
  std::vector<SegmentMarkers> clusters;
  const auto& segments = Segments();
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const std::string& name = segments[s].name;
    SegmentMarkers c{static_cast<int>(s), -1, capture.PointCount(), Eigen::Vector3d::Zero(), {}};
    for (std::size_t j = 0; j < truth.joints.size(); ++j) {
      if (truth.joints[j].child == name) c.proximal_joint = static_cast<int>(j);
    }
    const int dof = c.proximal_joint < 0 ? 0 : truth.joints[c.proximal_joint].joint().Dof();
    std::vector<std::string> labels;
    for (int k = 0; k < kMarkersPerSegment; ++k) {
      const std::string label = name + "_" + std::to_string(k + 1);
      capture.labels.push_back(label);
      capture.types.push_back(PointType::kMarker);
      labels.push_back(label);
      c.centroid += reference.at(name)[k];
      Eigen::Matrix<double, 3, Eigen::Dynamic> directions(3, dof);
      for (int d = 0; d < dof; ++d) directions.col(d) = random.UnitVector();
      c.sta.push_back(directions);
    }
    c.centroid /= kMarkersPerSegment;
    truth.frame_sites[name] = DualQuaterniond::FromTranslation(c.centroid);
    out.marker_set.segments.emplace_back(name, labels);
    clusters.push_back(std::move(c));
  }
  return clusters;
}

// Sizes the true trajectory and the true segment frames for every frame.
void StartTruth(const PerformerOptions& options, const std::vector<SegmentMarkers>& clusters,
                Performer& out) {
  const int frames = options.frames;
  Trajectory& trajectory = out.truth_trajectory;
  trajectory.hinges = out.truth.HingeNames();
  trajectory.time_s.resize(frames);
  trajectory.root.resize(frames);
  trajectory.angles.resize(static_cast<std::size_t>(frames) * trajectory.hinges.size());
  SegmentFrames& true_segments = out.true_segments;
  true_segments.source = out.truth.source;
  true_segments.rate_hz = options.rate_hz;
  true_segments.frame_count = frames;
  true_segments.reference_frame = 0;
  const auto& segments = Segments();
  for (const SegmentMarkers& c : clusters) {
    SegmentTrack track;
    track.name = segments[c.segment].name;
    track.pose.resize(frames);
    track.tracked.assign(frames, 1);
    track.residual_m.assign(frames, 0.0);
    for (int k = 0; k < kMarkersPerSegment; ++k)
      track.markers.push_back(out.markers.labels[c.first_point + k]);
    true_segments.segments.push_back(std::move(track));
  }
}

// Motion, frame by frame: the hinges' angles, every segment's displacement down the chains,
// and its markers with soft-tissue artefact and noise.
void Animate(const PerformerOptions& options, const std::vector<HingeMotion>& motions,
             const RootMotion& root, const MarkerShapes& reference,
             const std::vector<SegmentMarkers>& clusters, Random& random, Performer& out) {
  const Skeleton& truth = out.truth;
  MarkerCapture& capture = out.markers;
  Trajectory& trajectory = out.truth_trajectory;
  SegmentFrames& true_segments = out.true_segments;
  const auto& segments = Segments();
  const int frames = options.frames;
  const std::size_t hinge_count = trajectory.hinges.size();
  capture.positions.assign(static_cast<std::size_t>(frames) * capture.PointCount(),
                           Eigen::Vector3d::Zero());
  const Eigen::Vector3d pelvis_centroid = clusters[0].centroid;
  const double sta = options.sta_mm_per_rad * 1e-3;
  const double noise = options.noise_mm * 1e-3;
  std::vector<DualQuaterniond> displacement(segments.size());
  std::vector<double> angles(hinge_count);
  for (int f = 0; f < frames; ++f) {
    const double t = f / options.rate_hz;
    for (std::size_t k = 0; k < hinge_count; ++k) angles[k] = motions[k](t);
    displacement[0] = root(t, pelvis_centroid);
    std::size_t next = 0;
    for (const SkeletonJoint& joint : truth.joints) {
      const DualQuaterniond j = joint.joint().Displacement(&angles[next]);
      next += DegreesOfFreedom(joint.type);
      displacement[SegmentIndex(joint.child)] = displacement[SegmentIndex(joint.parent)] * j;
    }
    trajectory.time_s[f] = t;
    std::copy(angles.begin(), angles.end(), trajectory.angles.begin() + f * hinge_count);
    for (std::size_t s = 0; s < clusters.size(); ++s) {
      const SegmentMarkers& c = clusters[s];
      const DualQuaterniond& d = displacement[c.segment];
      true_segments.segments[s].pose[f] = d * DualQuaterniond::FromTranslation(c.centroid);
      Eigen::VectorXd proximal;
      int offset = 0;
      if (c.proximal_joint >= 0) {
        for (int j = 0; j < c.proximal_joint; ++j) offset += DegreesOfFreedom(truth.joints[j].type);
        proximal = Eigen::Map<const Eigen::VectorXd>(
            &angles[offset], DegreesOfFreedom(truth.joints[c.proximal_joint].type));
      }
      for (int k = 0; k < kMarkersPerSegment; ++k) {
        Eigen::Vector3d p = d.transformPoint(reference.at(segments[c.segment].name)[k]);
        if (sta > 0 && proximal.size() > 0) p += d.rotation() * (sta * (c.sta[k] * proximal));
        if (noise > 0)
          p += Eigen::Vector3d(random.Normal(noise), random.Normal(noise), random.Normal(noise));
        capture.position(f, c.first_point + k) = p;
      }
    }
    trajectory.root[f] = true_segments.segments[0].pose[f];
  }
}

// Gaps in runs, never in the first 3 frames so frame 0 stays the reference.
void HideGaps(const PerformerOptions& options, Random& random, MarkerCapture& capture) {
  const int frames = options.frames;
  const int points = capture.PointCount();
  if (!(options.gaps > 0 && frames > 3)) return;
  const std::size_t target = static_cast<std::size_t>(options.gaps * frames * points);
  std::vector<std::uint8_t> hidden(static_cast<std::size_t>(frames) * points, 0);
  std::size_t count = 0;
  for (int attempt = 0; count < target && attempt < 1'000'000; ++attempt) {
    const int point = random.Int(0, points - 1);
    const int start = random.Int(3, frames - 1);
    const int length = random.Int(5, 40);
    for (int f = start; f < std::min(frames, start + length) && count < target; ++f) {
      std::uint8_t& flag = hidden[static_cast<std::size_t>(f) * points + point];
      if (!flag) flag = 1, ++count;
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < hidden.size(); ++i) {
    if (hidden[i]) capture.positions[i] = Eigen::Vector3d::Constant(nan);
  }
}

}  // namespace

Performer GeneratePerformer(const PerformerOptions& options) {
  options.Validate();
  Random random(options.seed);
  Performer out;
  out.options = options;
  const Body body = MakeBody(random);
  const MotionStyle style = StyleOf(options.motion);
  out.truth = TrueSkeleton(body, options, random);
  const std::vector<HingeMotion> motions = HingeMotions(out.truth, style, options.motion, random);
  const RootMotion root = MakeRoot(options.motion, body, random);
  const MarkerShapes reference = ReferenceMarkers(body, random);

  MarkerCapture& capture = out.markers;
  capture.path = "generated";
  capture.format = "generated";
  capture.rate_hz = options.rate_hz;
  capture.first_frame = 1;
  capture.units = "m";
  capture.up_axis = 'z';
  out.marker_set.name = "generated";
  const std::vector<SegmentMarkers> clusters = AttachMarkers(reference, random, out);
  StartTruth(options, clusters, out);
  Animate(options, motions, root, reference, clusters, random, out);
  HideGaps(options, random, capture);
  return out;
}

}  // namespace humsynth::synth
