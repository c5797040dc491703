// The paper's study (Sect. V) reproduced on humsynth: per-chain errors and times (Fig. 6), per
// case study and joint type (Fig. 7), and its two claims checked: how many frames give a first
// acceptable approximation (real data: at most 4; synthetic: 12–15), and whether S-joint error is
// at least twice the R- and T-joint error. Case studies: generated stand-ins for MATH-STR and
// MATH-NOISY-STR, generated walk/arms/legs/wander/dance performers with noise, soft-tissue
// artefact and gaps, and the real captures of ../shared/mocap (skipped, saying so, when absent).
//
//   paper_study [--shared DIR] [--out FILE.md] [--max-frames N]
//
// --out writes the tables as Markdown to FILE and the per-joint rows as CSV beside it
// (FILE with its extension replaced by .csv).

#include <humsynth/synth/analysis/skeleton_comparison.h>
#include <humsynth/synth/capture/bvh.h>
#include <humsynth/synth/capture/capture_reader.h>
#include <humsynth/synth/framing/segment_fit.h>
#include <humsynth/synth/math/error_metric.h>
#include <humsynth/synth/model/body_model.h>
#include <humsynth/synth/model/topology.h>
#include <humsynth/synth/synthesis/joint_estimate.h>
#include <humsynth/synth/synthesis/joint_synthesis.h>
#include <humsynth/synth/synthesis/skeleton_synthesis.h>
#include <humsynth/synth/synthetic/performer.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace hs = humsynth::synth;
namespace fs = std::filesystem;
using hs::JointType;

constexpr double kDeg = 180.0 / M_PI;
// Sample counts tried for claim (i), evenly spaced over the clip.
constexpr int kFrameCounts[] = {2, 3, 4, 5, 6, 8, 10, 12, 15, 20, 30, 40};
// Claim (i)'s acceptance: errors on ALL frames within this factor of the all-frames structure's,
// or within the absolute slack below (noise-free data have all-frames errors near zero).
constexpr double kAcceptFactor = 1.5;
constexpr double kSlackPositionM = 0.5e-3;
constexpr double kSlackRotationRad = 0.25 / kDeg;

const char* kChains[] = {"head", "arm_l", "arm_r", "leg_l", "leg_r"};

std::string ChainOf(const std::string& joint) {
  if (joint == "neck") return "head";
  const std::string side = joint.substr(joint.size() - 2);  // "_l" or "_r"
  if (joint.rfind("shoulder", 0) == 0 || joint.rfind("elbow", 0) == 0 ||
      joint.rfind("wrist", 0) == 0) {
    return "arm" + side;
  }
  return "leg" + side;
}

// One solved joint of one case.
struct JointRow {
  std::string case_name;
  bool real = false;
  std::string joint, chain;
  JointType type = JointType::kRigid;
  int frames = 0;
  double eps_mean = 0, eps_rms = 0, position_mm = 0, rotation_deg = 0;
  double ms = 0;
  int iterations = 0;
  // Against the truth (generated cases only); NaN otherwise.
  double centre_error_mm = NAN, axis_error_deg = NAN;
  // Claim (i): smallest sample count acceptable on all frames, 0 = none in kFrameCounts.
  int frames_needed = 0;
};

struct CaseResult {
  std::string name;
  bool real = false;
  std::string note;  // source, frames, rate, marker set, subsampling
  std::vector<JointRow> joints;
  std::string error;  // non-empty when the case failed
  double seconds = 0;
};

// Evenly spaced samples of a motion, first to last.
hs::JointMotion Subsample(const hs::JointMotion& motion, int count) {
  const std::size_t n = motion.relative.size();
  if (n <= static_cast<std::size_t>(count)) return motion;
  hs::JointMotion out;
  out.parent_origin = motion.parent_origin;
  out.child_origin = motion.child_origin;
  for (int k = 0; k < count; ++k) {
    const std::size_t i = static_cast<std::size_t>(k) * (n - 1) / (count - 1);
    out.frames.push_back(motion.frames[i]);
    out.relative.push_back(motion.relative[i]);
  }
  return out;
}

