#include <gtest/gtest.h>
#include <humsynth/synth/analysis/skeleton_comparison.h>
#include <humsynth/synth/capture/capture_reader.h>
#include <humsynth/synth/framing/segment_fit.h>
#include <humsynth/synth/model/skeleton_kinematics.h>
#include <humsynth/synth/model/topology.h>
#include <humsynth/synth/synthesis/skeleton_refinement.h>
#include <humsynth/synth/synthesis/skeleton_synthesis.h>
#include <humsynth/synth/synthetic/performer.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "support/test_support.h"
#include "synthesis/internal/marker_residual.h"

namespace humsynth::synth {
namespace {

using internal::JointBlockSize;
using internal::RefinementModel;
using internal::SegmentMarkersResidual;

Skeleton TrueSkeleton() {
  PerformerOptions options;
  options.frames = 10;
  return GeneratePerformer(options).truth;
}

// One marker's unknowns at a random point: every angle, turn and offset of a size where each term
// of the derivatives matters (angles up to 1.5 rad, axis turns and root turn of 0.2–0.5 rad).
struct Point {
  std::vector<double> root;     // ω, t
  std::vector<double> angles;   // every hinge, trajectory order
  std::vector<double> limb;     // the segment's limb's, in its block's order
  std::vector<double> markers;  // the segment's three markers
  std::vector<std::vector<double>> joints;
};

void PackLimb(const RefinementModel& model, int segment, Point& p) {
  p.limb.clear();
  if (model.LimbOf(segment) < 0) return;
  for (int h : model.LimbHinges(model.LimbOf(segment))) p.limb.push_back(p.angles[h]);
}

Point RandomPoint(const RefinementModel& model, const Skeleton& skeleton, int segment,
                  testing::Sampler& sampler) {
  Point p;
  const Eigen::Vector3d omega = 0.5 * sampler.UnitVector();
  const Eigen::Vector3d t = sampler.Vector(1.0);
  p.root = {omega.x(), omega.y(), omega.z(), t.x(), t.y(), t.z()};
  for (int h = 0; h < model.HingeCount(); ++h) p.angles.push_back(sampler.Uniform(-1.5, 1.5));
  PackLimb(model, segment, p);
  for (int m = 0; m < 3; ++m) {
    const Eigen::Vector3d marker = skeleton.joints.back().center + sampler.Vector(0.3);
    p.markers.insert(p.markers.end(), marker.data(), marker.data() + 3);
  }
  for (int j : model.Chain(segment)) {
    const RefinementModel::Link& link = model.link(j);
    std::vector<double> block(JointBlockSize(link.type));
    const Eigen::Vector3d c = link.centre + sampler.Vector(0.02);
    for (int k = 0; k < 3; ++k) block[k] = c[k];
    if (block.size() == 6) {
      const Eigen::Vector3d phi = 0.2 * sampler.UnitVector();
      for (int k = 0; k < 3; ++k) block[3 + k] = phi[k];
    }
    p.joints.push_back(block);
  }
  return p;
}

std::vector<double*> Blocks(Point& p) {
  std::vector<double*> blocks{p.root.data()};
  if (!p.limb.empty()) blocks.push_back(p.limb.data());
  blocks.push_back(p.markers.data());
  for (std::vector<double>& b : p.joints) blocks.push_back(b.data());
  return blocks;
}

TEST(RefinementModel, LimbsAreTheHingesBelowTheRootsSegments) {
  const Skeleton skeleton = TrueSkeleton();
  const RefinementModel model(skeleton);
  // The paper's topology with a rigid lumbar: the neck, each arm and each leg.
  ASSERT_EQ(model.LimbCount(), 5);
  int hinges = 0;
  for (int l = 0; l < model.LimbCount(); ++l) hinges += model.LimbHinges(l).size();
  EXPECT_EQ(hinges, skeleton.Dof());
  EXPECT_EQ(model.LimbOf(model.SegmentIndex("pelvis")), -1);
  EXPECT_EQ(model.LimbOf(model.SegmentIndex("thorax")), -1);
  EXPECT_EQ(model.LimbHinges(model.LimbOf(model.SegmentIndex("head"))).size(), 3u);
  EXPECT_EQ(model.LimbOf(model.SegmentIndex("hand_l")),
            model.LimbOf(model.SegmentIndex("upper_arm_l")));
  EXPECT_EQ(model.LimbHinges(model.LimbOf(model.SegmentIndex("foot_r"))).size(), 6u);
  EXPECT_EQ(model.Chain(model.SegmentIndex("foot_r")).size(), 3u);
}

TEST(SegmentMarkersResidual, IsTheSkeletonsForwardKinematicsAtTheStart) {
  const Skeleton skeleton = TrueSkeleton();
  const RefinementModel model(skeleton);
  const SkeletonKinematics kinematics(skeleton);
  testing::Sampler sampler(3);
  for (const char* name : {"hand_l", "foot_r", "head", "thorax", "pelvis"}) {
    SCOPED_TRACE(name);
    const int segment = model.SegmentIndex(name);
    ASSERT_GE(segment, 0);
    Point p = RandomPoint(model, skeleton, segment, sampler);
    // The start structure, the root's turn all in R0.
    for (std::size_t i = 0; i < p.joints.size(); ++i) {
      const RefinementModel::Link& link = model.link(model.Chain(segment)[i]);
      std::fill(p.joints[i].begin(), p.joints[i].end(), 0.0);
      for (int k = 0; k < 3; ++k) p.joints[i][k] = link.centre[k];
    }
    RigidMotion root;
    root.rotation = Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, -1, 2).normalized()).matrix();
    root.translation = Eigen::Vector3d(p.root[3], p.root[4], p.root[5]);
    for (int k = 0; k < 3; ++k) p.root[k] = 0.0;
    KinematicState state;
    kinematics.Pose(root, p.angles.data(), state);
    // The third and second markers seen, plain distances from the origin: the model's markers.
    const SegmentMarkersResidual residual(
        model, segment, 3, root.rotation,
        {{2, Eigen::Vector3d::Zero()}, {1, Eigen::Vector3d::Zero()}});
    Eigen::Matrix<double, 6, 1> r;
    ASSERT_EQ(residual.num_residuals(), 6);
    ASSERT_TRUE(residual.Evaluate(Blocks(p).data(), r.data(), nullptr));
    for (int seen = 0; seen < 2; ++seen) {
      const int slot = 2 - seen;
      const Eigen::Vector3d marker(p.markers[3 * slot], p.markers[3 * slot + 1],
                                   p.markers[3 * slot + 2]);
      const Eigen::Vector3d expected = state.segments[kinematics.SegmentIndex(name)](marker);
      // Two double-precision compositions of at most six rotations: 1e-12 m.
      EXPECT_LE((r.segment<3>(3 * seen) - expected).norm(), 1e-12);
    }
  }
}

