#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/capture/c3d.h>
#include <humsynth/synth/capture/capture_reader.h>
#include <humsynth/synth/capture/trc.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>

namespace humsynth::synth {

MarkerCapture ReadMarkerCapture(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".c3d") {
    MarkerCapture capture = ReadC3d(path);
    MarkPlugInGaitModeledPoints(capture);
    return capture;
  }
  if (extension == ".trc") return ReadTrc(path);
  throw InputError(path + ": unknown capture format '" + extension +
                   "' (humsynth reads .c3d and .trc markers, .bvh joints and .asf/.amc bones)");
}

void MarkPlugInGaitModeledPoints(MarkerCapture& capture) {
  // Plug-in Gait's segment codes; each gets four points: origin, anterior, lateral, proximal.
  // They come as a group, so a code counts only when its origin and anterior points are both
  // there: a lone RCLA is a clavicle marker, RCLO+RCLA+… are the clavicle segment's points.
  static constexpr std::array<std::string_view, 11> kSegments = {
      "PEL", "FE", "TI", "FO", "TO", "HED", "CL", "TRX", "HU", "RA", "HN"};
  auto code_of = [](std::string_view label) -> std::string_view {
    if (label.size() < 3 || std::string_view("OALP").find(label.back()) == std::string_view::npos) {
      return {};
    }
    std::string_view code = label.substr(0, label.size() - 1);
    std::string_view body = code;
    if ((body.front() == 'L' || body.front() == 'R') && body.size() > 2) body.remove_prefix(1);
    for (std::string_view segment : kSegments) {
      if (body == segment) return code;
    }
    return {};
  };
  auto has = [&](const std::string& label) { return capture.MarkerIndex(label) >= 0; };
  std::vector<std::size_t> modeled;
  for (std::size_t i = 0; i < capture.labels.size(); ++i) {
    if (capture.types[i] != PointType::kMarker) continue;
    const std::string_view label = MarkerLabel(capture.labels[i]);
    const std::string_view code = code_of(label);
    if (label.rfind("CentreOfMass", 0) == 0 ||
        (!code.empty() && has(std::string(code) + "O") && has(std::string(code) + "A"))) {
      modeled.push_back(i);
    }
  }
  for (std::size_t i : modeled) capture.types[i] = PointType::kModeled;
}

}  // namespace humsynth::synth