// Errors of a structure on every frame of `motion` with each frame's angles from the closed form
// (the structure held): the same per-frame inverse kinematics for every structure compared.
hs::JointErrors ErrorsOnAllFrames(const hs::Joint& joint, const hs::JointMotion& motion) {
  const int dof = joint.Dof();
  std::vector<double> angles(motion.relative.size() * dof);
  for (std::size_t i = 0; i < motion.relative.size(); ++i) {
    hs::EstimateAngles(joint, motion.relative[i].real(), &angles[i * dof]);
  }
  return hs::MeasureJointErrors(joint, angles, motion.relative, motion.child_origin);
}

// Claim (i) for one joint.
int FramesNeeded(const std::string& name, JointType type, const hs::JointMotion& motion,
                 const hs::Joint& all_frames_joint) {
  const hs::JointErrors reference = ErrorsOnAllFrames(all_frames_joint, motion);
  const double position_limit = std::max(kAcceptFactor * reference.position_m.rms,
                                         reference.position_m.rms + kSlackPositionM);
  const double rotation_limit = std::max(kAcceptFactor * reference.rotation_rad.rms,
                                         reference.rotation_rad.rms + kSlackRotationRad);
  for (int n : kFrameCounts) {
    if (static_cast<std::size_t>(n) > motion.relative.size()) break;
    try {
      const hs::JointMotion few = Subsample(motion, n);
      const hs::JointEstimate estimate = hs::EstimateJoint(name, type, few);
      const hs::JointSolution s = hs::SolveJoint(name, type, few, estimate);
      bool finite = s.joint.center.allFinite();
      for (const auto& a : s.joint.axes) finite = finite && a.allFinite();
      if (!finite) continue;
      const hs::JointErrors e = ErrorsOnAllFrames(s.joint, motion);
      if (e.position_m.rms <= position_limit && e.rotation_rad.rms <= rotation_limit) return n;
    } catch (const std::exception&) {
      // Too few samples for the estimate: not acceptable at this n.
    }
  }
  return 0;
}

// The true joint moved to the synthesis' reference frame (the truth is given at frame 0): the
// centre and g1 move with the parent segment, later axes with the child.
hs::SkeletonJoint TruthAtReference(const hs::Performer& p, const hs::SkeletonJoint& truth,
                                   int reference) {
  hs::SkeletonJoint out = truth;
  if (reference == 0) return out;
  const hs::SegmentTrack* parent = p.true_segments.find(truth.parent);
  const hs::SegmentTrack* child = p.true_segments.find(truth.child);
  const hs::DualQuaterniond move_parent = parent->pose[reference] * parent->pose[0].conjugate();
  const hs::DualQuaterniond move_child = child->pose[reference] * child->pose[0].conjugate();
  out.center = move_parent.transformPoint(truth.center);
  for (std::size_t k = 0; k < out.axes.size(); ++k) {
    out.axes[k] = (k == 0 ? move_parent : move_child).rotation() * truth.axes[k];
  }
  return out;
}

