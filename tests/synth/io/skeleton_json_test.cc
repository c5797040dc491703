#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/io/skeleton_json.h>
#include <humsynth/synth/model/skeleton.h>
#include <humsynth/synth/synthetic/performer.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

namespace humsynth::synth {
namespace {

using ::testing::HasSubstr;

Skeleton Truth() {
  PerformerOptions o;
  o.frames = 10;
  return GeneratePerformer(o).truth;
}

TEST(Skeleton, JsonRoundTripIsExact) {
  Skeleton s = Truth();
  s.joints[3].error = JointErrors{{1e-3, 2e-3}, {0.5e-3, 1.5e-3}, {0.01, 0.02}};
  s.joints[3].hinge_ranges = {{"elbow_l_1", -0.1, 1.9}, {"elbow_l_2", -0.7, 0.4}};
  s.joints[3].observability = {"the centre along g2 is weakly determined"};
  const Skeleton back = ParseSkeleton(SkeletonToJson(s), "skeleton.json");
  ASSERT_EQ(back.joints.size(), s.joints.size());
  for (std::size_t i = 0; i < s.joints.size(); ++i) {
    EXPECT_EQ(back.joints[i].name, s.joints[i].name);
    EXPECT_EQ(back.joints[i].type, s.joints[i].type);
    EXPECT_EQ(back.joints[i].center, s.joints[i].center);  // bit-exact: JSON keeps 17 digits
    EXPECT_EQ(back.joints[i].axes, s.joints[i].axes);
  }
  EXPECT_EQ(back.joints[3].error->rotation_rad.max, 0.02);
  EXPECT_EQ(back.joints[3].hinge_ranges[1].hinge, "elbow_l_2");
  EXPECT_EQ(back.joints[3].observability.size(), 1u);
  EXPECT_EQ(back.segments.size(), 15u);
  EXPECT_EQ(back.HingeNames(), s.HingeNames());
}

TEST(Skeleton, UncertaintyRoundTripsAndIsOptional) {
  Skeleton s = Truth();
  JointUncertainty u;
  u.centre_m = 1.25e-3;
  u.centre_direction = Eigen::Vector3d(0.6, 0.0, -0.8);
  u.axes_rad = {0.0123456789012345, 3e-5};
  u.line_m = 0.0;
  u.undetermined_directions = 1;
  s.joints[3].uncertainty = u;
  const Skeleton back = ParseSkeleton(SkeletonToJson(s), "skeleton.json");
  ASSERT_TRUE(back.joints[3].uncertainty.has_value());
  EXPECT_EQ(back.joints[3].uncertainty->centre_m, u.centre_m);  // bit-exact: 17 digits
  EXPECT_EQ(back.joints[3].uncertainty->centre_direction, u.centre_direction);
  EXPECT_EQ(back.joints[3].uncertainty->axes_rad, u.axes_rad);
  EXPECT_EQ(back.joints[3].uncertainty->line_m, u.line_m);
  EXPECT_EQ(back.joints[3].uncertainty->undetermined_directions, 1);
  EXPECT_FALSE(back.joints[2].uncertainty.has_value());
  const auto doc = nlohmann::json::parse(SkeletonToJson(s));
  EXPECT_EQ(doc["joints"][3]["uncertainty"]["axes_rad"].size(), 2u);
  auto bad = doc;
  bad["joints"][3]["uncertainty"]["line_m"] = "small";
  try {
    ParseSkeleton(bad.dump(), "sk.json");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("sk.json: joints[3].uncertainty.line_m"));
  }
}

TEST(Skeleton, FrameSitesRoundTripAndBadOnesAreNamed) {
  Skeleton s = Truth();
  ASSERT_EQ(s.frame_sites.size(), 15u);  // the generator knows every segment's true frame
  s.frame_sites["thigh_l"] = DualQuaterniond::FromRotationTranslation(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.01, Eigen::Vector3d(0.6, 0.0, 0.8))),
      Eigen::Vector3d(0.1, 0.12, 0.7));
  const Skeleton back = ParseSkeleton(SkeletonToJson(s), "skeleton.json");
  ASSERT_EQ(back.frame_sites.size(), 15u);
  const DualQuaterniond& a = s.frame_sites["thigh_l"];
  const DualQuaterniond& b = back.frame_sites.at("thigh_l");
  EXPECT_EQ(b.translation(), a.translation());  // 17 digits; normalising a unit quaternion
  EXPECT_NEAR((b.rotation().coeffs() - a.rotation().coeffs()).norm(), 0.0, 1e-15);  // rounds
  auto doc = nlohmann::json::parse(SkeletonToJson(s));
  doc["segments"][4]["frame"]["quaternion"] = {1.0, 0.5, 0.0, 0.0};
  try {
    ParseSkeleton(doc.dump(), "sk.json");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("sk.json: segments[4].frame.quaternion: expected a unit"));
  }
  doc["segments"][4].erase("frame");
  EXPECT_EQ(ParseSkeleton(doc.dump(), "sk.json").frame_sites.size(), 14u);  // optional
}

// Three markers on the true skeleton, in an order that is not alphabetical, at positions with no
// short decimal form.
Skeleton WithMarkers() {
  Skeleton s = Truth();
  s.markers = {
      {"RASI", "pelvis", Eigen::Vector3d(0.1 / 3.0, -std::sqrt(2.0) / 10.0, 1e-17), "marker_RASI"},
      {"L ELB", "upper_arm_l", Eigen::Vector3d(-0.02, 1.0 / 7.0, -0.3), "marker_L_ELB"},
      {"C7", "thorax", Eigen::Vector3d(std::exp(-3.0), 0.0, 0.25), "marker_C7"}};
  return s;
}