TEST(SegmentMarkersResidual, JacobiansMatchCentralDifferences) {
  const Skeleton skeleton = TrueSkeleton();
  const RefinementModel model(skeleton);
  testing::Sampler sampler(5);
  const Eigen::Matrix3d root_start =
      Eigen::AngleAxisd(-0.6, Eigen::Vector3d(0.3, 1, 0.2).normalized()).matrix();
  for (const char* name : {"hand_l", "hand_r", "foot_l", "foot_r", "head", "thorax"}) {
    SCOPED_TRACE(name);
    const int segment = model.SegmentIndex(name);
    Point p = RandomPoint(model, skeleton, segment, sampler);
    std::vector<double*> blocks = Blocks(p);
    // The first and third of the segment's three markers seen.
    const SegmentMarkersResidual residual(model, segment, 3, root_start,
                                          {{0, sampler.Vector(1.0)}, {2, sampler.Vector(1.0)}});
    const std::vector<int32_t>& sizes = residual.parameter_block_sizes();
    ASSERT_EQ(sizes.size(), blocks.size());
    const int rows = residual.num_residuals();
    std::vector<std::vector<double>> jacobians(sizes.size());
    std::vector<double*> pointers;
    for (std::size_t b = 0; b < sizes.size(); ++b) {
      jacobians[b].assign(rows * sizes[b], 0.0);
      pointers.push_back(jacobians[b].data());
    }
    Eigen::VectorXd r(rows);
    ASSERT_TRUE(residual.Evaluate(blocks.data(), r.data(), pointers.data()));
    // Central differences: truncation h²/6·|r'''| ≈ 1e-13 on metre lengths and radian angles,
    // rounding ε·|r|/h ≈ 1e-10 for h = 1e-6; 1e-8 is well above both and far below any
    // derivative term (each is O(0.01–1)).
    const double h = 1e-6;
    for (std::size_t b = 0; b < sizes.size(); ++b) {
      for (int c = 0; c < sizes[b]; ++c) {
        const double keep = blocks[b][c];
        Eigen::VectorXd plus(rows), minus(rows);
        blocks[b][c] = keep + h;
        residual.Evaluate(blocks.data(), plus.data(), nullptr);
        blocks[b][c] = keep - h;
        residual.Evaluate(blocks.data(), minus.data(), nullptr);
        blocks[b][c] = keep;
        const Eigen::VectorXd numeric = (plus - minus) / (2 * h);
        Eigen::VectorXd analytic(rows);
        for (int row = 0; row < rows; ++row) analytic[row] = jacobians[b][row * sizes[b] + c];
        EXPECT_LE((numeric - analytic).norm(), 1e-8) << "block " << b << " column " << c;
      }
    }
  }
}