CaseResult Analyse(const std::string& name, bool real, const hs::SegmentFrames& frames,
                   const hs::Performer* performer) {
  const auto start = std::chrono::steady_clock::now();
  CaseResult out;
  out.name = name;
  out.real = real;
  // The paper's topology exactly (its lumbar rigid), as the study compares with its figures, and
  // its method: every joint from its two segments' frames, without the refinement on the markers
  // that follows it by default.
  hs::SynthesisOptions options;
  options.topology = hs::PaperTopology();
  options.refine = false;
  const hs::SynthesisResult result = hs::SynthesizeSkeleton(frames, options);
  for (std::size_t i = 0; i < result.skeleton.joints.size(); ++i) {
    const hs::SkeletonJoint& j = result.skeleton.joints[i];
    const hs::JointSolution& s = result.solutions[i];
    if (j.type == JointType::kRigid) continue;
    const hs::JointMotion motion = hs::RelativeJointMotion(frames, j.parent, j.child);
    JointRow row;
    row.case_name = name;
    row.real = real;
    row.joint = j.name;
    row.chain = ChainOf(j.name);
    row.type = j.type;
    row.frames = j.frames_used;
    double sum = 0;
    for (std::size_t k = 0; k < motion.relative.size(); ++k) {
      const int dof = s.joint.Dof();
      sum += hs::PaperError(s.joint.Displacement(&s.angles[k * dof]), motion.relative[k]);
    }
    row.eps_mean = motion.relative.empty() ? 0 : sum / motion.relative.size();
    row.eps_rms = j.error->dq.rms;
    row.position_mm = 1e3 * j.error->position_m.rms;
    row.rotation_deg = kDeg * j.error->rotation_rad.rms;
    row.ms = 1e3 * s.report.seconds;
    row.iterations = s.report.iterations;
    if (performer) {
      if (const hs::SkeletonJoint* t0 = performer->truth.find(j.name)) {
        const hs::SkeletonJoint t = TruthAtReference(*performer, *t0, frames.reference_frame);
        if (j.type == JointType::kRevolute) {
          // Where along the hinge the centre lies is undetermined: distance to the axis line.
          row.centre_error_mm = 1e3 * hs::LineDistance(t.center, j.center, j.axes[0]);
        } else {
          row.centre_error_mm = 1e3 * (t.center - j.center).norm();
        }
        // An S joint's triad is a free choice (any triad spans every rotation): no axis error.
        if (j.type != JointType::kSpherical) {
          double worst = 0;
          for (std::size_t k = 0; k < j.axes.size() && k < t.axes.size(); ++k) {
            worst = std::max(worst, kDeg * hs::AxisAngle(j.axes[k], t.axes[k]));
          }
          row.axis_error_deg = worst;
        }
      }
    }
    row.frames_needed = FramesNeeded(j.name, j.type, motion, s.joint);
    out.joints.push_back(row);
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

CaseResult GeneratedCase(const std::string& name, const hs::PerformerOptions& options) {
  const hs::Performer p = hs::GeneratePerformer(options);
  const hs::SegmentFrames frames = hs::FitSegmentFrames(p.markers, p.marker_set);
  CaseResult r = Analyse(name, false, frames, &p);
  char note[256];
  std::snprintf(note, sizeof note,
                "generated %s, %d frames @ %g Hz, noise %g mm, STA %g mm/rad, gaps %g, seed %llu",
                std::string(hs::PerformerMotionName(options.motion)).c_str(), options.frames,
                options.rate_hz, options.noise_mm, options.sta_mm_per_rad, options.gaps,
                static_cast<unsigned long long>(options.seed));
  r.note = note;
  return r;
}

// Keeps every k-th frame so at most `max_frames` remain.
int SubsampleCapture(hs::MarkerCapture& capture, int max_frames) {
  const int n = capture.FrameCount();
  const int k = (n + max_frames - 1) / max_frames;
  if (k <= 1) return 1;
  const std::size_t points = capture.labels.size();
  std::vector<Eigen::Vector3d> kept;
  for (int f = 0; f < n; f += k) {
    kept.insert(kept.end(), capture.positions.begin() + f * points,
                capture.positions.begin() + (f + 1) * points);
  }
  capture.positions = std::move(kept);
  capture.rate_hz /= k;
  return k;
}

CaseResult RealCase(const std::string& name, const fs::path& path, int max_frames) {
  CaseResult r;
  r.name = name;
  r.real = true;
  try {
    hs::Capture capture;
    std::ostringstream note;
    if (hs::HoldsMarkers(hs::CaptureFormatOf(path.string()))) {
      // A long capture is thinned before the fit, so the fit costs only the frames kept.
      hs::MarkerCapture markers = hs::ReadMarkerCapture(path.string());
      const int n = markers.FrameCount();
      const double rate = markers.rate_hz;
      const int k = SubsampleCapture(markers, max_frames);
      capture = hs::CaptureFromMarkers(std::move(markers));
      note << capture.markers->format << ", " << n << " frames @ " << rate << " Hz, marker set "
           << capture.marker_set->name;
      if (k > 1) {
        note << ", every " << k << "th frame kept (" << capture.markers->FrameCount() << ")";
      }
    } else {
      capture = hs::ReadCapture(path.string());
      note << hs::CaptureFormatName(*capture.format) << ", " << capture.frames.frame_count
           << " frames @ " << capture.frames.rate_hz << " Hz";
      if (capture.format == hs::CaptureFormat::kBvh) note << ", CMU joint map";
      if (capture.frames.frame_count > max_frames) {
        note << " (not subsampled: " << hs::CaptureFormatName(*capture.format)
             << " frames are cheap)";
      }
    }
    const hs::SegmentFrames& frames = capture.frames;
    note << ", " << frames.segments.size() << " segments tracked";
    CaseResult analysed = Analyse(name, true, frames, nullptr);
    analysed.note = note.str();
    return analysed;
  } catch (const std::exception& e) {
    r.error = e.what();
    return r;
  }
}

// ---- Tables ---------------------------------------------------------------------------------

struct Mean {
  double sum = 0;
  int n = 0;
  void Add(double v) {
    if (std::isfinite(v)) sum += v, ++n;
  }
  double value() const { return n ? sum / n : NAN; }
};

struct Aggregate {
  Mean eps, eps_rms, mm, deg, ms, iters, centre_mm, axis_deg, frames, needed;
  int joints = 0;
  void Add(const JointRow& r) {
    ++joints;
    eps.Add(r.eps_mean);
    eps_rms.Add(r.eps_rms);
    mm.Add(r.position_mm);
    deg.Add(r.rotation_deg);
    ms.Add(r.ms);
    iters.Add(r.iterations);
    centre_mm.Add(r.centre_error_mm);
    axis_deg.Add(r.axis_error_deg);
    frames.Add(r.frames);
  }
};

std::string Num(double v, int precision = 3) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", precision, v);
  return b;
}

// A Markdown table, printed on the console and kept for --out.
class Report {
 public:
  void Heading(const std::string& text) { Emit("\n## " + text + "\n\n"); }
  void Text(const std::string& text) { Emit(text + "\n"); }
  void Table(const std::vector<std::string>& header,
             const std::vector<std::vector<std::string>>& rows) {
    std::vector<std::size_t> width(header.size());
    for (std::size_t c = 0; c < header.size(); ++c) width[c] = header[c].size();
    for (const auto& row : rows) {
      for (std::size_t c = 0; c < row.size() && c < width.size(); ++c) {
        width[c] = std::max(width[c], row[c].size());
      }
    }
    auto line = [&](const std::vector<std::string>& cells) {
      std::string s = "|";
      for (std::size_t c = 0; c < width.size(); ++c) {
        const std::string cell = c < cells.size() ? cells[c] : "";
        s += " " + cell + std::string(width[c] - cell.size(), ' ') + " |";
      }
      return s + "\n";
    };
    Emit(line(header));
    std::string rule = "|";
    for (std::size_t w : width) rule += std::string(w + 2, '-') + "|";
    Emit(rule + "\n");
    for (const auto& row : rows) Emit(line(row));
  }
  const std::string& text() const { return text_; }

 private:
  void Emit(const std::string& s) {
    std::fputs(s.c_str(), stdout);
    std::fflush(stdout);
    text_ += s;
  }
  std::string text_;
};

std::string TypeName(JointType t) { return std::string(hs::JointTypeName(t)); }

void Fig6(Report& report, const std::vector<CaseResult>& cases, const std::string& title,
          int which /* 0 all, 1 generated, 2 real */) {
  std::map<std::string, Aggregate> by_chain;
  for (const CaseResult& c : cases) {
    if ((which == 1 && c.real) || (which == 2 && !c.real)) continue;
    for (const JointRow& r : c.joints) by_chain[r.chain].Add(r);
  }
  std::vector<std::vector<std::string>> rows;
  for (const char* chain : kChains) {
    const Aggregate& a = by_chain[chain];
    rows.push_back({chain, std::to_string(a.joints), Num(a.eps.value(), 5), Num(a.mm.value(), 2),
                    Num(a.deg.value(), 2), Num(a.ms.value(), 2), Num(a.frames.value(), 0),
                    Num(1e3 * a.ms.value() / a.frames.value(), 2)});
  }
  report.Heading(title);
  report.Table({"chain", "joints", "mean eps (paper)", "pos rms mm", "rot rms deg", "ms/joint",
                "mean frames", "us/joint/frame"},
               rows);
}

void Fig7(Report& report, const std::vector<CaseResult>& cases) {
  std::vector<std::vector<std::string>> rows;
  for (const CaseResult& c : cases) {
    if (!c.error.empty()) continue;
    for (JointType t : {JointType::kSpherical, JointType::kUniversal, JointType::kRevolute}) {
      Aggregate a;
      for (const JointRow& r : c.joints) {
        if (r.type == t) a.Add(r);
      }
      if (a.joints == 0) continue;
      rows.push_back({c.name, TypeName(t), std::to_string(a.joints), Num(a.eps.value(), 5),
                      Num(a.mm.value(), 2), Num(a.deg.value(), 2), Num(a.ms.value(), 2),
                      Num(a.iters.value(), 1), Num(a.centre_mm.value(), 2),
                      Num(a.axis_deg.value(), 2)});
    }
  }
  report.Heading("Fig. 7: per case study and joint type (means over the joints of that type)");
  report.Table({"case", "type", "joints", "mean eps", "pos mm", "rot deg", "ms/joint", "LM iters",
                "truth centre mm", "truth axis deg"},
               rows);
}

// Claim (ii): S error at least twice R and T, per case and overall, for each error measure.
void ClaimS(Report& report, const std::vector<CaseResult>& cases) {
  report.Heading("Claim (ii): S-joint error at least twice the R- and T-joint error");
  report.Text(
      "Ratios of means over the joints of each type; 'yes' when S/R >= 2 and S/T >= 2. "
      "The fit errors (eps, mm, deg) are against the captured motion; the truth columns "
      "(generated cases only) compare the synthesized centres with the true ones.\n");
  std::vector<std::vector<std::string>> rows;
  auto row_for = [&](const std::string& name, const std::vector<const JointRow*>& joints) {
    std::map<JointType, Aggregate> a;
    for (const JointRow* r : joints) a[r->type].Add(*r);
    auto ratio = [&](Mean Aggregate::*m, JointType other) {
      return (a[JointType::kSpherical].*m).value() / (a[other].*m).value();
    };
    auto verdict = [&](Mean Aggregate::*m) {
      const double r = ratio(m, JointType::kRevolute), t = ratio(m, JointType::kUniversal);
      if (!std::isfinite(r) || !std::isfinite(t)) return std::string("-");
      return Num(r, 2) + " / " + Num(t, 2) + (r >= 2 && t >= 2 ? " yes" : " no");
    };
    rows.push_back({name, verdict(&Aggregate::eps), verdict(&Aggregate::mm),
                    verdict(&Aggregate::deg), verdict(&Aggregate::centre_mm)});
  };
  std::vector<const JointRow*> all, generated, real;
  for (const CaseResult& c : cases) {
    std::vector<const JointRow*> joints;
    for (const JointRow& r : c.joints) {
      joints.push_back(&r);
      all.push_back(&r);
      (c.real ? real : generated).push_back(&r);
    }
    if (!joints.empty()) row_for(c.name, joints);
  }
  row_for("ALL generated", generated);
  row_for("ALL real", real);
  row_for("ALL", all);
  report.Table({"case", "eps S/R / S/T", "pos mm S/R / S/T", "rot deg S/R / S/T",
                "truth centre mm S/R / S/T"},
               rows);
}

// Claim (i): frames for a first acceptable approximation.
void ClaimFrames(Report& report, const std::vector<CaseResult>& cases) {
  report.Heading("Claim (i): frames needed for a first acceptable approximation");
  std::string counts;
  for (int n : kFrameCounts) counts += (counts.empty() ? "" : ", ") + std::to_string(n);
  report.Text(
      "Definition: a joint's structure synthesized (closed-form start + Levenberg-Marquardt) from "
      "n evenly spaced frames of the clip (first to last) is acceptable when, with each frame's "
      "angles from the closed form, its RMS position and rotation errors on ALL frames are "
      "within " +
      Num(kAcceptFactor, 1) +
      "x those of the all-frames structure (same closed-form angles), or "
      "within " +
      Num(1e3 * kSlackPositionM, 1) + " mm / " + Num(kSlackRotationRad * kDeg, 2) +
      " deg of them (noise-free data have near-zero all-frames errors). n tried: " + counts +
      ". 'skeleton' = the smallest n that serves every joint of the case (the largest per-joint "
      "n); '>40' = not reached.\n");
  std::vector<std::vector<std::string>> rows;
  auto describe = [](const std::vector<int>& needed) {
    std::vector<int> sorted = needed;
    std::sort(sorted.begin(), sorted.end(),
              [](int a, int b) { return (a == 0 ? 1000 : a) < (b == 0 ? 1000 : b); });
    auto text = [](int n) { return n == 0 ? std::string(">40") : std::to_string(n); };
    if (sorted.empty()) return std::vector<std::string>{"-", "-", "-"};
    return std::vector<std::string>{text(sorted.front()), text(sorted[sorted.size() / 2]),
                                    text(sorted.back())};
  };
  std::map<JointType, std::vector<int>> real_by_type, generated_by_type;
  std::vector<int> real_all, generated_all;
  for (const CaseResult& c : cases) {
    if (c.joints.empty()) continue;
    std::map<JointType, std::vector<int>> by_type;
    std::vector<int> needed;
    for (const JointRow& r : c.joints) {
      by_type[r.type].push_back(r.frames_needed);
      needed.push_back(r.frames_needed);
      (c.real ? real_by_type : generated_by_type)[r.type].push_back(r.frames_needed);
      (c.real ? real_all : generated_all).push_back(r.frames_needed);
    }
    const auto d = describe(needed);
    auto worst = [&](JointType t) { return describe(by_type[t])[2]; };
    rows.push_back({c.name, c.real ? "real" : "synthetic", d[0], d[1], d[2],
                    worst(JointType::kSpherical), worst(JointType::kUniversal),
                    worst(JointType::kRevolute)});
  }
  for (int real = 0; real < 2; ++real) {
    auto& by_type = real ? real_by_type : generated_by_type;
    const auto d = describe(real ? real_all : generated_all);
    rows.push_back({real ? "ALL real" : "ALL synthetic", real ? "real" : "synthetic", d[0], d[1],
                    d[2], describe(by_type[JointType::kSpherical])[2],
                    describe(by_type[JointType::kUniversal])[2],
                    describe(by_type[JointType::kRevolute])[2]});
  }
  report.Table({"case", "data", "min joint n", "median joint n", "skeleton n", "S worst", "T worst",
                "R worst"},
               rows);
  report.Text(
      "\nThe paper: real data at most 4 frames, synthetic 12 or 15 (its own acceptance threshold, "
      "not stated).");
}

std::string Csv(const std::vector<CaseResult>& cases) {
  std::ostringstream out;
  out << "case,data,joint,chain,type,frames,eps_mean,eps_rms,pos_rms_mm,rot_rms_deg,ms,lm_iters,"
         "truth_centre_mm,truth_axis_deg,frames_needed\n";
  auto cell = [](double v) { return std::isfinite(v) ? Num(v, 6) : std::string(); };
  for (const CaseResult& c : cases) {
    for (const JointRow& r : c.joints) {
      out << r.case_name << ',' << (r.real ? "real" : "synthetic") << ',' << r.joint << ','
          << r.chain << ',' << TypeName(r.type) << ',' << r.frames << ',' << cell(r.eps_mean) << ','
          << cell(r.eps_rms) << ',' << cell(r.position_mm) << ',' << cell(r.rotation_deg) << ','
          << cell(r.ms) << ',' << r.iterations << ',' << cell(r.centre_error_mm) << ','
          << cell(r.axis_error_deg) << ',' << r.frames_needed << '\n';
    }
  }
  return out.str();
}

// The command line: where the real captures are, where the tables go, how long a capture may be.
struct StudyOptions {
  fs::path shared = HUMSYNTH_DEFAULT_SHARED_DIR;
  std::string out_path;
  int max_frames = 2000;
};

// False, after the usage line, for an argument the study does not know.
bool ParseArguments(int argc, char** argv, StudyOptions& options) {
  if (const char* env = std::getenv("HUMSYNTH_SHARED_DIR"); env && *env) options.shared = env;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--shared" || arg == "--out" || arg == "--max-frames") && i + 1 < argc) {
      const std::string value = argv[++i];
      if (arg == "--shared") options.shared = value;
      if (arg == "--out") options.out_path = value;
      if (arg == "--max-frames") options.max_frames = std::max(10, std::atoi(value.c_str()));
    } else {
      std::fprintf(stderr, "usage: paper_study [--shared DIR] [--out FILE.md] [--max-frames N]\n");
      return false;
    }
  }
  return true;
}