TEST(Skeleton, MarkersRoundTripExactlyInTheirOrder) {
  const Skeleton s = WithMarkers();
  const std::string text = SkeletonToJson(s);
  const auto doc = nlohmann::ordered_json::parse(text);
  ASSERT_TRUE(doc.at("markers").is_object());
  EXPECT_EQ(doc["markers"].begin().key(), "RASI");  // the skeleton's order, not alphabetical
  EXPECT_EQ(doc["markers"]["L ELB"]["site"], "marker_L_ELB");
  EXPECT_EQ(doc["markers"]["C7"]["segment"], "thorax");
  const Skeleton back = ParseSkeleton(text, "skeleton.json");
  ASSERT_EQ(back.markers.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(back.markers[k].label, s.markers[k].label);
    EXPECT_EQ(back.markers[k].segment, s.markers[k].segment);
    EXPECT_EQ(back.markers[k].local, s.markers[k].local);  // bit-exact: 17 digits
    EXPECT_EQ(back.markers[k].site, s.markers[k].site);
  }
  // A skeleton without markers writes no key, and a file without one reads as before.
  EXPECT_FALSE(nlohmann::json::parse(SkeletonToJson(Truth())).contains("markers"));
  EXPECT_TRUE(ParseSkeleton(SkeletonToJson(Truth()), "skeleton.json").markers.empty());
}

TEST(Skeleton, BadMarkersNameTheField) {
  const auto good = nlohmann::ordered_json::parse(SkeletonToJson(WithMarkers()));
  auto message = [](const nlohmann::ordered_json& doc) {
    try {
      ParseSkeleton(doc.dump(), "sk.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  auto doc = good;
  doc["markers"] = nlohmann::ordered_json::array();
  EXPECT_THAT(message(doc), HasSubstr("sk.json: markers: expected an object"));
  doc = good;
  doc["markers"]["C7"]["local"] = {0.1, 0.2};
  EXPECT_THAT(message(doc), HasSubstr("sk.json: markers[\"C7\"].local: expected [x, y, z]"));
  doc = good;
  doc["markers"]["C7"]["local"][2] = "up";
  EXPECT_THAT(message(doc), HasSubstr("sk.json: markers[\"C7\"].local[2]: expected a number"));
  doc = good;
  doc["markers"]["RASI"].erase("segment");
  EXPECT_THAT(message(doc), HasSubstr("sk.json: markers[\"RASI\"]: missing \"segment\""));
  doc = good;
  doc["markers"]["RASI"]["segment"] = "tail";
  EXPECT_THAT(message(doc), HasSubstr("sk.json: markers[\"RASI\"].segment: 'tail' is not a "
                                      "segment of this skeleton"));
  doc = good;
  doc["markers"]["RASI"]["site"] = 7;
  EXPECT_THAT(message(doc), HasSubstr("sk.json: markers[\"RASI\"].site: expected a string"));
  doc = good;
  doc["markers"]["RASI"]["site"] = "RASI";
  EXPECT_THAT(message(doc), HasSubstr("sk.json: markers[\"RASI\"].site: 'RASI' is not a marker "
                                      "site name"));
  doc = good;
  doc["markers"]["C7"]["site"] = "marker_RASI";
  EXPECT_THAT(message(doc), HasSubstr("sk.json: markers[\"C7\"].site: 'marker_RASI' is another "
                                      "marker's site too"));
  doc = good;
  doc["markers"]["C7"] = "thorax";
  EXPECT_THAT(message(doc), HasSubstr("sk.json: markers[\"C7\"]: missing \"segment\""));
}

TEST(Skeleton, FollowsTheDesignedFormat) {
  const auto doc = nlohmann::json::parse(SkeletonToJson(Truth()));
  EXPECT_EQ(doc["format"], "humsynth.skeleton/1");
  EXPECT_EQ(doc["units"]["length"], "m");
  EXPECT_EQ(doc["reference_frame"]["index"], 0);
  const auto& neck = doc["joints"][1];
  EXPECT_EQ(neck["name"], "neck");
  EXPECT_EQ(neck["type"], "S");
  EXPECT_EQ(neck["parent"], "thorax");
  EXPECT_EQ(neck["child"], "head");
  EXPECT_EQ(neck["center"].size(), 3u);
  EXPECT_EQ(neck["axes"].size(), 3u);
}

TEST(Skeleton, ParseErrorsNameTheField) {
  const std::string good = SkeletonToJson(Truth());
  auto message = [](const std::string& text) {
    try {
      ParseSkeleton(text, "sk.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message(good.substr(0, 100)), HasSubstr("sk.json: byte"));
  auto doc = nlohmann::json::parse(good);
  doc["joints"][2]["center"] = {1, 2};
  EXPECT_THAT(message(doc.dump()), HasSubstr("joints[2].center: expected [x, y, z]"));
  doc = nlohmann::json::parse(good);
  doc["joints"][3]["type"] = "ball";
  EXPECT_THAT(message(doc.dump()), HasSubstr("joints[3].type"));
  doc = nlohmann::json::parse(good);
  doc["joints"][3]["axes"][1] = {0.0, 0.0, 2.0};
  EXPECT_THAT(message(doc.dump()), HasSubstr("joints[3]"));
  doc = nlohmann::json::parse(good);
  doc["format"] = "humsynth.skeleton/9";
  EXPECT_THAT(message(doc.dump()), HasSubstr("format"));
}

}  // namespace
}  // namespace humsynth::synth
