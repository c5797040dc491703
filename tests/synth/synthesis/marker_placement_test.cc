#include <gtest/gtest.h>
#include <humsynth/synth/framing/segment_fit.h>
#include <humsynth/synth/model/skeleton_kinematics.h>
#include <humsynth/synth/synthesis/marker_placement.h>
#include <humsynth/synth/synthesis/skeleton_synthesis.h>
#include <humsynth/synth/synthetic/performer.h>

#include <set>

namespace humsynth::synth {
namespace {

TEST(PlaceMarkers, NoiseFreeModelMarkersFollowTheCapturedOnes) {
  PerformerOptions options;
  options.motion = PerformerMotion::kRom;
  options.frames = 240;
  const Performer p = GeneratePerformer(options);
  const SegmentFrames frames = FitSegmentFrames(p.markers, p.marker_set);
  const SynthesisResult r = SynthesizeSkeleton(frames);
  const Skeleton& skeleton = r.skeleton;
  ASSERT_EQ(skeleton.markers.size(), frames.markers.labels.size());
  std::set<std::string> sites;
  for (const SkeletonMarker& m : skeleton.markers) {
    EXPECT_TRUE(sites.insert(m.site).second) << m.site;
    EXPECT_EQ(m.site, "marker_" + m.label);  // the performer's labels are valid names already
    // A marker sits on its body: within a segment's reach (0.6 m) of the body origin.
    EXPECT_LE(m.local.norm(), 0.6) << m.label;
  }
  const SkeletonKinematics kinematics(skeleton);
  KinematicState state;
  double worst = 0.0;
  for (int f = 0; f < r.trajectory.FrameCount(); f += 7) {
    kinematics.Pose(kinematics.RootDisplacement(r.trajectory.root[f]),
                    &r.trajectory.angles[f * r.trajectory.hinges.size()], state);
    for (const SkeletonMarker& m : skeleton.markers) {
      const int k = frames.markers.find(m.label);
      ASSERT_GE(k, 0);
      if (!frames.markers.Visible(f, k)) continue;
      const Eigen::Vector3d model =
          state.segments[kinematics.SegmentIndex(m.segment)](skeleton.MarkerReference(m));
      worst = std::max(worst, (model - frames.markers.position(f, k)).norm());
    }
  }
  // Noise-free, synthesis recovers the structure to its solver's tolerance (joint centres to
  // well under 0.1 mm), and the marker fit the angles but for its hold's lag: each hinge is
  // pulled towards the frame before's angle with a weight (10 mm/rad)² against the (lever arm)²
  // of the markers that see it, 1.3 % for the weakest (a wrist, three markers 5 cm off), of a
  // step between frames of up to 0.03 rad: 4e-4 rad, which misses markers a few centimetres
  // further out by tens of µm (25 µm measured).
  EXPECT_LE(worst, 5e-5);
}

TEST(PlaceMarkers, SiteNamesAreValidAndUnique) {
  EXPECT_EQ(MarkerSiteName("LASI", {}), "marker_LASI");
  EXPECT_EQ(MarkerSiteName("Subject 1 R.Knee#2", {}), "marker_Subject_1_R.Knee_2");
  EXPECT_EQ(MarkerSiteName("R Knee", {"marker_R_Knee"}), "marker_R_Knee_2");
  EXPECT_EQ(MarkerSiteName("R Knee", {"marker_R_Knee", "marker_R_Knee_2"}), "marker_R_Knee_3");
}

}  // namespace
}  // namespace humsynth::synth
