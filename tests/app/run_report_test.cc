// report.html from a real (small) run: the sections, the plots, and the picture hook.

#include "run_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/synth/base/atomic_file.h>
#include <humsynth/synth/synthetic/performer.h>
#include <tinyxml2.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "replay_command.h"
#include "report/xml_test_support.h"
#include "run_command.h"
#include "synth_command.h"

namespace humsynth::app {
namespace {

namespace fs = std::filesystem;
using report::Elements;
using report::kPixelPng;
using report::ParsesAsXml;
using ::testing::HasSubstr;

// One synthesis and replay of a short generated walk, shared by the tests (0.1 s in release).
class RunReportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs each test in its own process, in parallel: one folder per process.
    dir_ = new fs::path(fs::path(::testing::TempDir()) /
                        ("run_report_test_" + std::to_string(getpid())));
    fs::remove_all(*dir_);
    synth::PerformerOptions performer;
    performer.frames =
        40;  // each test's process repeats this; under the sanitizers ~1 s / 10 frames
    performer.noise_mm = 0.5;
    synth::WritePerformer(synth::GeneratePerformer(performer), (*dir_ / "in").string());
    SynthOptions options;
    options.capture.capture = (*dir_ / "in" / "capture.c3d").string();
    options.output = (*dir_ / "out").string();
    std::ostringstream quiet;
    synth_ = new SynthRun(RunSynth(options, quiet, quiet));
    ReplayCommandOptions replay;
    replay.dir = options.output;
    runs_ = new std::vector<sim::ReplayRun>(ReplayDir(replay, quiet, quiet));
    summary_ = new RunSummary(SummarizeRun("walk", synth_->result.skeleton, *runs_, 1.0));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete summary_;
    delete runs_;
    delete synth_;
    delete dir_;
  }

  RunReportInput Input() const {
    RunReportInput input;
    input.facts = &synth_->facts;
    input.skeleton = &synth_->result.skeleton;
    input.trajectory = &synth_->result.trajectory;
    input.runs = runs_;
    input.summary = summary_;
    input.notes = {"synthesis: a note"};
    return input;
  }

  static fs::path* dir_;
  static SynthRun* synth_;
  static std::vector<sim::ReplayRun>* runs_;
  static RunSummary* summary_;
};

fs::path* RunReportTest::dir_ = nullptr;
SynthRun* RunReportTest::synth_ = nullptr;
std::vector<sim::ReplayRun>* RunReportTest::runs_ = nullptr;
RunSummary* RunReportTest::summary_ = nullptr;

TEST_F(RunReportTest, HoldsEverySectionAndItsPlots) {
  const std::string html = RunReportHtml(Input());
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(html, doc));
  std::vector<std::string> headings;
  for (const tinyxml2::XMLElement* h : Elements(doc, "h2")) headings.push_back(h->GetText());
  EXPECT_THAT(headings, ::testing::ElementsAre("Capture", "Summary per chain", "Skeleton",
                                               "Tracking error over time", "Hinge angles over time",
                                               "Joint torques", "Notes"));
  // 2 error bar charts, 1 tracking plot per mode (2), 1 hinge plot per chain (5), 2 torque charts.
  EXPECT_EQ(Elements(doc, "svg").size(), 11u);
  // chains per mode + hinges: the paper's 27 and the default lumbar's 3
  EXPECT_EQ(Elements(doc, "path", "series").size(), 2u * 5u + 30u);
  EXPECT_EQ(Elements(doc, "img").size(), 0u);  // no pictures given: no section
  // The skeleton table: a row per joint (14 with the lumbar), naming type and chain.
  EXPECT_THAT(html, HasSubstr("<td>knee_l</td><td>T</td><td>thigh_l → shank_l</td>"));
  EXPECT_THAT(html, HasSubstr("<td>lumbar</td><td>S</td><td>pelvis → thorax</td>"));
  EXPECT_THAT(html, HasSubstr("<td>marker set</td><td>generated</td>"));
  EXPECT_THAT(html, HasSubstr("<td>frames</td><td>40</td>"));
}

TEST_F(RunReportTest, PicturesAreEmbeddedOnlyWhenGiven) {
  RunReportInput input = Input();
  input.pictures = {{"t = 0.50 s: the avatar beside the captured frames", "", kPixelPng},
                    {"strip", "an image strip", kPixelPng}};
  const std::string html = RunReportHtml(input);
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(html, doc));
  const auto images = Elements(doc, "img");
  ASSERT_EQ(images.size(), 2u);
  EXPECT_THAT(images[0]->Attribute("src"), HasSubstr("data:image/png;base64,iVBORw0KGgo"));
  EXPECT_STREQ(images[0]->Attribute("alt"), "t = 0.50 s: the avatar beside the captured frames");
  EXPECT_STREQ(images[1]->Attribute("alt"), "an image strip");
  EXPECT_THAT(html, HasSubstr("<h2>Pictures</h2>"));
  input.pictures = {{"not a png", "", "GIF89a"}};
  EXPECT_THROW(RunReportHtml(input), std::invalid_argument);
}