TEST(SelectRefinementFrames, SpreadsOverTheFramesThatSeeMostMarkers) {
  // One hinge sweeping 0..1 rad over 101 frames; frames 40–59 see only half the markers.
  const int n = 101;
  std::vector<int> visible(n, 60);
  std::vector<bool> usable(n, true);
  std::vector<double> angles(n);
  for (int f = 0; f < n; ++f) angles[f] = f / 100.0;
  for (int f = 40; f < 60; ++f) visible[f] = 30;
  usable[100] = false;
  const std::vector<int> chosen = internal::SelectRefinementFrames(visible, usable, angles, 1, 5);
  ASSERT_EQ(chosen.size(), 5u);
  for (int f : chosen) {
    EXPECT_TRUE(f < 40 || f >= 60) << f;
    EXPECT_LT(f, 100);
  }
  // The ends of the sweep are the farthest apart, so both are in.
  EXPECT_EQ(chosen.front(), 0);
  EXPECT_EQ(chosen.back(), 99);
  // More frames asked for than qualify: the ones seeing the most, half-hidden ones included.
  EXPECT_EQ(internal::SelectRefinementFrames(visible, usable, angles, 1, 200).size(), 100u);
}

// ---- On the generated performer -------------------------------------------------------------

struct Capture {
  Performer performer;
  SegmentFrames frames;
};

Capture Generate(PerformerMotion motion, int frames, double noise_mm, double sta_mm_per_rad) {
  PerformerOptions options;
  options.motion = motion;
  options.frames = frames;
  options.noise_mm = noise_mm;
  options.sta_mm_per_rad = sta_mm_per_rad;
  Capture c;
  c.performer = GeneratePerformer(options);
  c.frames = FitSegmentFrames(c.performer.markers, c.performer.marker_set);
  return c;
}

// In the performer's own topology (the paper's, its trunk rigid), so every joint has a true one
// to meet.
SynthesisResult Synthesize(const SegmentFrames& frames, bool refine, int refine_frames = 300) {
  SynthesisOptions options;
  options.topology = PaperTopology();
  options.refine = refine;
  options.refine_frames = refine_frames;
  return SynthesizeSkeleton(frames, options);
}

// How close a skeleton is to the truth, summed over its joints (CompareToTruth): centres of S, T
// and R joints (R: the true centre's distance from the axis line), T centres alone, and the R and
// T axes in the world at the reference and in the segment each is fixed to.
struct Closeness {
  double centres_m = 0.0;
  double t_centres_m = 0.0;
  double t_worst_m = 0.0;
  double axes_world_rad = 0.0;
  double axes_segment_rad = 0.0;
};

