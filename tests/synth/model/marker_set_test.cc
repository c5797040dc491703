#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/synth/model/marker_set.h>

namespace humsynth::synth {
namespace {

// Knee markers serve thigh and shank, as the built-in sets have them.
const MarkerSet kLeg{"leg", {{"thigh_l", {"LTHI", "LKNE"}}, {"shank_l", {"LKNE", "LTIB", "LANK"}}}};

TEST(MarkerSetData, FindGivesTheSegmentsLabels) {
  ASSERT_NE(kLeg.find("shank_l"), nullptr);
  EXPECT_THAT(*kLeg.find("shank_l"), ::testing::ElementsAre("LKNE", "LTIB", "LANK"));
  EXPECT_EQ(kLeg.find("foot_l"), nullptr);
}

TEST(MarkerSetData, AllLabelsListsEachLabelOnceInFirstUseOrder) {
  EXPECT_THAT(kLeg.AllLabels(), ::testing::ElementsAre("LTHI", "LKNE", "LTIB", "LANK"));
  EXPECT_TRUE(MarkerSet{}.AllLabels().empty());
}

}  // namespace
}  // namespace humsynth::synth
