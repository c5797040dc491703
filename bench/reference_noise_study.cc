// How far synthesis lands from a generated performer's true skeleton, in the world at the
// reference configuration, with the child offset and reference fit (humsynth's default) and with
// the paper's model X = J(θ), over several seeds: the numbers behind README's "The reference
// frame's own noise". A plain program (accuracy, not speed).
//
//   reference_noise_study [--seeds N] [--frames N] [--noise MM] [--motion NAME]

#include <humsynth/synth/performer.h>
#include <humsynth/synth/segment_fit.h>
#include <humsynth/synth/skeleton_synthesis.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

namespace hs = humsynth::synth;

constexpr double kDeg = 180.0 / 3.14159265358979323846;

struct Worst {
  double s_centre_m = 0, t_axis_rad = 0, r_axis_rad = 0;
};

double AxisAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), std::abs(a.dot(b)));
}

Worst Compare(const hs::Skeleton& found, const hs::Skeleton& truth) {
  Worst w;
  for (const hs::SkeletonJoint& joint : found.joints) {
    const hs::SkeletonJoint& t = *truth.find(joint.name);
    if (t.type == hs::JointType::kSpherical) {
      w.s_centre_m = std::max(w.s_centre_m, (joint.center - t.center).norm());
      continue;
    }
    for (std::size_t k = 0; k < joint.axes.size(); ++k) {
      double& worst = t.type == hs::JointType::kRevolute ? w.r_axis_rad : w.t_axis_rad;
      worst = std::max(worst, AxisAngle(joint.axes[k], t.axes[k]));
    }
  }
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 8;
  hs::PerformerOptions options;
  options.motion = hs::PerformerMotion::kRom;
  options.frames = 1200;
  options.noise_mm = 1.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--seeds") {
      seeds = std::atoi(argv[i + 1]);
    } else if (flag == "--frames") {
      options.frames = std::atoi(argv[i + 1]);
    } else if (flag == "--noise") {
      options.noise_mm = std::atof(argv[i + 1]);
    } else if (flag == "--motion") {
      options.motion = hs::ParsePerformerMotion(argv[i + 1], "--motion");
    } else {
      std::fprintf(stderr, "unknown option %s\n", argv[i]);
      return 2;
    }
  }
  std::printf("%s, %d frames, %.1f mm noise; worst per skeleton, world at the reference\n",
              std::string(hs::PerformerMotionName(options.motion)).c_str(), options.frames,
              options.noise_mm);
  std::printf("%-5s | %-30s | %s\n", "seed", "humsynth: S mm   T deg   R deg",
              "paper's model: S mm   T deg   R deg");
  for (int seed = 1; seed <= seeds; ++seed) {
    options.seed = seed;
    const hs::Performer p = hs::GeneratePerformer(options);
    const hs::SegmentFrames frames = hs::FitSegmentFrames(p.markers, p.marker_set);
    const Worst ours = Compare(hs::SynthesizeSkeleton(frames).skeleton, p.truth);
    hs::SynthesisOptions paper;
    paper.joint.child_offset = false;
    const Worst theirs = Compare(hs::SynthesizeSkeleton(frames, paper).skeleton, p.truth);
    std::printf("%-5d | %15.2f %7.3f %7.3f | %20.2f %7.3f %7.3f\n", seed, 1e3 * ours.s_centre_m,
                kDeg * ours.t_axis_rad, kDeg * ours.r_axis_rad, 1e3 * theirs.s_centre_m,
                kDeg * theirs.t_axis_rad, kDeg * theirs.r_axis_rad);
  }
  return 0;
}
