#include <humsynth/synth/capture/c3d.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/capture/marker_capture.h>
#include <humsynth/synth/capture/trc.h>

#include <algorithm>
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

}  // namespace humsynth::synth