TEST_F(RunReportTest, RunIntoFolderWritesEveryFileOfTheRun) {
  const fs::path folder = *dir_ / "run";
  fs::create_directories(folder);
  RunOptions options;
  options.synth.capture.capture = (*dir_ / "in" / "capture.trc").string();
  options.replay.mode = "kinematic";
  std::ostringstream err;
  const RunSummary summary = RunIntoFolder(options, folder, err);
  EXPECT_EQ(summary.status, RunStatus::kOk);
  EXPECT_EQ(summary.chains.size(), 5u);
  for (const char* file : {"skeleton.json", "avatar.xml", "scene.xml", "tracking.json",
                           "report.html", "run.json", "run.log"}) {
    EXPECT_TRUE(fs::exists(folder / file)) << file;
  }
  EXPECT_EQ(err.str(), "");  // progress is off and nothing failed
  EXPECT_THAT(synth::ReadFileBytes((folder / "run.log").string()), HasSubstr("marker set: "));
}

// run.log's message lines that a reader of the report should see, by kind in the order of the
// pipeline's stages: the capture's and the pictures' notes, the segment fit's, the synthesis',
// each joint's observability, the replays', MuJoCo's about the avatar.
std::vector<std::string> MessagesByKind(const std::string& log) {
  std::vector<std::string> messages;
  for (const char* kind :
       {"note: ", "segments: ", "synthesis: ", "observability: ", "replay ", "MuJoCo: "}) {
    std::istringstream lines(log);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind(kind, 0) == 0) messages.push_back(line);
    }
  }
  return messages;
}

TEST_F(RunReportTest, NotesAreTheStagesMessagesInTheWordsOfRunLog) {
  // The pelvis lost for five frames: the synthesis interpolates the hips' angles there and the
  // replay bridges the root. Two markers of the left foot swapped in one frame: the segment fit
  // says its frame turned faster than a body can.
  synth::PerformerOptions performer;
  performer.frames = 40;
  synth::Performer p = synth::GeneratePerformer(performer);
  for (const std::string& label : *p.marker_set.find("pelvis")) {
    const int k = p.markers.MarkerIndex(label);
    for (int f = 10; f < 15; ++f) p.markers.position(f, k).setConstant(std::nan(""));
  }
  const std::vector<std::string>& foot = *p.marker_set.find("foot_l");
  std::swap(p.markers.position(20, p.markers.MarkerIndex(foot[0])),
            p.markers.position(20, p.markers.MarkerIndex(foot[1])));
  synth::WritePerformer(p, (*dir_ / "gappy").string());
  const fs::path folder = *dir_ / "notes";
  fs::create_directories(folder);
  RunOptions options;
  options.synth.capture.capture = (*dir_ / "gappy" / "capture.c3d").string();
  std::ostringstream err;
  RunIntoFolder(options, folder, err);

  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(synth::ReadFileBytes((folder / "report.html").string()), doc));
  const auto tables = Elements(doc, "table");
  ASSERT_FALSE(tables.empty());
  const tinyxml2::XMLElement* notes_table = tables.back();
  ASSERT_STREQ(notes_table->FirstChildElement("thead")
                   ->FirstChildElement("tr")
                   ->FirstChildElement("th")
                   ->GetText(),
               "note");
  std::vector<std::string> notes;
  for (const tinyxml2::XMLElement* row =
           notes_table->FirstChildElement("tbody")->FirstChildElement("tr");
       row; row = row->NextSiblingElement("tr")) {
    notes.push_back(row->FirstChildElement("td")->GetText());
  }
  const std::vector<std::string> expected =
      MessagesByKind(synth::ReadFileBytes((folder / "run.log").string()));
  EXPECT_EQ(notes, expected);
  for (const char* kind : {"segments: ", "synthesis: ", "observability: ", "replay "}) {
    EXPECT_TRUE(std::any_of(notes.begin(), notes.end(),
                            [&](const std::string& n) { return n.rfind(kind, 0) == 0; }))
        << "no note of kind '" << kind << "': the capture should give one";
  }
}

}  // namespace
}  // namespace humsynth::app