Closeness CloseTo(const Skeleton& found, const Capture& c) {
  Closeness out;
  for (const JointDeviation& d :
       CompareToTruth(found, c.frames, c.performer.truth, c.performer.true_segments)) {
    if (d.type == JointType::kRigid) continue;
    out.centres_m += d.centre_m;
    if (d.type == JointType::kUniversal) {
      out.t_centres_m += d.centre_m;
      out.t_worst_m = std::max(out.t_worst_m, d.centre_m);
    }
    for (double a : d.axes_world_rad) out.axes_world_rad += a;
    for (double a : d.axes_segment_rad) {
      EXPECT_FALSE(std::isnan(a)) << d.joint;  // every segment is tracked at the reference
      out.axes_segment_rad += a;
    }
  }
  return out;
}

std::string Describe(const char* what, const Closeness& c) {
  char line[200];
  std::snprintf(line, sizeof line,
                "%s: centres %.2f mm (T %.2f mm, worst T %.2f mm), axes %.2f° world, %.2f° "
                "in their segments (sums)",
                what, 1e3 * c.centres_m, 1e3 * c.t_centres_m, 1e3 * c.t_worst_m,
                c.axes_world_rad * 180 / M_PI, c.axes_segment_rad * 180 / M_PI);
  return line;
}

// The marker rms the refinement reports for a synthesis result.
double RefinedRms(const SynthesisResult& r) {
  for (const std::string& m : r.messages) {
    const std::size_t at = m.find(" refined (");
    if (m.rfind("refinement on ", 0) == 0 && at != std::string::npos) {
      return 1e-3 * std::stod(m.substr(m.rfind(", ", at) + 2));
    }
  }
  ADD_FAILURE() << "no refinement message";
  return std::numeric_limits<double>::quiet_NaN();
}

TEST(RefineSkeleton, NoiseFreePerformerKeepsTheTruth) {
  const Capture c = Generate(PerformerMotion::kRom, 300, 0.0, 0.0);
  const SynthesisResult alone = Synthesize(c.frames, false);
  const RefinementResult r =
      RefineSkeleton(alone.skeleton, c.frames.markers, alone.trajectory, RefinementOptions{});
  ASSERT_EQ(r.frames.size(), 300u);
  ASSERT_EQ(r.joints.size(), 13u);  // every joint but the rigid lumbar
  // Synthesis recovers the noise-free structure to its solver's tolerance (centres well under
  // 0.1 mm): refinement has nothing to move, so every centre stays within 0.01 mm of it.
  for (const JointRefinement& j : r.joints) EXPECT_LE(j.centre_moved_m, 1e-5) << j.joint;
  for (std::size_t k = 0; k < r.skeleton.joints.size(); ++k) {
    const SkeletonJoint& joint = r.skeleton.joints[k];
    if (joint.type == JointType::kRevolute || joint.type == JointType::kRigid) continue;
    EXPECT_LE((joint.center - alone.skeleton.joints[k].center).norm(), 1e-5) << joint.name;
  }
  // And the model's markers meet the captured ones: 0.01 mm rms, a hundredth of the smallest
  // noise the tests below add.
  EXPECT_LE(r.rms_after_m, 1e-5);
  EXPECT_LE(r.rms_after_m, r.rms_before_m + 1e-9);
}

// rms over every frame and segment of the distance between the model's segment frames (the
// trajectory's pose times the frame site) and the captured ones: how well the skeleton and the
// trajectory synthesis gives with it reproduce what they were made from.
double SegmentTrackingRms(const SynthesisResult& r, const SegmentFrames& frames) {
  const SkeletonKinematics kinematics(r.skeleton);
  KinematicState state;
  double sum = 0.0;
  int n = 0;
  for (int f = 0; f < r.trajectory.FrameCount(); ++f) {
    kinematics.Pose(kinematics.RootDisplacement(r.trajectory.root[f]),
                    &r.trajectory.angles[f * r.trajectory.hinges.size()], state);
    for (const auto& [segment, site] : r.skeleton.frame_sites) {
      const SegmentTrack* track = frames.find(segment);
      if (!track->tracked[f]) continue;
      const DualQuaterniond model =
          state.segments[kinematics.SegmentIndex(segment)].ToDualQuaternion() * site;
      sum += (model.translation() - track->pose[f].translation()).squaredNorm();
      ++n;
    }
  }
  return std::sqrt(sum / n);
}

