// The exported avatar in MuJoCo 2.2.2: it loads with no warning, holds the objects
// docs/file-formats.md names, and MuJoCo's kinematics, masses and mass matrix are the skeleton's
// and de Leva's.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/mjcf_export/anthropometry.h>
#include <humsynth/mjcf_export/avatar_mjcf.h>
#include <humsynth/mjcf_export/scene_mjcf.h>
#include <humsynth/synth/math/error_metric.h>
#include <humsynth/synth/synthetic/performer.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "mujoco_fixture.h"
#include "support/test_support.h"

namespace humsynth::sim {
namespace {

using synth::DualQuaterniond;
using synth::Skeleton;

using humsynth::testing::MatrixNear;

using Avatar = MujocoTest;

// MuJoCo composes body frames in double from offsets and axes written with 17 digits (so read
// back bit-exact): a few dozen operations on lever arms under 2 m leave ~1e-15; 1e-12 has room
// for that and still catches any real mistake (a wrong offset or axis shows at 1e-3 and above).
constexpr double kKinematicsTol = 1e-12;

const Skeleton& Truth() {
  static const Skeleton truth = [] {
    synth::PerformerOptions options;
    options.frames = 2;  // the skeleton is all we need
    return synth::GeneratePerformer(options).truth;
  }();
  return truth;
}

// Pelvis and legs only, as a capture of the lower body gives it.
Skeleton LowerBody() {
  Skeleton s = Truth();
  std::set<std::string> keep = {"pelvis",  "thigh_l", "shank_l", "foot_l",
                                "thigh_r", "shank_r", "foot_r"};
  std::vector<synth::SegmentDef> segments;
  for (const auto& seg : s.segments) {
    if (keep.count(seg.name)) segments.push_back(seg);
  }
  std::vector<synth::SkeletonJoint> joints;
  for (const auto& j : s.joints) {
    if (keep.count(j.child)) joints.push_back(j);
  }
  s.segments = segments;
  s.joints = joints;
  for (auto it = s.frame_sites.begin(); it != s.frame_sites.end();) {
    it = keep.count(it->first) ? std::next(it) : s.frame_sites.erase(it);
  }
  return s;
}

ModelPtr Load(const Skeleton& skeleton, const mjcf_export::AvatarOptions& options = {}) {
  return LoadModelFromString(mjcf_export::AvatarToMjcf(skeleton, options), "avatar.xml");
}

Eigen::Vector3d Vec3(const mjtNum* p) { return {p[0], p[1], p[2]}; }

std::vector<std::string> ChainEnds(const Skeleton& skeleton) {
  std::vector<std::string> ends;
  for (const char* segment : {"head", "hand_l", "hand_r", "foot_l", "foot_r"}) {
    for (const auto& s : skeleton.segments) {
      if (s.name == segment) ends.push_back(std::string(segment) + "_end");
    }
  }
  return ends;
}

void ExpectDesignedObjects(const mjModel& m, const Skeleton& skeleton) {
  const int segments = static_cast<int>(skeleton.segments.size());
  const int ends = static_cast<int>(ChainEnds(skeleton).size());
  EXPECT_EQ(m.nbody, segments + 1);       // + world
  EXPECT_EQ(m.njnt, skeleton.Dof() + 1);  // + root
  EXPECT_EQ(m.nq, skeleton.Dof() + 7);
  EXPECT_EQ(m.nv, skeleton.Dof() + 6);
  EXPECT_EQ(m.nu, skeleton.Dof());
  EXPECT_EQ(m.nsite, segments + ends);
  EXPECT_EQ(m.nsensor, 2 * (segments + ends));
  EXPECT_EQ(m.nkey, 1);
  const int root = RequireId(m, mjOBJ_JOINT, "root");
  EXPECT_EQ(m.jnt_type[root], mjJNT_FREE);
  EXPECT_EQ(m.jnt_bodyid[root], RequireId(m, mjOBJ_BODY, "pelvis"));
  for (const auto& s : skeleton.segments) {
    const int body = RequireId(m, mjOBJ_BODY, s.name);
    const int parent = s.parent.empty() ? 0 : RequireId(m, mjOBJ_BODY, s.parent);
    EXPECT_EQ(m.body_parentid[body], parent) << s.name;
    const int site = RequireId(m, mjOBJ_SITE, s.name + "_frame");
    EXPECT_EQ(m.site_bodyid[site], body);
  }
  for (const std::string& end : ChainEnds(skeleton)) RequireId(m, mjOBJ_SITE, end);
  // MuJoCo's hinge order is trajectory.csv's column order, and each has its servo.
  const std::vector<std::string> hinges = skeleton.HingeNames();
  for (std::size_t k = 0; k < hinges.size(); ++k) {
    const int joint = RequireId(m, mjOBJ_JOINT, hinges[k]);
    EXPECT_EQ(m.jnt_type[joint], mjJNT_HINGE);
    EXPECT_EQ(m.jnt_qposadr[joint], 7 + static_cast<int>(k)) << hinges[k];
    const int actuator = RequireId(m, mjOBJ_ACTUATOR, hinges[k]);
    EXPECT_EQ(m.actuator_trntype[actuator], mjTRN_JOINT);
    EXPECT_EQ(m.actuator_trnid[2 * actuator], joint);
    EXPECT_EQ(m.actuator_gaintype[actuator], mjGAIN_FIXED);
    EXPECT_EQ(m.actuator_biastype[actuator], mjBIAS_AFFINE);
  }
  for (int s = 0; s < m.nsensor; ++s) {
    EXPECT_EQ(m.sensor_objtype[s], mjOBJ_SITE);
    EXPECT_TRUE(m.sensor_type[s] == mjSENS_FRAMEPOS || m.sensor_type[s] == mjSENS_FRAMEQUAT);
  }
}

TEST_F(Avatar, TrueSkeletonLoadsWithTheDesignedObjects) {
  ModelPtr m = Load(Truth());
  EXPECT_EQ(m->nbody, 16);
  EXPECT_EQ(m->nu, 27);
  EXPECT_EQ(m->nsite, 20);
  ExpectDesignedObjects(*m, Truth());
}

TEST_F(Avatar, PartialSkeletonExportsAndLoads) {
  const Skeleton legs = LowerBody();
  ModelPtr m = Load(legs);
  ExpectDesignedObjects(*m, legs);
  EXPECT_EQ(m->nbody, 8);
  EXPECT_EQ(mj_name2id(m.get(), mjOBJ_SITE, "hand_l_end"), -1);
  // Only the pelvis: a free body with its frame site.
  Skeleton pelvis = legs;
  pelvis.segments.resize(1);
  pelvis.joints.clear();
  ModelPtr alone = Load(pelvis);
  ExpectDesignedObjects(*alone, pelvis);
}

TEST_F(Avatar, SphericalLumbarGivesTheThoraxThreeHingesFirst) {
  // The default topology makes the lumbar S (docs/file-formats.md; the truth here is the
  // paper's, rigid): its hinges come first in trajectory.csv.
  Skeleton s = Truth();
  synth::SkeletonJoint& lumbar = s.joints.front();
  ASSERT_EQ(lumbar.name, "lumbar");
  lumbar.type = synth::JointType::kSpherical;
  lumbar.axes = {Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ()};
  ModelPtr m = Load(s);
  ExpectDesignedObjects(*m, s);
  EXPECT_EQ(m->jnt_qposadr[RequireId(*m, mjOBJ_JOINT, "lumbar_1")], 7);
  EXPECT_EQ(m->jnt_bodyid[RequireId(*m, mjOBJ_JOINT, "lumbar_3")],
            RequireId(*m, mjOBJ_BODY, "thorax"));
}

// Body origins at the joint centres (the pelvis at its frame), every frame world-aligned, hinges
// along the skeleton's axes through the centres: at qpos0 and at the keyframe, which are the
// reference pose.
void ExpectReferencePose(const mjModel& m, const mjData& d, const Skeleton& skeleton) {
  const DualQuaterniond& pelvis = skeleton.frame_sites.at("pelvis");
  const int root = RequireId(m, mjOBJ_BODY, "pelvis");
  EXPECT_TRUE(MatrixNear(Vec3(d.xpos + 3 * root), pelvis.translation(), kKinematicsTol));
  for (const auto& j : skeleton.joints) {
    const int body = RequireId(m, mjOBJ_BODY, j.child);
    EXPECT_TRUE(MatrixNear(Vec3(d.xpos + 3 * body), j.center, kKinematicsTol)) << j.child;
    const Eigen::Quaterniond q(d.xquat[4 * body], d.xquat[4 * body + 1], d.xquat[4 * body + 2],
                               d.xquat[4 * body + 3]);
    EXPECT_LE(q.angularDistance(Eigen::Quaterniond::Identity()), kKinematicsTol) << j.child;
    const std::vector<std::string> hinges = j.joint().HingeNames();
    for (std::size_t h = 0; h < hinges.size(); ++h) {
      const int joint = RequireId(m, mjOBJ_JOINT, hinges[h]);
      EXPECT_TRUE(MatrixNear(Vec3(d.xaxis + 3 * joint), j.axes[h], kKinematicsTol)) << hinges[h];
      EXPECT_TRUE(MatrixNear(Vec3(d.xanchor + 3 * joint), j.center, kKinematicsTol)) << hinges[h];
    }
  }
  for (const auto& [segment, site] : skeleton.frame_sites) {
    const DualQuaterniond pose = SitePose(m, d, RequireId(m, mjOBJ_SITE, segment + "_frame"));
    EXPECT_LE(synth::PositionError(pose, site), kKinematicsTol) << segment;
    EXPECT_LE(synth::RotationError(pose, site), kKinematicsTol) << segment;
  }
}

TEST_F(Avatar, ReferencePoseIsTheSkeletonsAtQpos0AndTheKeyframe) {
  ModelPtr m = Load(Truth());
  DataPtr d = MakeData(*m);
  mj_kinematics(m.get(), d.get());
  ExpectReferencePose(*m, *d, Truth());
  mj_resetDataKeyframe(m.get(), d.get(), RequireId(*m, mjOBJ_KEY, "reference"));
  mj_kinematics(m.get(), d.get());
  ExpectReferencePose(*m, *d, Truth());
  for (int k = 0; k < m->nq; ++k) EXPECT_EQ(m->key_qpos[k], m->qpos0[k]) << k;
}

TEST_F(Avatar, RotatedFrameSitesIncludingThePelvisAreKept) {
  // Synthesis may report a reference frame with a small rotation; the pelvis body then takes it
  // (so the root's qpos stays the captured pelvis pose) and every other body stays world-aligned.
  Skeleton s = Truth();
  humsynth::testing::Sampler sampler;
  for (auto& [segment, site] : s.frame_sites) {
    const Eigen::Quaterniond tilt(Eigen::AngleAxisd(0.05, sampler.UnitVector()));
    site = DualQuaterniond::FromRotationTranslation(tilt, site.translation());
  }
  ModelPtr m = Load(s);
  DataPtr d = MakeData(*m);
  mj_kinematics(m.get(), d.get());
  const DualQuaterniond& pelvis = s.frame_sites.at("pelvis");
  for (int k = 0; k < 3; ++k) EXPECT_EQ(d->qpos[k], pelvis.translation()[k]);
  for (const auto& [segment, site] : s.frame_sites) {
    const DualQuaterniond pose = SitePose(*m, *d, RequireId(*m, mjOBJ_SITE, segment + "_frame"));
    EXPECT_LE(synth::PositionError(pose, site), kKinematicsTol) << segment;
    EXPECT_LE(synth::RotationError(pose, site), kKinematicsTol) << segment;
  }
  for (const auto& j : s.joints) {
    const int body = RequireId(*m, mjOBJ_BODY, j.child);
    EXPECT_TRUE(MatrixNear(Vec3(d->xpos + 3 * body), j.center, kKinematicsTol)) << j.child;
    const std::vector<std::string> hinges = j.joint().HingeNames();
    for (std::size_t h = 0; h < hinges.size(); ++h) {
      const int joint = RequireId(*m, mjOBJ_JOINT, hinges[h]);
      EXPECT_TRUE(MatrixNear(Vec3(d->xaxis + 3 * joint), j.axes[h], kKinematicsTol)) << hinges[h];
    }
  }
}

// The skeleton's own forward kinematics (the paper's Eq. (3), (6)): each segment moves by its
// parent's displacement times its joint's; the root's displacement takes the pelvis frame from
// its reference pose to `root`.
std::map<std::string, DualQuaterniond> SegmentDisplacements(const Skeleton& s,
                                                            const DualQuaterniond& root,
                                                            const std::vector<double>& angles) {
  std::map<std::string, DualQuaterniond> moved;
  moved[s.segments[0].name] = root * s.frame_sites.at(s.segments[0].name).inverse();
  std::size_t next = 0;
  for (const auto& j : s.joints) {
    moved[j.child] = moved.at(j.parent) * j.joint().Displacement(&angles[next]);
    next += j.joint().Dof();
  }
  return moved;
}

TEST_F(Avatar, MujocoPosesEqualTheSkeletonsKinematicsAtRandomPoses) {
  const Skeleton& s = Truth();
  ModelPtr m = Load(s);
  DataPtr d = MakeData(*m);
  mj_kinematics(m.get(), d.get());
  std::map<std::string, Eigen::Vector3d> end_reference;
  for (const std::string& end : ChainEnds(s)) {
    end_reference[end] = Vec3(d->site_xpos + 3 * RequireId(*m, mjOBJ_SITE, end));
  }
  humsynth::testing::Sampler sampler;
  for (int trial = 0; trial < 20; ++trial) {
    const DualQuaterniond root = sampler.Displacement();
    std::vector<double> angles(s.Dof());
    for (double& a : angles) a = sampler.Uniform(-1.5, 1.5);
    const Eigen::Vector3d p = root.translation();
    const Eigen::Quaterniond& q = root.rotation();
    const double qpos[7] = {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
    std::copy(qpos, qpos + 7, d->qpos);
    std::copy(angles.begin(), angles.end(), d->qpos + 7);
    mj_kinematics(m.get(), d.get());
    const auto moved = SegmentDisplacements(s, root, angles);
    for (const auto& [segment, site] : s.frame_sites) {
      const DualQuaterniond expected = moved.at(segment) * site;
      const DualQuaterniond pose = SitePose(*m, *d, RequireId(*m, mjOBJ_SITE, segment + "_frame"));
      EXPECT_LE(synth::PositionError(pose, expected), kKinematicsTol) << segment;
      EXPECT_LE(synth::RotationError(pose, expected), kKinematicsTol) << segment;
    }
    for (const auto& [end, reference] : end_reference) {
      const std::string segment = end.substr(0, end.size() - 4);
      const Eigen::Vector3d expected = moved.at(segment).transformPoint(reference);
      const Eigen::Vector3d actual = Vec3(d->site_xpos + 3 * RequireId(*m, mjOBJ_SITE, end));
      EXPECT_TRUE(MatrixNear(actual, expected, kKinematicsTol)) << end;
    }
  }
}

// Markers on every segment of the truth, whose frame sites are turned a little (so the pelvis
// body is too): each marker site loads (no MuJoCo warning, the fixture checks), rides on its
// segment's body in group 2, sits at Skeleton::MarkerReference at the reference pose and moves
// with its segment's displacement at random poses, to the tolerance of the frame sites.
TEST_F(Avatar, MarkerSitesSitAtTheirReferenceAndMoveWithTheirSegments) {
  Skeleton s = Truth();
  humsynth::testing::Sampler sampler;
  for (auto& [segment, site] : s.frame_sites) {
    const Eigen::Quaterniond tilt(Eigen::AngleAxisd(0.05, sampler.UnitVector()));
    site = DualQuaterniond::FromRotationTranslation(tilt, site.translation());
  }
  std::vector<std::string> sites;
  for (const auto& segment : s.segments) {
    synth::SkeletonMarker m;
    m.label = segment.name + " marker";
    m.segment = segment.name;
    m.local = Eigen::Vector3d(sampler.Uniform(-0.1, 0.1), sampler.Uniform(-0.1, 0.1),
                              sampler.Uniform(-0.2, 0.1));
    m.site = synth::MarkerSiteName(m.label, sites);
    sites.push_back(m.site);
    s.markers.push_back(m);
  }
  ModelPtr m = Load(s);
  EXPECT_EQ(m->nsite, 20 + 15);
  EXPECT_EQ(m->nsensor, 2 * 20);  // the markers have none
  DataPtr d = MakeData(*m);
  mj_kinematics(m.get(), d.get());
  for (const synth::SkeletonMarker& marker : s.markers) {
    const int site = RequireId(*m, mjOBJ_SITE, marker.site);
    EXPECT_EQ(m->site_bodyid[site], RequireId(*m, mjOBJ_BODY, marker.segment)) << marker.label;
    EXPECT_EQ(m->site_group[site], 2) << marker.label;
    EXPECT_TRUE(
        MatrixNear(Vec3(d->site_xpos + 3 * site), s.MarkerReference(marker), kKinematicsTol))
        << marker.label;
  }
  for (int trial = 0; trial < 10; ++trial) {
    const DualQuaterniond root = sampler.Displacement();
    std::vector<double> angles(s.Dof());
    for (double& a : angles) a = sampler.Uniform(-1.5, 1.5);
    const Eigen::Vector3d p = root.translation();
    const Eigen::Quaterniond& q = root.rotation();
    const double qpos[7] = {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
    std::copy(qpos, qpos + 7, d->qpos);
    std::copy(angles.begin(), angles.end(), d->qpos + 7);
    mj_kinematics(m.get(), d.get());
    const auto moved = SegmentDisplacements(s, root, angles);
    for (const synth::SkeletonMarker& marker : s.markers) {
      const Eigen::Vector3d expected =
          moved.at(marker.segment).transformPoint(s.MarkerReference(marker));
      const int site = RequireId(*m, mjOBJ_SITE, marker.site);
      EXPECT_TRUE(MatrixNear(Vec3(d->site_xpos + 3 * site), expected, kKinematicsTol))
          << marker.label;
    }
  }
}

TEST_F(Avatar, SensorsReadTheSitePoses) {
  ModelPtr m = Load(Truth());
  DataPtr d = MakeData(*m);
  humsynth::testing::Sampler sampler;
  for (int k = 7; k < m->nq; ++k) d->qpos[k] = sampler.Uniform(-1, 1);
  mj_forward(m.get(), d.get());
  for (int site = 0; site < m->nsite; ++site) {
    const std::string name = mj_id2name(m.get(), mjOBJ_SITE, site);
    const int pos = RequireId(*m, mjOBJ_SENSOR, name + "_pos");
    const int quat = RequireId(*m, mjOBJ_SENSOR, name + "_quat");
    const DualQuaterniond pose = SitePose(*m, *d, site);
    const mjtNum* p = d->sensordata + m->sensor_adr[pos];
    const mjtNum* q = d->sensordata + m->sensor_adr[quat];
    // framepos copies site_xpos; framequat converts site_xmat back to a quaternion, as SitePose
    // does: both agree to rounding (~1e-16, MUJOCO_NOTES.md), up to the quaternion's sign, which
    // angularDistance ignores.
    EXPECT_TRUE(MatrixNear(Vec3(p), pose.translation(), 1e-14)) << name;
    const Eigen::Quaterniond sensed(q[0], q[1], q[2], q[3]);
    EXPECT_LE(sensed.angularDistance(pose.rotation()), 1e-14) << name;
  }
}

TEST_F(Avatar, TotalMassIsTheOptionsMassAndEachSegmentHasDeLevasShare) {
  for (const double mass : {70.0, 52.5, 104.0}) {
    mjcf_export::AvatarOptions options;
    options.mass_kg = mass;
    ModelPtr m = Load(Truth(), options);
    // A sum of 15 products, each with one rounding: relative 1e-14 is far above that.
    EXPECT_NEAR(mj_getTotalmass(m.get()), mass, 1e-14 * mass);
    for (const auto& s : Truth().segments) {
      const int body = RequireId(*m, mjOBJ_BODY, s.name);
      EXPECT_DOUBLE_EQ(m->body_mass[body], mass * mjcf_export::DeLevaSegmentInertia(s.name)->mass_fraction)
          << s.name;
    }
  }
  // A partial avatar carries its own segments' share only.
  ModelPtr legs = Load(LowerBody());
  double share = 0.0;
  for (const auto& s : LowerBody().segments)
    share += mjcf_export::DeLevaSegmentInertia(s.name)->mass_fraction;
  EXPECT_NEAR(mj_getTotalmass(legs.get()), 70.0 * share, 1e-12);
  EXPECT_LT(mj_getTotalmass(legs.get()), 45.0);
}

TEST_F(Avatar, ServoGainsAreTheMassMatrixDiagonalTimesOmegaSquared) {
  const mjcf_export::AvatarOptions options;
  ModelPtr m = Load(Truth(), options);
  DataPtr d = MakeData(*m);
  mj_forward(m.get(), d.get());
  std::vector<mjtNum> dense(m->nv * m->nv);
  mj_fullM(m.get(), dense.data(), d->qM);
  const Eigen::Map<const Eigen::Matrix<mjtNum, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> M(
      dense.data(), m->nv, m->nv);
  const double omega = 2 * M_PI * options.servo_frequency_hz;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(m->nv, m->nv);
  for (int a = 0; a < m->nu; ++a) {
    const int joint = m->actuator_trnid[2 * a];
    const int dof = m->jnt_dofadr[joint];
    const double inertia = M(dof, dof);
    // The exporter sums de Leva's bodies about the axis itself; MuJoCo gets the same number
    // through its composite-inertia recursion from the same principal moments and axes: sums of
    // ~15 terms each, agreeing to rounding (1e-12 relative leaves three orders to spare).
    EXPECT_NEAR(m->actuator_gainprm[a * mjNGAIN] / (omega * omega), inertia, 1e-12 * inertia)
        << mj_id2name(m.get(), mjOBJ_ACTUATOR, a);
    EXPECT_EQ(m->actuator_biasprm[a * mjNBIAS + 1], -m->actuator_gainprm[a * mjNGAIN]);
    EXPECT_NEAR(m->dof_damping[dof], 2 * options.servo_damping_ratio * inertia * omega,
                1e-12 * inertia * omega);
    K(dof, dof) = m->actuator_gainprm[a * mjNGAIN];
  }
  // The stiffest mode of the servoed body (root free) against the limit ω·dt < 2 of MuJoCo's
  // semi-implicit Euler on an undamped oscillator (damping is implicit, so it cannot hurt):
  // coupling through the mass matrix lifts it above the 10 Hz each hinge has alone (a straight
  // arm's near-parallel shoulder/elbow/wrist axes: ~47 Hz). At the 2 ms default step it must stay
  // below half the limit, leaving a factor 2 for other poses and for limit and contact stiffness.
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modes(K, Eigen::MatrixXd(M));
  const double omega_max = std::sqrt(modes.eigenvalues().maxCoeff());
  RecordProperty("stiffest_mode_hz", std::to_string(omega_max / (2 * M_PI)));
  EXPECT_GE(omega_max, omega * 0.999);
  EXPECT_LT(omega_max * 0.002, 1.0) << "stiffest mode " << omega_max / (2 * M_PI) << " Hz";
}

TEST_F(Avatar, ServoHoldsTheReferencePoseUnderGravityWithTheRootFixed) {
  // Without its free joint the pelvis is welded to the world (resetting a free root each step
  // would not do: the body would be in free fall, where gravity bends no joint).
  std::string xml = mjcf_export::AvatarToMjcf(Truth());
  const std::string free = "<joint name=\"root\" type=\"free\"/>";
  ASSERT_NE(xml.find(free), std::string::npos);
  xml.erase(xml.find(free), free.size());
  const std::size_t key = xml.find("<keyframe>");
  xml.erase(key, xml.find("</keyframe>") + 11 - key);
  ModelPtr m = LoadModelFromString(xml, "fixed_avatar.xml");
  ASSERT_EQ(m->nq, Truth().Dof());
  DataPtr d = MakeData(*m);
  double worst = 0.0;
  for (int step = 0; step < 500; ++step) {  // 1 s at the 2 ms default
    mj_step(m.get(), d.get());
    for (int k = 0; k < m->nq; ++k) worst = std::max(worst, std::abs(d->qpos[k]));
  }
  for (int w = 0; w < mjNWARNING; ++w) EXPECT_EQ(d->warning[w].number, 0) << w;
  // The static sag of a hinge is τ/kp = g·Σmᵢhᵢ / (ω²·I) with hᵢ ≤ dᵢ the lever arms and
  // I ≥ Σmᵢdᵢ² (kp = I·ω²), so at most g / (ω²·d_min): with every segment's centre of mass at
  // least 5 cm from the joint that carries it (the hand's, the closest, is ~7 cm) that is
  // 0.0497 rad at 10 Hz. Critical damping keeps the transient from overshooting it by much.
  const double bound = 9.81 / (std::pow(2 * M_PI * 10.0, 2) * 0.05);
  EXPECT_LT(worst, bound) << "largest hinge sag " << worst << " rad";
  RecordProperty("largest_sag_rad", std::to_string(worst));
}

TEST_F(Avatar, KeyframeQposHasNqEntries) {
  for (const Skeleton& s : {Truth(), LowerBody()}) {
    const std::string xml = mjcf_export::AvatarToMjcf(s);
    const std::size_t at = xml.find("qpos=\"");
    ASSERT_NE(at, std::string::npos);
    std::istringstream numbers(xml.substr(at + 6, xml.find('"', at + 6) - at - 6));
    int count = 0;
    for (double v; numbers >> v;) ++count;
    ModelPtr m = LoadModelFromString(xml, "avatar.xml");
    EXPECT_EQ(count, m->nq);
    EXPECT_EQ(count, 7 + s.Dof());
  }
}

TEST_F(Avatar, SceneOpensTheAvatarBesideItAndOnlyTheFloorIsTouched) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "humsynth_avatar_scene_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  mjcf_export::WriteAvatar((dir / "avatar.xml").string(), Truth());
  const std::string scene = mjcf_export::WriteScene(dir.string());
  EXPECT_EQ(scene, (dir / "scene.xml").string());
  ModelPtr m = LoadModelFromFile(scene);
  ExpectDesignedObjects(*m, Truth());
  const int floor = RequireId(*m, mjOBJ_GEOM, "floor");
  RequireId(*m, mjOBJ_CAMERA, "track");
  EXPECT_EQ(m->cam_mode[RequireId(*m, mjOBJ_CAMERA, "track")], mjCAMLIGHT_TRACKCOM);
  EXPECT_GE(m->nlight, 1);

  // Let the avatar drop and topple for a second: it lands, and every contact is with the floor.
  DataPtr d = MakeData(*m);
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  mj_forward(m.get(), d.get());
  int contacts = 0;
  std::set<std::string> touching;
  for (int step = 0; step < 500; ++step) {
    mj_step(m.get(), d.get());
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& contact = d->contact[c];
      ASSERT_TRUE(contact.geom1 == floor || contact.geom2 == floor) << "self-contact";
      touching.insert(
          mj_id2name(m.get(), mjOBJ_GEOM, contact.geom1 == floor ? contact.geom2 : contact.geom1));
      ++contacts;
    }
  }
  EXPECT_GT(contacts, 0);
  EXPECT_TRUE(touching.count("foot_l_capsule") || touching.count("foot_r_capsule"))
      << ::testing::PrintToString(touching);
  for (int w = 0; w < mjNWARNING; ++w) EXPECT_EQ(d->warning[w].number, 0) << w;
  for (int k = 0; k < m->nq; ++k) EXPECT_TRUE(std::isfinite(d->qpos[k]));
  std::filesystem::remove_all(dir);
}

}  // namespace
TEST_F(Avatar, NoCapsuleReachesBelowTheFloorAtTheReference) {
  // Generated performers stand on z = 0 at their first frame (walk and dance may have a foot in
  // the air). Before the foot capsules were fitted to the floor they reached up to 2 cm below
  // it; now the lowest point of every capsule is at or above the floor, to rounding (1e-9 m).
  for (const auto motion : {synth::PerformerMotion::kWalk, synth::PerformerMotion::kRom,
                            synth::PerformerMotion::kDance}) {
    for (int seed = 1; seed <= 4; ++seed) {
      synth::PerformerOptions options;
      options.motion = motion;
      options.seed = seed;
      options.frames = 2;
      const synth::Performer p = synth::GeneratePerformer(options);
      ModelPtr m = LoadModelFromString(mjcf_export::AvatarToMjcf(p.truth), "avatar.xml");
      DataPtr d = MakeData(*m);
      mj_resetDataKeyframe(m.get(), d.get(), 0);
      mj_forward(m.get(), d.get());
      for (int g = 0; g < m->ngeom; ++g) {
        if (m->geom_type[g] != mjGEOM_CAPSULE) continue;
        // Capsule: size = (radius, half-length) along the geom's z axis (xmat's third column).
        const double lowest = d->geom_xpos[3 * g + 2] -
                              std::abs(d->geom_xmat[9 * g + 8]) * m->geom_size[3 * g + 1] -
                              m->geom_size[3 * g];
        EXPECT_GE(lowest, -1e-9) << "seed " << seed << " motion " << static_cast<int>(motion)
                                 << ": " << mj_id2name(m.get(), mjOBJ_GEOM, g);
      }
    }
  }
}

}  // namespace humsynth::sim