// Every case study, each said on stdout as it finishes; a note in the report when the real
// captures are absent.
std::vector<CaseResult> RunCases(const StudyOptions& options, Report& report) {
  std::vector<CaseResult> cases;
  auto run = [&](CaseResult r) {
    if (r.error.empty()) {
      std::printf("  %-22s %5.1f s  %s\n", r.name.c_str(), r.seconds, r.note.c_str());
    } else {
      std::printf("  %-22s FAILED: %s\n", r.name.c_str(), r.error.c_str());
    }
    std::fflush(stdout);
    cases.push_back(std::move(r));
  };
  std::printf("\nCase studies:\n");

  // (a), (b): the MATH-STR stand-ins. 40 frames spread over 10 s of range-of-motion so that the
  // few frames show every joint moving, as the paper's Mathematica sets did.
  hs::PerformerOptions math;
  math.motion = hs::PerformerMotion::kRom;
  math.frames = 40;
  math.rate_hz = 4;
  math.seed = 11;
  run(GeneratedCase("MATH-STR", math));
  math.noise_mm = 2.0;
  run(GeneratedCase("MATH-NOISY-STR", math));
  // (c): generated performers as real captures' stand-ins.
  for (hs::PerformerMotion motion :
       {hs::PerformerMotion::kWalk, hs::PerformerMotion::kArms, hs::PerformerMotion::kLegs,
        hs::PerformerMotion::kWander, hs::PerformerMotion::kDance}) {
    hs::PerformerOptions o;
    o.motion = motion;
    o.frames = 600;
    o.noise_mm = 1.0;
    o.sta_mm_per_rad = 3.0;
    o.gaps = 0.02;
    o.seed = 21;
    std::string name = "GEN-";
    for (char ch : hs::PerformerMotionName(motion)) name += static_cast<char>(std::toupper(ch));
    run(GeneratedCase(name, o));
  }
  // (d): the real captures.
  const std::vector<std::pair<std::string, std::string>> real = {
      {"pig_walk", "pig_walk_pycgm/Movement_trial.c3d"},
      {"qualisys_gait", "qualisys_gait/Qualisys.c3d"},
      {"func_right_hip", "func_hip_knee_qtm/right_hip.c3d"},
      {"cmu_01_01_jumps", "cmu_01_01_jumps/01_01.c3d"},
      {"cmu_85_02_jumptwist", "cmu_85_02_jumptwist/85_02.c3d"},
      {"hdm05_walk_floor", "hdm05_mm_walk_floor/HDM_mm_01-02_03_120.c3d"},
      {"ballet_trc", "ballet_trc_motek/ballet_reduced.trc"},
      {"opensim_walk_trc", "opensim_gait2354_trc/subject01_walk1.trc"},
      {"shoulder_arm_vicon", "shoulder_arm_vicon/Vicon.c3d"},
      {"cmu_bvh_131_01", "cmu_bvh_131/131_01.bvh"},
  };
  const fs::path mocap = options.shared / "mocap";
  if (!fs::is_directory(mocap)) {
    report.Text("\nNOTE: " + mocap.string() +
                " is absent (pass --shared DIR or set HUMSYNTH_SHARED_DIR): the real captures "
                "are skipped; only the generated cases follow.");
  } else {
    for (const auto& [name, file] : real) run(RealCase(name, mocap / file, options.max_frames));
  }
  return cases;
}

