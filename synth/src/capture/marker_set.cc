#include <humsynth/synth/base/atomic_file.h>
#include <humsynth/synth/model/body_model.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/capture/marker_set.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "base/internal/text_format.h"

namespace humsynth::synth {
namespace internal {
const std::vector<std::string>& EmbeddedMarkerSetFiles();
}  // namespace internal
namespace {

// Both built-ins share the upper body and most of the legs; they differ at the pelvis, shank
// and foot. Knee and elbow markers sit near the joint's flexion axis, so they move with both
// neighbouring segments and serve both. Wrist bar markers serve forearm and hand likewise.
MarkerSet WithSides(std::string name,
                    std::vector<std::pair<std::string, std::vector<std::string>>> central,
                    std::vector<std::pair<std::string, std::vector<std::string>>> sided) {
  MarkerSet set{std::move(name), {}};
  for (const auto& segment : Segments()) {
    for (const auto& [seg, labels] : central) {
      if (seg == segment.name) set.segments.emplace_back(seg, labels);
    }
    for (const auto& [seg, labels] : sided) {
      for (const char side : {'l', 'r'}) {
        if (seg + "_" + side != segment.name) continue;
        std::vector<std::string> named;
        for (const std::string& label : labels) {
          named.push_back(std::string(1, side == 'l' ? 'L' : 'R') + label);
        }
        set.segments.emplace_back(segment.name, named);
      }
    }
  }
  return set;
}

}  // namespace

MarkerSet PluginGaitMarkerSet() {
  return WithSides("plug-in-gait",
                   {{"pelvis", {"LASI", "RASI", "LPSI", "RPSI", "SACR"}},
                    {"thorax", {"C7", "T10", "CLAV", "STRN", "RBAK"}},
                    {"head", {"LFHD", "RFHD", "LBHD", "RBHD"}}},
                   {{"upper_arm", {"SHO", "UPA", "ELB"}},
                    {"forearm", {"ELB", "FRM", "WRA", "WRB"}},
                    {"hand", {"WRA", "WRB", "FIN"}},
                    {"thigh", {"THI", "KNE"}},
                    {"shank", {"KNE", "TIB", "ANK"}},
                    {"foot", {"ANK", "HEE", "TOE"}}});
}

MarkerSet CmuMarkerSet() {
  return WithSides("cmu",
                   {{"pelvis", {"LFWT", "RFWT", "LBWT", "RBWT"}},
                    {"thorax", {"C7", "T10", "CLAV", "STRN", "RBAC"}},
                    {"head", {"LFHD", "RFHD", "LBHD", "RBHD"}}},
                   {{"upper_arm", {"SHO", "UPA", "ELB"}},
                    {"forearm", {"ELB", "FRM", "WRA", "WRB"}},
                    {"hand", {"WRA", "WRB", "FIN"}},
                    {"thigh", {"THI", "KNE"}},
                    {"shank", {"KNE", "SHN", "ANK"}},
                    {"foot", {"ANK", "HEE", "TOE", "MT5"}}});
}

std::vector<MarkerSet> BuiltinMarkerSets() {
  std::vector<MarkerSet> sets = {PluginGaitMarkerSet(), CmuMarkerSet()};
  for (const std::string& text : internal::EmbeddedMarkerSetFiles()) {
    sets.push_back(ParseMarkerSet(text, "built-in marker set"));
  }
  return sets;
}

MarkerSet ParseMarkerSet(const std::string& text, const std::string& path) {
  const nlohmann::json doc = internal::ParseJson(text, path);
  auto fail = [&](const std::string& what) { throw InputError(path + ": " + what); };
  if (!doc.is_object()) fail("expected a JSON object");
  if (doc.value("format", std::string()) != "humsynth.markerset/1") {
    fail("\"format\" must be \"humsynth.markerset/1\"");
  }
  MarkerSet set;
  set.name = doc.contains("name") && doc["name"].is_string()
                 ? doc["name"].get<std::string>()
                 : std::filesystem::path(path).stem().string();
  if (!doc.contains("segments") || !doc["segments"].is_object()) {
    fail("\"segments\" must be an object from segment name to a list of marker labels");
  }
  for (const auto& [segment, labels] : doc["segments"].items()) {
    if (SegmentIndex(segment) < 0) {
      std::string known;
      for (const auto& s : Segments()) known += (known.empty() ? "" : ", ") + s.name;
      fail("segments: unknown segment '" + segment + "' (known: " + known + ")");
    }
    if (!labels.is_array()) fail("segments." + segment + ": expected a list of labels");
    std::vector<std::string> names;
    for (std::size_t i = 0; i < labels.size(); ++i) {
      if (!labels[i].is_string()) {
        fail("segments." + segment + "[" + std::to_string(i) + "]: expected a string label");
      }
      names.push_back(labels[i].get<std::string>());
    }
    set.segments.emplace_back(segment, std::move(names));
  }
  // Keep the body order whatever order the file used.
  std::sort(set.segments.begin(), set.segments.end(), [](const auto& a, const auto& b) {
    return SegmentIndex(a.first) < SegmentIndex(b.first);
  });
  return set;
}

MarkerSet ReadMarkerSet(const std::string& path) {
  return ParseMarkerSet(ReadFileBytes(path), path);
}

std::string MarkerSetToJson(const MarkerSet& set) {
  nlohmann::ordered_json doc;
  doc["format"] = "humsynth.markerset/1";
  doc["name"] = set.name;
  doc["segments"] = nlohmann::ordered_json::object();
  for (const auto& [segment, labels] : set.segments) doc["segments"][segment] = labels;
  return doc.dump(2) + "\n";
}

double MarkerSetCoverage(const MarkerSet& set, const MarkerCapture& capture) {
  const std::vector<std::string> labels = set.AllLabels();
  int named = 0;  // the capture's labelled markers; "*12"-style unlabelled points count for none
  for (std::size_t i = 0; i < capture.labels.size(); ++i) {
    const std::string_view label = MarkerLabel(capture.labels[i]);
    named += capture.types[i] == PointType::kMarker && !label.empty() && label.front() != '*';
  }
  int present = 0;
  for (const std::string& label : labels) present += capture.MarkerIndex(label) >= 0;
  if (present == 0) return 0.0;
  // F1 of recall (the set's labels found) and precision (the capture's markers explained): a
  // full-body set on a lower-body capture, or a set on a capture with extra props, still wins
  // over a set that explains less of what is there.
  const double recall = static_cast<double>(present) / static_cast<double>(labels.size());
  const double precision =
      static_cast<double>(present) / static_cast<double>(std::max(named, present));
  return 2 * recall * precision / (recall + precision);
}

MarkerSet ChooseMarkerSet(const std::string& choice, const MarkerCapture& capture) {
  for (const MarkerSet& set : BuiltinMarkerSets()) {
    if (set.name == choice) return set;
  }
  if (!choice.empty()) return ReadMarkerSet(choice);
  const std::filesystem::path beside =
      std::filesystem::path(capture.path).parent_path() / "markerset.json";
  if (std::filesystem::exists(beside)) return ReadMarkerSet(beside.string());

  std::vector<std::pair<double, MarkerSet>> scored;
  for (MarkerSet& set : BuiltinMarkerSets()) {
    const double coverage = MarkerSetCoverage(set, capture);
    scored.emplace_back(coverage, std::move(set));
  }
  std::sort(scored.begin(), scored.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  if (scored[0].first >= 0.5 && scored[0].first - scored[1].first >= 0.1) return scored[0].second;
  char detail[160];
  std::snprintf(detail, sizeof detail, "%s scores %.2f, %s %.2f", scored[0].second.name.c_str(),
                scored[0].first, scored[1].second.name.c_str(), scored[1].first);
  throw InputError(capture.path + ": the marker labels match no built-in marker set clearly (" +
                   detail +
                   " of their labels present); pass --markerset plug-in-gait, cmu or "
                   "a humsynth.markerset/1 file");
}

}  // namespace humsynth::synth