TEST(RefineSkeleton, NoisyMarkersBringTheStructureCloserThanSynthesisAlone) {
  HUMSYNTH_SKIP_UNDER_SANITIZERS();
  constexpr double kDegree = M_PI / 180;
  for (PerformerMotion motion :
       {PerformerMotion::kWalk, PerformerMotion::kDance, PerformerMotion::kRom}) {
    SCOPED_TRACE(std::string(PerformerMotionName(motion)));
    const Capture c = Generate(motion, 1200, 1.0, 0.0);
    const SynthesisResult alone = Synthesize(c.frames, false);
    const SynthesisResult refined = Synthesize(c.frames, true);
    const Closeness before = CloseTo(alone.skeleton, c);
    const Closeness after = CloseTo(refined.skeleton, c);
    SCOPED_TRACE(Describe("synthesis alone", before) + "\n" + Describe("refined", after));
    // 1 mm noise per coordinate is √3 mm of distance; the frame's poses take up the ~20 % of the
    // residuals' freedom that 33 unknowns have against ~180 coordinates, leaving ~1.6 mm.
    EXPECT_LE(RefinedRms(refined), 2.0e-3);
    EXPECT_LT(after.centres_m, before.centres_m);
    // The T centres, which synthesis alone can miss by a centimetre where a joint's second
    // hinge barely moves: at least as close, within the spread of a sum of four centres'
    // errors between two fits (σ ≈ 0.5 mm each at 1 mm noise, √4·0.5 mm).
    EXPECT_LE(after.t_centres_m, before.t_centres_m + 1e-3);
    // Every T centre within 3 mm, synthesis' own accuracy bound for S centres.
    EXPECT_LE(after.t_worst_m, 3e-3);
    // The refitted frame sites and the trajectory on the refined structure follow the captured
    // segment frames more closely over every frame, not just those refined on.
    EXPECT_LT(SegmentTrackingRms(refined, c.frames), SegmentTrackingRms(alone, c.frames));
    if (motion == PerformerMotion::kRom) {
      // The accuracy bounds synthesis meets on rom (skeleton_synthesis_test.cc): S centres within
      // 3 mm, R and T axes within 1° in their segments. (Walking barely moves the elbows and
      // wrists, whose axes neither finds to 1° there.)
      const WorstDeviations worst = Worst(
          CompareToTruth(refined.skeleton, c.frames, c.performer.truth, c.performer.true_segments));
      EXPECT_LE(worst.s_centre_m, 3e-3);
      EXPECT_LE(worst.t_segment_rad, 1.0 * kDegree);
      EXPECT_LE(worst.r_segment_rad, 1.0 * kDegree);
    }
    if (motion == PerformerMotion::kWalk) {
      // Walking barely moves the elbows' and knees' second hinges: synthesis alone misses a knee
      // centre by 10 mm and its axes by degrees; the markers of the whole leg pin them (every T
      // centre within 3 mm, above). The sum of the four T centres' misses depends on which 300
      // of the 1,200 frames the refinement fits (5.1 mm with the frames farthest apart in the
      // segment-frame angles, 8.3 mm in the marker fit's): closer than synthesis alone, by a
      // margin well beyond that spread.
      EXPECT_GT(before.t_worst_m, 5e-3);
      EXPECT_LT(after.t_centres_m, 0.7 * before.t_centres_m);
      EXPECT_LT(after.axes_world_rad, 0.75 * before.axes_world_rad);
      EXPECT_LT(after.axes_segment_rad, 0.75 * before.axes_segment_rad);
    }
  }
}