void CaseTable(Report& report, const std::vector<CaseResult>& cases, int max_frames) {
  report.Heading("Case studies");
  report.Text("Real captures with more than " + std::to_string(max_frames) +
              " frames are subsampled to at most that many (every k-th frame) to keep the study "
              "to a few minutes; each uses the automatically chosen marker set.\n");
  std::vector<std::vector<std::string>> rows;
  for (const CaseResult& c : cases) {
    rows.push_back({c.name, c.real ? "real" : "synthetic", std::to_string(c.joints.size()),
                    c.error.empty() ? c.note : "FAILED: " + c.error});
  }
  report.Table({"case", "data", "joints", "source"}, rows);
}

// The paper's times beside ours: milliseconds per joint and capture frames per second.
void Speed(Report& report, const std::vector<CaseResult>& cases) {
  Aggregate all;
  for (const CaseResult& c : cases) {
    for (const JointRow& r : c.joints) all.Add(r);
  }
  report.Text("\nPaper: 1.263-6.353 ms per joint on average (except MC-ARMS); here " +
              Num(all.ms.value(), 2) + " ms per joint on average over " +
              std::to_string(all.joints) + " joints, " + Num(all.frames.value(), 0) +
              " frames each on average.");
  // The paper's 42.44 fps: frames synthesized per second with all 13 joints solved per frame.
  double frames = 0, seconds = 0;
  for (const CaseResult& c : cases) {
    double case_seconds = 0;
    int case_frames = 0;
    for (const JointRow& r : c.joints) {
      case_seconds += 1e-3 * r.ms;
      case_frames = std::max(case_frames, r.frames);
    }
    frames += case_frames;
    seconds += case_seconds;
  }
  report.Text("Paper: 42.44 fps on average; here " + Num(frames / seconds, 0) +
              " capture frames/s (all solved joints' SolveJoint time, summed over cases).");
}

