#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/synth/analysis/topology_comparison.h>
#include <humsynth/synth/model/topology.h>
#include <humsynth/synth/synthetic/performer.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "support/test_support.h"

namespace humsynth::synth {
namespace {

TEST(CompareTopologies, TrueTypeFitsExactlyFewerDofCannotMoreDofNeedNot) {
  HUMSYNTH_SKIP_UNDER_SANITIZERS();
  PerformerOptions options;
  options.motion = PerformerMotion::kRom;
  options.frames = 300;
  const Performer p = GeneratePerformer(options);
  // The performer's truth is in the paper's topology: the type each joint is given is its true one.
  const TopologyComparison c = CompareTopologies(p.true_segments, {}, PaperTopology());
  ASSERT_EQ(c.joints.size(), 14u);  // every joint, the rigid lumbar included
  EXPECT_THAT(c.messages, ::testing::IsEmpty());
  for (const JointTopologyComparison& j : c.joints) {
    SCOPED_TRACE(j.name);
    const SkeletonJoint* truth = p.truth.find(j.name);
    ASSERT_NE(truth, nullptr);
    EXPECT_EQ(j.topology_type, truth->type);
    ASSERT_EQ(j.fits.size(), 4u);
    const TopologyFit* exact = j.find(truth->type);
    ASSERT_NE(exact, nullptr);
    // Exact data: the true type reproduces every frame (as SolveJoint's own tests: 1e-6).
    EXPECT_LE(exact->errors.rotation_rad.rms, 1e-6);
    EXPECT_LE(exact->errors.position_m.rms, 1e-6);
    for (const TopologyFit& f : j.fits) {
      SCOPED_TRACE(std::string(JointTypeName(f.type)));
      EXPECT_EQ(f.dof, DegreesOfFreedom(f.type));
      if (f.dof < exact->dof) {
        // Too few hinges for a rom motion: off by whole degrees (at least 5.9° seen), far above
        // the exact fit; 1e-2 rad and 1 mm are "clearly larger" with an order of margin.
        EXPECT_GT(f.errors.rotation_rad.rms, 1e-2);
        EXPECT_GT(f.errors.position_m.rms, 1e-3);
      } else {
        // More hinges contain the true joint: at least as good, to the same 1e-6.
        EXPECT_LE(f.errors.rotation_rad.rms, exact->errors.rotation_rad.rms + 1e-6);
        EXPECT_LE(f.errors.position_m.rms, exact->errors.position_m.rms + 1e-6);
      }
    }
  }
  // The telling case: a spherical joint fitted as R is far worse than as S.
  const JointTopologyComparison& shoulder = c.joints[2];
  ASSERT_EQ(shoulder.name, "shoulder_l");
  EXPECT_GT(shoulder.find(JointType::kRevolute)->errors.rotation_rad.rms,
            1e4 * shoulder.find(JointType::kSpherical)->errors.rotation_rad.rms);
}

TEST(CompareTopologies, JsonFollowsTheDocumentedFormat) {
  PerformerOptions options;
  options.frames = 60;
  SegmentFrames frames = GeneratePerformer(options).true_segments;
  frames.segments.pop_back();  // foot_r untracked
  const TopologyComparison c = CompareTopologies(frames, {}, {}, {JointType::kRevolute});
  EXPECT_THAT(c.messages, ::testing::Contains("ankle_r: left out, foot_r is not tracked"));
  const auto doc = nlohmann::json::parse(TopologyComparisonToJson(c));
  EXPECT_EQ(doc["format"], "humsynth.topologies/1");
  EXPECT_EQ(doc["units"]["length"], "m");
  ASSERT_EQ(doc["joints"].size(), 13u);
  const auto& knee = doc["joints"][9];
  EXPECT_EQ(knee["name"], "knee_l");
  EXPECT_EQ(knee["topology_type"], "T");
  EXPECT_EQ(knee["frames_used"], 60);
  ASSERT_EQ(knee["fits"].size(), 1u);
  EXPECT_EQ(knee["fits"][0]["type"], "R");
  EXPECT_EQ(knee["fits"][0]["dof"], 1);
  EXPECT_TRUE(knee["fits"][0]["error"]["rotation_rad"]["rms"].is_number());
  EXPECT_TRUE(knee["fits"][0]["uncertainty"]["line_m"].is_number());
  EXPECT_TRUE(knee["fits"][0]["observability"].is_array());
  EXPECT_EQ(doc["messages"].size(), 1u);
}

}  // namespace
}  // namespace humsynth::synth