TEST(RefineSkeleton, OnTheFramesSynthesisUsesItsAxesAreCloser) {
  HUMSYNTH_SKIP_UNDER_SANITIZERS();
  // Dance and rom move every hinge far, so synthesis alone, fitted on all 1,200 frames, finds
  // the axes in their segments to 0.1° or so; refinement on its default 300 frames sees a
  // quarter of that motion and lands 1.5–2× further (measured 1.0° → 2.0° and 1.1° → 1.8° summed
  // over the 12 axes). On the same 1,200 frames, the bundle is the closer.
  for (PerformerMotion motion : {PerformerMotion::kDance, PerformerMotion::kRom}) {
    SCOPED_TRACE(std::string(PerformerMotionName(motion)));
    const Capture c = Generate(motion, 1200, 1.0, 0.0);
    const SynthesisResult alone = Synthesize(c.frames, false);
    const SynthesisResult refined = Synthesize(c.frames, true, 1200);
    const Closeness before = CloseTo(alone.skeleton, c);
    const Closeness after = CloseTo(refined.skeleton, c);
    SCOPED_TRACE(Describe("synthesis alone", before) + "\n" + Describe("refined", after));
    EXPECT_LT(after.centres_m, before.centres_m);
    // T centres as close, within the spread of a sum of four centres' errors between two fits
    // (σ ≈ 0.5 mm each at 1 mm noise, √4·0.5 mm): on all 1,200 frames synthesis alone already
    // has them to 2.5 mm summed.
    EXPECT_LE(after.t_centres_m, before.t_centres_m + 1e-3);
    EXPECT_LT(after.axes_segment_rad, before.axes_segment_rad);
    // In the world at the reference both carry the reference frame's own noise (about 1° on a
    // small cluster at 1 mm, docs/synthesis.md), which neither can average down: not further than
    // synthesis by more than a tenth of it over the 12 axes.
    EXPECT_LE(after.axes_world_rad, before.axes_world_rad + 0.1 * M_PI / 180);
  }
}

TEST(RefineSkeleton, SoftTissueArtefactGivesTheTruthCloserThanSynthesisAlone) {
  HUMSYNTH_SKIP_UNDER_SANITIZERS();
  // 1 mm noise and markers sliding 5 mm per radian of their segment's proximal joint: the
  // artefact drags each cluster's frame, which the per-joint fit takes for joint motion; the
  // bundle weighs each marker on its own through the whole chain.
  for (PerformerMotion motion :
       {PerformerMotion::kWalk, PerformerMotion::kDance, PerformerMotion::kRom}) {
    SCOPED_TRACE(std::string(PerformerMotionName(motion)));
    const Capture c = Generate(motion, 1200, 1.0, 5.0);
    const SynthesisResult alone = Synthesize(c.frames, false);
    const SynthesisResult refined = Synthesize(c.frames, true);
    const Closeness before = CloseTo(alone.skeleton, c);
    const Closeness after = CloseTo(refined.skeleton, c);
    SCOPED_TRACE(Describe("synthesis alone", before) + "\n" + Describe("refined", after));
    EXPECT_LT(after.centres_m, before.centres_m);
    EXPECT_LT(after.t_centres_m, before.t_centres_m);
    EXPECT_LT(after.axes_world_rad, before.axes_world_rad);
    EXPECT_LT(after.axes_segment_rad, before.axes_segment_rad);
  }
}

TEST(RefineSkeleton, WithoutMarkersTheSkeletonComesBackAsItWas) {
  PerformerOptions options;
  options.frames = 60;
  const Performer p = GeneratePerformer(options);
  // Segment poses alone (the true segment frames carry no markers): nothing to refine on.
  const SynthesisResult r = SynthesizeSkeleton(p.true_segments);
  ASSERT_TRUE(r.skeleton.markers.empty());
  for (const std::string& m : r.messages) EXPECT_EQ(m.find("refine"), std::string::npos) << m;
  const RefinementResult refined =
      RefineSkeleton(r.skeleton, WorldMarkers{}, r.trajectory, RefinementOptions{});
  EXPECT_TRUE(refined.frames.empty());
  ASSERT_EQ(refined.messages.size(), 1u);
  EXPECT_NE(refined.messages[0].find("left out"), std::string::npos) << refined.messages[0];
  ASSERT_EQ(refined.skeleton.joints.size(), r.skeleton.joints.size());
  for (std::size_t k = 0; k < r.skeleton.joints.size(); ++k) {
    EXPECT_EQ(refined.skeleton.joints[k].center, r.skeleton.joints[k].center);
  }
}