void EveryJoint(Report& report, const std::vector<CaseResult>& cases) {
  std::vector<std::vector<std::string>> rows;
  for (const CaseResult& c : cases) {
    for (const JointRow& r : c.joints) {
      rows.push_back({r.case_name, r.joint, TypeName(r.type), std::to_string(r.frames),
                      Num(r.eps_mean, 5), Num(r.position_mm, 2), Num(r.rotation_deg, 2),
                      Num(r.ms, 2), Num(r.centre_error_mm, 2), Num(r.axis_error_deg, 2),
                      r.frames_needed ? std::to_string(r.frames_needed) : ">40"});
    }
  }
  report.Heading("Every joint");
  report.Table({"case", "joint", "type", "frames", "mean eps", "pos mm", "rot deg", "ms",
                "truth centre mm", "truth axis deg", "frames needed"},
               rows);
}

// --out: the Markdown and, beside it, the CSV. False when the Markdown could not be written.
bool WriteTables(const std::string& out_path, const Report& report,
                 const std::vector<CaseResult>& cases) {
  std::ofstream md(out_path);
  md << report.text();
  fs::path csv = out_path;
  csv.replace_extension(".csv");
  std::ofstream(csv) << Csv(cases);
  if (!md) {
    std::fprintf(stderr, "paper_study: could not write %s\n", out_path.c_str());
    return false;
  }
  std::printf("wrote %s and %s\n", out_path.c_str(), csv.string().c_str());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  StudyOptions options;
  if (!ParseArguments(argc, argv, options)) return 2;
  const auto start = std::chrono::steady_clock::now();
  Report report;
  report.Text("# humsynth: the paper's study (Sect. V, Fig. 6 and 7) reproduced\n");
  report.Text(
      "Whole skeleton per case: SynthesizeSkeleton in the paper's topology (--topology paper: the "
      "lumbar rigid) and without refinement on the markers, otherwise default options "
      "(hierarchical, Ceres LM per joint, local origin, paper's metric). 'mean eps' = the "
      "paper's 8-component error "
      "averaged over frames; pos/rot = RMS over frames at the child segment's origin; ms/joint = "
      "SolveJoint's time (structure and all frames' angles), one core.");
  const std::vector<CaseResult> cases = RunCases(options, report);

  CaseTable(report, cases, options.max_frames);
  Fig6(report, cases, "Fig. 6: per chain, averaged over all case studies", 0);
  Fig6(report, cases, "Fig. 6 (synthetic cases only)", 1);
  Fig6(report, cases, "Fig. 6 (real captures only)", 2);
  Speed(report, cases);
  Fig7(report, cases);
  ClaimS(report, cases);
  ClaimFrames(report, cases);
  EveryJoint(report, cases);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.Text("\nStudy time: " + Num(seconds, 1) + " s.");

  if (!options.out_path.empty() && !WriteTables(options.out_path, report, cases)) return 1;
  return 0;
}
