#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/synth/model/body_model.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/capture/marker_set.h>

#include <filesystem>
#include <fstream>

namespace humsynth::synth {
namespace {

using ::testing::HasSubstr;

MarkerCapture CaptureWithLabels(const std::vector<std::string>& labels,
                                const std::string& path = "x.c3d") {
  MarkerCapture c;
  c.path = path;
  c.labels = labels;
  c.types.assign(labels.size(), PointType::kMarker);
  return c;
}

TEST(MarkerSet, FullBodyBuiltinsCoverEverySegmentWithAtLeastTwoMarkers) {
  for (const MarkerSet& set : {PluginGaitMarkerSet(), CmuMarkerSet()}) {
    EXPECT_EQ(set.segments.size(), Segments().size()) << set.name;
    for (const auto& [segment, labels] : set.segments) {
      EXPECT_GE(labels.size(), 2u) << set.name << " " << segment;
    }
  }
  // The files compiled in from markersets/ parse, and each segment they list has 3 markers.
  const std::vector<MarkerSet> all = BuiltinMarkerSets();
  ASSERT_EQ(all.size(), 7u);
  for (std::size_t i = 2; i < all.size(); ++i) {
    EXPECT_FALSE(all[i].segments.empty()) << all[i].name;
    for (const auto& [segment, labels] : all[i].segments) {
      EXPECT_GE(labels.size(), 3u) << all[i].name << " " << segment;
    }
  }
  EXPECT_EQ(CmuMarkerSet().AllLabels().size(), 41u);  // the CMU database's 41-marker set
  EXPECT_EQ(*PluginGaitMarkerSet().find("pelvis"),
            (std::vector<std::string>{"LASI", "RASI", "LPSI", "RPSI", "SACR"}));
}

TEST(MarkerSet, JsonRoundTrip) {
  const MarkerSet set = CmuMarkerSet();
  const MarkerSet back = ParseMarkerSet(MarkerSetToJson(set), "cmu.json");
  EXPECT_EQ(back.name, set.name);
  EXPECT_EQ(back.segments, set.segments);
}

TEST(MarkerSet, ParseErrorsNameTheFileAndThePlace) {
  auto message = [](const std::string& text) {
    try {
      ParseMarkerSet(text, "set.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message("{\"format\": \"humsynth.markerset/1\", "), HasSubstr("set.json: byte"));
  EXPECT_THAT(message("{\"format\": \"other\", \"segments\": {}}"), HasSubstr("\"format\""));
  EXPECT_THAT(message("{\"format\": \"humsynth.markerset/1\", \"segments\": {\"tail\": [\"A\"]}}"),
              HasSubstr("unknown segment 'tail'"));
  EXPECT_THAT(
      message("{\"format\": \"humsynth.markerset/1\", \"segments\": {\"head\": [\"A\", 3]}}"),
      HasSubstr("segments.head[1]: expected a string label"));
  EXPECT_THAT(message("{\"format\": \"humsynth.markerset/1\"}"), HasSubstr("\"segments\""));
  EXPECT_THAT(message("[1, 2]"), HasSubstr("expected a JSON object"));
}

TEST(MarkerSet, AutomaticChoiceFollowsThePelvisMarkers) {
  std::vector<std::string> cmu = CmuMarkerSet().AllLabels();
  for (std::string& label : cmu) label = "Male:" + label;  // subject prefixes are ignored
  EXPECT_EQ(ChooseMarkerSet("", CaptureWithLabels(cmu)).name, "cmu");
  EXPECT_EQ(ChooseMarkerSet("", CaptureWithLabels(PluginGaitMarkerSet().AllLabels())).name,
            "plug-in-gait");
}

TEST(MarkerSet, NoClearMatchSaysWhatToPass) {
  try {
    ChooseMarkerSet("", CaptureWithLabels({"IAS_L", "IAS_R", "FLE_L"}));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--markerset"));
    EXPECT_THAT(e.what(), HasSubstr("x.c3d"));
  }
}

TEST(MarkerSet, ByNameByFileAndBesideTheCapture) {
  const auto dir = std::filesystem::temp_directory_path() / "humsynth_markerset_test";
  std::filesystem::create_directories(dir);
  MarkerSet custom{"custom", {{"head", {"A", "B", "C"}}}};
  std::ofstream(dir / "mine.json") << MarkerSetToJson(custom);
  const MarkerCapture capture = CaptureWithLabels({"A", "B", "C"}, (dir / "take.c3d").string());
  EXPECT_EQ(ChooseMarkerSet("cmu", capture).name, "cmu");
  EXPECT_EQ(ChooseMarkerSet((dir / "mine.json").string(), capture).name, "custom");
  std::filesystem::copy_file(dir / "mine.json", dir / "markerset.json",
                             std::filesystem::copy_options::overwrite_existing);
  EXPECT_EQ(ChooseMarkerSet("", capture).name, "custom");
  EXPECT_THROW(ChooseMarkerSet((dir / "absent.json").string(), capture), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace humsynth::synth