TEST(SynthesizeSkeleton, RefinesOnTheMarkersUnlessToldNotTo) {
  const Capture c = Generate(PerformerMotion::kRom, 240, 1.0, 0.0);
  const SynthesisResult alone = Synthesize(c.frames, false);
  const SynthesisResult refined = Synthesize(c.frames, true, 100);
  // Left out, the skeleton is the per-joint synthesis as it solved each joint.
  for (std::size_t k = 0; k < alone.skeleton.joints.size(); ++k) {
    EXPECT_EQ(alone.skeleton.joints[k].center, alone.solutions[k].joint.center);
  }
  for (const std::string& m : alone.messages) EXPECT_EQ(m.find("refine"), std::string::npos) << m;
  // Refined: a line per joint that has a structure to move, and the marker rms before and after.
  int joints = 0, summaries = 0;
  for (const std::string& m : refined.messages) {
    joints += m.find(": refined on the markers: ") != std::string::npos;
    summaries += m.rfind("refinement on 100 frames: marker rms ", 0) == 0;
  }
  EXPECT_EQ(joints, 13);
  EXPECT_EQ(summaries, 1);
  EXPECT_LE(RefinedRms(refined), 2.0e-3);  // √3 mm of noise less what the poses take (above)
  // The same joints, hinges and frames; the structure moved, by no more than the noise can move
  // it (a few mm; a centimetre is a bad fit).
  ASSERT_EQ(refined.skeleton.joints.size(), alone.skeleton.joints.size());
  EXPECT_EQ(refined.trajectory.hinges, alone.trajectory.hinges);
  EXPECT_EQ(refined.trajectory.FrameCount(), 240);
  double moved = 0.0;
  for (std::size_t k = 0; k < alone.skeleton.joints.size(); ++k) {
    const double d = (refined.skeleton.joints[k].center - alone.skeleton.joints[k].center).norm();
    if (refined.skeleton.joints[k].type == JointType::kRigid) {
      EXPECT_EQ(d, 0.0) << alone.skeleton.joints[k].name;
    }
    moved = std::max(moved, d);
  }
  EXPECT_GT(moved, 1e-5);
  EXPECT_LT(moved, 1e-2);
  // Every marker still on its segment, its place recomputed from the refined body origin.
  ASSERT_EQ(refined.skeleton.markers.size(), alone.skeleton.markers.size());
  for (const SkeletonMarker& m : refined.skeleton.markers)
    EXPECT_LE(m.local.norm(), 0.6) << m.label;
}

TEST(RefinementOptions, RejectsTooFewFramesAndBadWeights) {
  RefinementOptions options;
  options.frames = 5;
  EXPECT_TRUE(testing::ThrowsInputErrorWith([&] { options.Validate(); }, {"frames", "5"}));
  options = RefinementOptions{};
  options.robust_scale_m = 0.0;
  EXPECT_TRUE(testing::ThrowsInputErrorWith([&] { options.Validate(); }, {"robust scale"}));
  options = RefinementOptions{};
  options.prior_m_per_unit = -1.0;
  EXPECT_TRUE(testing::ThrowsInputErrorWith([&] { options.Validate(); }, {"prior"}));
  options = RefinementOptions{};
  options.max_iterations = 0;
  EXPECT_TRUE(testing::ThrowsInputErrorWith([&] { options.Validate(); }, {"iterations"}));
  options = RefinementOptions{};
  options.least_range_rad = -0.1;
  EXPECT_TRUE(testing::ThrowsInputErrorWith([&] { options.Validate(); }, {"range"}));
  // Before minutes of synthesis, not after.
  SynthesisOptions synthesis;
  synthesis.refine_frames = 3;
  EXPECT_TRUE(testing::ThrowsInputErrorWith([&] { synthesis.Validate(); }, {"frames", "3"}));
  synthesis.refine = false;
  EXPECT_NO_THROW(synthesis.Validate());
}

// rms over the fitted frames of each frame's marker rms.
double OverallRms(const MarkerIkResult& fit) {
  double sum = 0.0;
  int n = 0;
  for (double r : fit.rms_m) {
    if (!std::isnan(r)) sum += r * r, ++n;
  }
  return std::sqrt(sum / n);
}

