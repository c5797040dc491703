#include "synth_command.h"

#include <humsynth/mjcf_export/scene_mjcf.h>
#include <humsynth/synth/analysis/topology_comparison.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/capture/asf_amc.h>
#include <humsynth/synth/capture/bvh.h>
#include <humsynth/synth/capture/capture_reader.h>
#include <humsynth/synth/capture/marker_set.h>
#include <humsynth/synth/framing/segment_fit.h>
#include <humsynth/synth/io/segments_csv.h>
#include <humsynth/synth/io/skeleton_json.h>
#include <humsynth/synth/io/topology_file.h>
#include <humsynth/synth/io/trajectory_csv.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "number_text.h"

namespace humsynth::app {
namespace {

std::string Extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

// Each joint's uncertainty and the statements of what its motion could not determine.
void LogObservability(const synth::Skeleton& skeleton, std::ostream& log) {
  char line[256];
  for (const synth::SkeletonJoint& j : skeleton.joints) {
    if (j.uncertainty) {
      const synth::JointUncertainty& u = *j.uncertainty;
      std::string text = "uncertainty: " + j.name + ":";
      if (j.type == synth::JointType::kRevolute) {
        std::snprintf(line, sizeof line, " axis line ±%.3f mm", 1e3 * u.line_m);
      } else {
        std::snprintf(line, sizeof line, " centre ±%.3f mm", 1e3 * u.centre_m);
      }
      text += line;
      const std::vector<std::string> hinges = j.joint().HingeNames();
      for (std::size_t k = 0; k < u.axes_rad.size() && k < hinges.size(); ++k) {
        std::snprintf(line, sizeof line, ", axis %s ±%.3f°", hinges[k].c_str(),
                      kDeg * u.axes_rad[k]);
        text += line;
      }
      log << text << "\n";
    }
    for (const std::string& statement : j.observability) {
      log << "observability: " << j.name << ": " << statement << "\n";
    }
  }
}

std::string Format(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

// The marker file's own facts: what `humsynth inspect` says first.
void AddMarkerFacts(const synth::MarkerCapture& capture, const synth::MarkerSet& set,
                    CaptureFacts& facts) {
  int markers = 0;
  long long samples = 0;
  long long missing = 0;
  for (int p = 0; p < capture.PointCount(); ++p) {
    if (capture.types[p] != synth::PointType::kMarker) continue;
    ++markers;
    for (int f = 0; f < capture.FrameCount(); ++f) {
      ++samples;
      if (!capture.Visible(f, p)) ++missing;
    }
  }
  facts.rows.emplace_back("format", capture.format);
  facts.rows.emplace_back("markers", std::to_string(markers));
  facts.rows.emplace_back("missing samples",
                          Format("%.1f %%", samples ? 100.0 * missing / samples : 0.0));
  facts.rows.emplace_back("file units", capture.units);
  facts.rows.emplace_back("first frame number", std::to_string(capture.first_frame));
  facts.rows.emplace_back("marker set", set.name);
}

}  // namespace

synth::SegmentFrames LoadSegmentFrames(const CaptureOptions& options, std::ostream& log,
                                       CaptureFacts* facts) {
  synth::SegmentFrames frames;
  CaptureFacts local_facts;
  CaptureFacts& f = facts ? *facts : local_facts;
  f.rows.emplace_back("file",
                      options.display_path.empty() ? options.capture : options.display_path);
  const std::string extension = Extension(options.capture);
  if (extension == ".amc") {
    const synth::AsfSkeleton skeleton = synth::ReadAsf(synth::FindAsfFor(options.capture));
    const synth::AmcMotion motion = synth::ReadAmc(options.capture, skeleton);
    for (const std::string& note : skeleton.notes) log << "note: " << note << "\n";
    for (const std::string& note : motion.notes) log << "note: " << note << "\n";
    log << "skeleton: " << skeleton.path << "\n";
    f.rows.emplace_back("format", "ASF/AMC (bones taken as segment frames)");
    f.rows.emplace_back("skeleton file", skeleton.path);
    frames =
        synth::SegmentFramesFromAsfAmc(skeleton, motion, options.up.empty() ? 'y' : options.up[0],
                                       options.reference_frame.value_or(0));
  } else if (extension == ".bvh") {
    const synth::BvhMotion motion = synth::ReadBvh(options.capture);
    for (const std::string& note : motion.notes) log << "note: " << note << "\n";
    const synth::BvhMapping mapping =
        options.bvh_map.empty() ? synth::CmuBvhMapping() : synth::ReadBvhMapping(options.bvh_map);
    f.rows.emplace_back("format", "BVH (joints taken as segment frames)");
    f.rows.emplace_back("BVH joints", std::to_string(motion.joints.size()));
    const int reference = options.reference_frame.value_or(0);
    if (reference < 0 || reference >= motion.frame_count) {
      throw InputError(options.capture + ": --reference-frame " + std::to_string(reference) +
                       " is outside the capture's frames 0.." +
                       std::to_string(motion.frame_count - 1));
    }
    frames = synth::SegmentFramesFromBvh(motion, mapping, options.up.empty() ? 'y' : options.up[0],
                                         reference);
  } else {
    const synth::MarkerCapture capture = synth::ReadMarkerCapture(options.capture);
    for (const std::string& note : capture.notes) log << "note: " << note << "\n";
    const synth::MarkerSet set = synth::ChooseMarkerSet(options.markerset, capture);
    log << "marker set: " << set.name << "\n";
    AddMarkerFacts(capture, set, f);
    synth::SegmentFitOptions fit;
    if (!options.up.empty()) fit.up = options.up[0];
    fit.reference_frame = options.reference_frame;
    frames = synth::FitSegmentFrames(capture, set, fit);
  }
  for (const std::string& message : frames.messages) log << "segments: " << message << "\n";
  f.rows.emplace_back("frames", std::to_string(frames.frame_count));
  f.rows.emplace_back("rate", Format("%.6g Hz", frames.rate_hz));
  if (frames.rate_hz > 0) {
    f.rows.emplace_back("duration", Format("%.2f s", frames.frame_count / frames.rate_hz));
  }
  f.rows.emplace_back("segments tracked", std::to_string(frames.segments.size()) + " of 15");
  f.rows.emplace_back("reference frame", std::to_string(frames.reference_frame));
  return frames;
}

SynthRun RunSynth(const SynthOptions& options, std::ostream& out, std::ostream& log) {
  options.avatar.Validate();  // before minutes of synthesis, not after
  SynthRun run;
  run.frames = LoadSegmentFrames(options.capture, log, &run.facts);
  if (!options.capture.display_path.empty()) run.frames.source = options.capture.display_path;
  const synth::SegmentFrames& frames = run.frames;
  synth::SynthesisOptions synthesis;
  synthesis.joint = options.joint;
  synthesis.frame_selection = options.frame_selection;
  synthesis.max_frames = options.max_frames;
  synthesis.repeats = options.repeats;
  if (!options.topology.empty()) synthesis.topology = synth::ReadTopology(options.topology);
  run.result = synth::SynthesizeSkeleton(frames, synthesis);
  const synth::SynthesisResult& result = run.result;
  for (const std::string& message : result.messages) log << "synthesis: " << message << "\n";

  std::filesystem::create_directories(options.output);
  const std::filesystem::path dir(options.output);
  synth::WriteSkeleton((dir / "skeleton.json").string(), result.skeleton);
  synth::WriteTrajectory((dir / "trajectory.csv").string(), result.trajectory);
  synth::WriteSegmentFrames((dir / "segments.csv").string(), frames);
  mjcf_export::WriteAvatar((dir / "avatar.xml").string(), result.skeleton, options.avatar);
  mjcf_export::WriteScene(dir.string());

  char line[256];
  std::snprintf(line, sizeof line, "%-11s %-5s %-26s %9s %9s %9s %6s %8s\n", "joint", "type",
                "centre [m]", "eps rms", "pos mm", "rot deg", "iters", "ms");
  out << line;
  for (std::size_t i = 0; i < result.skeleton.joints.size(); ++i) {
    const synth::SkeletonJoint& j = result.skeleton.joints[i];
    const synth::JointSolution& s = result.solutions[i];
    std::snprintf(line, sizeof line, "%-11s %-5s (%7.3f %7.3f %7.3f) %9.5f %9.2f %9.2f %6d %8.1f\n",
                  j.name.c_str(), std::string(synth::JointTypeName(j.type)).c_str(), j.center.x(),
                  j.center.y(), j.center.z(), j.error->dq.rms, 1e3 * j.error->position_m.rms,
                  j.error->rotation_rad.rms * 180.0 / M_PI, s.report.iterations,
                  1e3 * s.report.seconds);
    out << line;
  }
  std::snprintf(line, sizeof line,
                "%d joints, %d hinges, %d frames in %.3f s; wrote "
                "%s/{skeleton.json,trajectory.csv,segments.csv,avatar.xml,scene.xml}\n",
                static_cast<int>(result.skeleton.joints.size()), result.skeleton.Dof(),
                frames.frame_count, result.seconds, options.output.c_str());
  out << line;
  LogObservability(result.skeleton, log);

  if (options.compare_topologies) {
    const synth::TopologyComparison comparison =
        synth::CompareTopologies(frames, options.joint, synthesis.topology);
    for (const std::string& message : comparison.messages) log << "topologies: " << message << "\n";
    synth::WriteTopologyComparison((dir / "topologies.json").string(), comparison);
    out << "\nevery joint fitted as each type (errors over its frames):\n"
        << synth::TopologyComparisonTable(comparison) << "wrote " << options.output
        << "/topologies.json\n";
  }
  return run;
}

}  // namespace humsynth::app
