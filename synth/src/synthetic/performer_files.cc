#include <humsynth/synth/base/atomic_file.h>
#include <humsynth/synth/capture/c3d.h>
#include <humsynth/synth/capture/marker_set.h>
#include <humsynth/synth/capture/trc.h>
#include <humsynth/synth/io/skeleton_json.h>
#include <humsynth/synth/io/trajectory_csv.h>
#include <humsynth/synth/model/segment_frames.h>
#include <humsynth/synth/synthetic/performer.h>

#include <filesystem>

namespace humsynth::synth {

void WritePerformer(const Performer& performer, const std::string& dir) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path base(dir);
  MarkerCapture capture = performer.markers;
  capture.path = (base / "capture.c3d").string();
  WriteC3d(capture.path, capture, C3dWriteOptions{});

  // TRC files are Y-up by convention (and humsynth reads them so by default).
  const Eigen::Matrix3d world_to_trc = UpAxisRotation('y').transpose();
  MarkerCapture y_up = capture;
  for (Eigen::Vector3d& p : y_up.positions) p = world_to_trc * p;
  y_up.up_axis = 'y';
  y_up.path = (base / "capture.trc").string();
  WriteTrc(y_up.path, y_up, TrcWriteOptions{});

  WriteFileAtomically((base / "markerset.json").string(), MarkerSetToJson(performer.marker_set));
  WriteSkeleton((base / "truth.json").string(), performer.truth);
  WriteTrajectory((base / "truth_trajectory.csv").string(), performer.truth_trajectory);
}

}  // namespace humsynth::synth