TEST(SynthesizeSkeleton, HoldsAJointTheRefinementWouldMoveBeyondBelief) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  HUMSYNTH_SKIP_UNDER_SANITIZERS();
  // A real gait capture in the paper's topology: the trunk bends where its lumbar is rigid, and
  // the bundle would buy a better marker fit by moving the neck 9 cm, 58× the σ synthesis found
  // it to. Such a joint is not the performer's: it stays as synthesis found it, a message says
  // why, and the rest is refined again around it. Whatever is taken moves no joint beyond
  // belief (10σ and 20 mm, 10σ and 15°), and fits the whole capture's markers closer.
  const std::string path = (testing::SharedDir() / "mocap/qualisys_gait/Qualisys.c3d").string();
  const SegmentFrames frames = ReadCapture(path).frames;
  SynthesisOptions options;
  options.topology = PaperTopology();
  options.refine = false;
  const SynthesisResult alone = SynthesizeSkeleton(frames, options);
  options.refine = true;
  const SynthesisResult refined = SynthesizeSkeleton(frames, options);
  ASSERT_EQ(refined.skeleton.joints.size(), alone.skeleton.joints.size());
  int neck_held = 0;
  for (const std::string& m : refined.messages) {
    neck_held += m.rfind("neck: held as synthesis found it: refined with the rest, neck's", 0) == 0;
  }
  EXPECT_EQ(neck_held, 1);
  for (std::size_t k = 0; k < alone.skeleton.joints.size(); ++k) {
    const SkeletonJoint& before = alone.skeleton.joints[k];
    const SkeletonJoint& after = refined.skeleton.joints[k];
    SCOPED_TRACE(before.name);
    if (before.name == "neck") {
      EXPECT_EQ(after.center, before.center);
      EXPECT_EQ(after.axes, before.axes);
    }
    if (!before.uncertainty) continue;
    const JointUncertainty& u = *before.uncertainty;
    const bool revolute = before.type == JointType::kRevolute;
    const Eigen::Vector3d step = after.center - before.center;
    const double moved = revolute ? step.cross(after.axes[0]).norm() : step.norm();
    EXPECT_TRUE(moved <= 0.02 || moved <= 10 * (revolute ? u.line_m : u.centre_m)) << moved;
    for (std::size_t a = 0; a < u.axes_rad.size() && before.type != JointType::kSpherical; ++a) {
      const double turned = std::acos(std::clamp(after.axes[a].dot(before.axes[a]), -1.0, 1.0));
      EXPECT_TRUE(turned <= 15 * M_PI / 180 || turned <= 10 * u.axes_rad[a]) << turned;
    }
  }
  ASSERT_TRUE(alone.marker_fit && refined.marker_fit);
  EXPECT_LT(OverallRms(*refined.marker_fit), OverallRms(*alone.marker_fit));
}

TEST(SynthesizeSkeleton, HoldsAJointItsMotionDoesNotDetermine) {
  HUMSYNTH_SKIP_UNDER_SANITIZERS();
  // The default topology frees the lumbar (S), which on the performer, rigid there, never turns
  // beyond the frames' noise: nothing locates its centre, which the bundle would otherwise move
  // by decimetres to fit that noise. Held, it stays as synthesis found it, and the rest refines.
  const Capture c = Generate(PerformerMotion::kWalk, 600, 1.0, 0.0);
  SynthesisOptions options;
  options.refine = false;
  const SynthesisResult alone = SynthesizeSkeleton(c.frames, options);
  options.refine = true;
  const SynthesisResult refined = SynthesizeSkeleton(c.frames, options);
  const SkeletonJoint* lumbar = refined.skeleton.find("lumbar");
  ASSERT_NE(lumbar, nullptr);
  ASSERT_EQ(lumbar->type, JointType::kSpherical);
  EXPECT_EQ(lumbar->center, alone.skeleton.find("lumbar")->center);
  int held = 0, refused = 0;
  for (const std::string& m : refined.messages) {
    held += m.rfind("lumbar: held as synthesis found it", 0) == 0;
    refused += m.rfind("refinement not taken", 0) == 0;
  }
  EXPECT_EQ(held, 1);
  EXPECT_EQ(refused, 0);
  EXPECT_NE(refined.skeleton.find("knee_l")->center, alone.skeleton.find("knee_l")->center);
}

}  // namespace
}  // namespace humsynth::synth
