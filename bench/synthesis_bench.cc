// Whole-skeleton synthesis throughput: capture frames per
// second for the 13 joints of the paper's topology, all frames, structure and angles, segment
// fitting included, on generated performers with 1 mm noise, at 250 to 16,000 frames; beside the
// closed-form estimate alone (segment fitting + EstimateJoint for every joint) on the same clip.
// Also the per-joint solve time by joint type (R, T, S) beside the paper's 1.263–6.353 ms, and
// solver-option experiments (variants of joint_synthesis.cc's problem, rebuilt here) with the
// errors they reach, so speed is never bought with accuracy unseen.
//
// Targets: >= 25,000 capture frames/s on one core for the whole skeleton (a
// 1,500-frame clip in about 60 ms) and no more than 2x the closed-form time.

#include <benchmark/benchmark.h>
#include <ceres/ceres.h>
#include <ceres/line_manifold.h>
#include <ceres/rotation.h>
#include <humsynth/synth/model/body_model.h>
#include <humsynth/synth/model/topology.h>
#include "heap.h"
#include <humsynth/synth/synthesis/joint_estimate.h>
#include <humsynth/synth/synthesis/joint_synthesis.h>
#include <humsynth/synth/synthetic/performer.h>
#include <humsynth/synth/framing/segment_fit.h>
#include <humsynth/synth/synthesis/skeleton_synthesis.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ratio_reporter.h"

namespace {

namespace hs = humsynth::synth;
using hs::DualQuaterniond;
using hs::JointType;

constexpr int kPerTypeFrames[] = {131, 1500};  // the paper's MC-WANDER effective length; a clip
constexpr int kVariantFrames = 1500;
constexpr int kSubsample = 150;  // structure samples for the subsampled variants

// The paper's topology, as its timings are: the performer's trunk is rigid, and the default's S
// lumbar would only add a joint whose motion is noise.
const std::vector<hs::JointDef>& PaperJoints() {
  static const std::vector<hs::JointDef> joints = [] {
    std::vector<hs::JointDef> out = hs::DefaultJoints();
    const hs::Topology paper = hs::PaperTopology();
    for (hs::JointDef& def : out) def.type = paper.TypeOf(def);
    return out;
  }();
  return joints;
}

hs::SynthesisOptions PaperOptions() {
  hs::SynthesisOptions options;
  options.topology = hs::PaperTopology();
  // The per-joint synthesis on its own: refinement on the markers has its own benchmark
  // (refinement_bench.cc).
  options.refine = false;
  return options;
}

const hs::Performer& GetPerformer(int frames) {
  static std::map<int, hs::Performer> cache;
  auto it = cache.find(frames);
  if (it == cache.end()) {
    hs::PerformerOptions options;
    options.motion = hs::PerformerMotion::kDance;  // moves every joint
    options.frames = frames;
    options.noise_mm = 1.0;
    options.seed = 3;
    it = cache.emplace(frames, hs::GeneratePerformer(options)).first;
  }
  return it->second;
}

// Every joint's relative motion and closed-form estimate for one clip, computed once.
struct JointProblem {
  hs::JointDef def;
  hs::JointMotion motion;
  hs::JointEstimate estimate;
};

const std::vector<JointProblem>& GetJointProblems(int frames) {
  static std::map<int, std::vector<JointProblem>> cache;
  auto it = cache.find(frames);
  if (it == cache.end()) {
    const hs::Performer& p = GetPerformer(frames);
    const hs::SegmentFrames segments = hs::FitSegmentFrames(p.markers, p.marker_set);
    std::vector<JointProblem> problems;
    for (const hs::JointDef& def : PaperJoints()) {
      if (def.type == JointType::kRigid) continue;
      hs::JointMotion motion = hs::RelativeJointMotion(segments, def.parent, def.child);
      hs::JointEstimate estimate = hs::EstimateJoint(def.name, def.type, motion);
      problems.push_back({def, std::move(motion), std::move(estimate)});
    }
    it = cache.emplace(frames, std::move(problems)).first;
  }
  return it->second;
}

void SetFramesRate(benchmark::State& state, int frames) {
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * frames,
                                                  benchmark::Counter::kIsRate);
}

// ---- The whole skeleton and its closed-form baseline ---------------------------------------

void BM_WholeSkeleton(benchmark::State& state) {
  const int frames = static_cast<int>(state.range(0));
  const hs::Performer& p = GetPerformer(frames);
  int joints = 0;
  for (auto _ : state) {
    const hs::SegmentFrames segments = hs::FitSegmentFrames(p.markers, p.marker_set);
    const hs::SynthesisResult result = hs::SynthesizeSkeleton(segments, PaperOptions());
    joints = static_cast<int>(result.solutions.size());
    benchmark::DoNotOptimize(result.trajectory.angles.data());
  }
  SetFramesRate(state, frames);
  state.counters["joints"] = joints;
}
// The clip lengths the whole skeleton and the closed form are measured at, side by side.
void ClipLengths(benchmark::internal::Benchmark* b) {
  for (int frames : {250, 1000, 1500, 4000, 16000}) b->Arg(frames);
  b->Unit(benchmark::kMillisecond);
}
BENCHMARK(BM_WholeSkeleton)->Apply(ClipLengths);

void RunClosedForm(const hs::Performer& p);

void BM_ClosedForm(benchmark::State& state) {
  const int frames = static_cast<int>(state.range(0));
  const hs::Performer& p = GetPerformer(frames);
  for (auto _ : state) RunClosedForm(p);
  SetFramesRate(state, frames);
}
BENCHMARK(BM_ClosedForm)->Apply(ClipLengths);

double ThreadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The closed-form estimate alone (segment fitting, then EstimateJoint for every joint).
void RunClosedForm(const hs::Performer& p) {
  const hs::SegmentFrames segments = hs::FitSegmentFrames(p.markers, p.marker_set);
  for (const hs::JointDef& def : PaperJoints()) {
    if (!segments.find(def.parent) || !segments.find(def.child)) continue;
    const hs::JointMotion motion = hs::RelativeJointMotion(segments, def.parent, def.child);
    const hs::JointEstimate estimate = hs::EstimateJoint(def.name, def.type, motion);
    benchmark::DoNotOptimize(estimate.angles.data());
  }
}

// The two side by side in one benchmark run, made robust to a shared machine's drifting
// load: the whole skeleton and the closed form alternate within each iteration, each timed on
// the thread's CPU clock; the counters are the median ratio and the whole skeleton's median
// frames/s.
void BM_WholeVsClosedFormAlternated(benchmark::State& state) {
  const int frames = static_cast<int>(state.range(0));
  const hs::Performer& p = GetPerformer(frames);
  std::vector<double> ratios, rates;
  for (auto _ : state) {
    const double t0 = ThreadSeconds();
    RunClosedForm(p);
    const double t1 = ThreadSeconds();
    const hs::SegmentFrames segments = hs::FitSegmentFrames(p.markers, p.marker_set);
    const hs::SynthesisResult result = hs::SynthesizeSkeleton(segments, PaperOptions());
    benchmark::DoNotOptimize(result.trajectory.angles.data());
    const double t2 = ThreadSeconds();
    ratios.push_back((t2 - t1) / (t1 - t0));
    rates.push_back(frames / (t2 - t1));
  }
  std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
  std::nth_element(rates.begin(), rates.begin() + rates.size() / 2, rates.end());
  state.counters["whole/closed"] = ratios[ratios.size() / 2];
  state.counters["whole frames/s"] = rates[rates.size() / 2];
}
BENCHMARK(BM_WholeVsClosedFormAlternated)->Arg(1500)->Iterations(15)->Unit(benchmark::kMillisecond);

// The whole skeleton with the paper's problem shape (--solver blocks: per-frame angle blocks,
// autodiff, Schur elimination), beside the default projected solver: same cost, same optimum.
void BM_WholeSkeletonBlocks(benchmark::State& state) {
  const int frames = static_cast<int>(state.range(0));
  const hs::Performer& p = GetPerformer(frames);
  hs::SynthesisOptions options = PaperOptions();
  options.joint.solver = hs::JointSolver::kBlocks;
  for (auto _ : state) {
    const hs::SegmentFrames segments = hs::FitSegmentFrames(p.markers, p.marker_set);
    const hs::SynthesisResult result = hs::SynthesizeSkeleton(segments, options);
    benchmark::DoNotOptimize(result.trajectory.angles.data());
  }
  SetFramesRate(state, frames);
}
BENCHMARK(BM_WholeSkeletonBlocks)->Arg(1000)->Unit(benchmark::kMillisecond);

// The proposal the experiments below point to, end to end: segment fitting, then per joint the
// closed-form estimate and LM on at most kSubsample evenly spaced frames (the structure), then
// every frame's angles by the closed form with the structure held (per-frame inverse kinematics).
hs::JointMotion Subsample(const hs::JointMotion& motion, int count);

void BM_WholeSkeletonSubsampled(benchmark::State& state) {
  const int frames = static_cast<int>(state.range(0));
  const hs::Performer& p = GetPerformer(frames);
  for (auto _ : state) {
    const hs::SegmentFrames segments = hs::FitSegmentFrames(p.markers, p.marker_set);
    for (const hs::JointDef& def : PaperJoints()) {
      if (def.type == JointType::kRigid) continue;
      const hs::JointMotion motion = hs::RelativeJointMotion(segments, def.parent, def.child);
      const hs::JointMotion few = Subsample(motion, kSubsample);
      const hs::JointSolution s =
          hs::SolveJoint(def.name, def.type, few, hs::EstimateJoint(def.name, def.type, few));
      const int dof = s.joint.Dof();
      std::vector<double> angles(motion.relative.size() * dof);
      for (std::size_t i = 0; i < motion.relative.size(); ++i) {
        hs::EstimateAngles(s.joint, motion.relative[i].real(), &angles[i * dof]);
      }
      benchmark::DoNotOptimize(angles.data());
    }
  }
  SetFramesRate(state, frames);
}
BENCHMARK(BM_WholeSkeletonSubsampled)
    ->Arg(250)
    ->Arg(1000)
    ->Arg(4000)
    ->Arg(16000)
    ->Unit(benchmark::kMillisecond);

// The product's own fast mode, end to end through SynthesizeSkeleton: the structure fitted on
// the 150 most informative frames per joint, every frame's angles by inverse kinematics.
void BM_WholeSkeletonInformative(benchmark::State& state) {
  const int frames = static_cast<int>(state.range(0));
  const hs::Performer& p = GetPerformer(frames);
  hs::SynthesisOptions options = PaperOptions();
  options.frame_selection = hs::FrameSelection::kInformative;
  options.max_frames = kSubsample;
  for (auto _ : state) {
    const hs::SegmentFrames segments = hs::FitSegmentFrames(p.markers, p.marker_set);
    const hs::SynthesisResult result = hs::SynthesizeSkeleton(segments, options);
    benchmark::DoNotOptimize(result.trajectory.angles.data());
  }
  SetFramesRate(state, frames);
}
BENCHMARK(BM_WholeSkeletonInformative)
    ->Arg(250)
    ->Arg(1000)
    ->Arg(4000)
    ->Arg(16000)
    ->Unit(benchmark::kMillisecond);

// Where the whole-skeleton time goes, stage by stage, at one size.
void BM_StageSegmentFit(benchmark::State& state) {
  const int frames = static_cast<int>(state.range(0));
  const hs::Performer& p = GetPerformer(frames);
  for (auto _ : state) {
    const hs::SegmentFrames segments = hs::FitSegmentFrames(p.markers, p.marker_set);
    benchmark::DoNotOptimize(segments.segments.data());
  }
  SetFramesRate(state, frames);
}
BENCHMARK(BM_StageSegmentFit)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_StageSolveAll(benchmark::State& state) {
  const int frames = static_cast<int>(state.range(0));
  const std::vector<JointProblem>& problems = GetJointProblems(frames);
  for (auto _ : state) {
    for (const JointProblem& j : problems) {
      const hs::JointSolution s = hs::SolveJoint(j.def.name, j.def.type, j.motion, j.estimate);
      benchmark::DoNotOptimize(s.angles.data());
    }
  }
  SetFramesRate(state, frames);
}
BENCHMARK(BM_StageSolveAll)->Arg(1000)->Unit(benchmark::kMillisecond);

// ---- Per-joint solve time by type ------------------------------------------------------------

// Solves every joint of one type (range 0: 0 = R, 1 = T, 2 = S) from the clip of range 1 frames;
// time per joint in the "s/joint" counter.
void BM_SolveJointByType(benchmark::State& state) {
  const JointType type = std::array{JointType::kRevolute, JointType::kUniversal,
                                    JointType::kSpherical}[state.range(0)];
  const int frames = static_cast<int>(state.range(1));
  std::vector<const JointProblem*> chosen;
  for (const JointProblem& j : GetJointProblems(frames)) {
    if (j.def.type == type) chosen.push_back(&j);
  }
  int iterations = 0;
  for (auto _ : state) {
    for (const JointProblem* j : chosen) {
      const hs::JointSolution s = hs::SolveJoint(j->def.name, type, j->motion, j->estimate);
      iterations += s.report.iterations;
      benchmark::DoNotOptimize(s.angles.data());
    }
  }
  state.SetLabel(std::string(hs::JointTypeName(type)) + ", " + std::to_string(chosen.size()) +
                 " joints");
  state.counters["s/joint"] = benchmark::Counter(
      static_cast<double>(chosen.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["LM iters"] =
      static_cast<double>(iterations) / std::max<double>(1.0, state.iterations() * chosen.size());
}
BENCHMARK(BM_SolveJointByType)
    ->ArgsProduct({{0, 1, 2}, {kPerTypeFrames[0], kPerTypeFrames[1]}})
    ->Unit(benchmark::kMillisecond);

// ---- Solver experiments ----------------------------------------------------------------------
// joint_synthesis.cc's problem rebuilt with other Ceres options (that file is not changed here).

template <typename T>
void WriteResidual(const hs::DualQuaternion<T>& model, const Eigen::Matrix<double, 8, 1>& data,
                   T* r) {
  const Eigen::Matrix<T, 8, 1> m = model.vector8();
  for (int k = 0; k < 8; ++k) r[k] = m[k] - T(data[k]);
}

struct SphericalResidual {
  Eigen::Matrix<double, 8, 1> data;
  std::array<Eigen::Vector3d, 3> axes;
  template <typename T>
  bool operator()(const T* c, const T* theta, T* r) const {
    const hs::Vector3<T> centre(c[0], c[1], c[2]);
    WriteResidual(
        hs::SphericalDisplacement(centre, axes[0].cast<T>().eval(), axes[1].cast<T>().eval(),
                                  axes[2].cast<T>().eval(), theta[0], theta[1], theta[2]),
        data, r);
    return true;
  }
};

struct UniversalResidual {
  Eigen::Matrix<double, 8, 1> data;
  std::array<Eigen::Vector3d, 2> axes;
  template <typename T>
  bool operator()(const T* c, const T* q, const T* theta, T* r) const {
    const hs::Vector3<T> centre(c[0], c[1], c[2]);
    hs::Vector3<T> g1, g2;
    const hs::Vector3<T> a1 = axes[0].cast<T>(), a2 = axes[1].cast<T>();
    ceres::UnitQuaternionRotatePoint(q, a1.data(), g1.data());
    ceres::UnitQuaternionRotatePoint(q, a2.data(), g2.data());
    WriteResidual(hs::UniversalDisplacement(centre, g1, g2, theta[0], theta[1]), data, r);
    return true;
  }
};

struct RevoluteResidual {
  Eigen::Matrix<double, 8, 1> data;
  template <typename T>
  bool operator()(const T* line, const T* theta, T* r) const {
    const hs::Vector3<T> point(line[0], line[1], line[2]);
    const hs::Vector3<T> direction(line[3], line[4], line[5]);
    WriteResidual(hs::RevoluteDisplacement(point, direction, theta[0]), data, r);
    return true;
  }
};

struct Variant {
  const char* name;
  ceres::LinearSolverType linear_solver = ceres::DENSE_SCHUR;
  ceres::PreconditionerType preconditioner = ceres::JACOBI;
  int max_iterations = 100;
  double tolerance = 1e-12;        // function and parameter tolerance (gradient: 1e-2 of it)
  bool explicit_ordering = false;  // hand Ceres the Schur ordering instead of letting it search
  bool fast_problem = false;       // no safety checks, no per-block cost-function ownership
  int subsample = 0;               // > 0: structure from this many samples, angles closed-form
  bool via_library = false;        // SolveJoint itself (with `subsample`, on the subsample)
  hs::JointSolver solver = hs::JointSolver::kProjected;  // with via_library: the options' solver
};

const std::vector<Variant>& Variants() {
  static const std::vector<Variant> variants = [] {
    std::vector<Variant> v;
    Variant library{"SolveJoint (library, projected)"};
    library.via_library = true;
    v.push_back(library);
    Variant library_blocks{"SolveJoint --solver blocks (per-frame blocks, DENSE_SCHUR)"};
    library_blocks.via_library = true;
    library_blocks.solver = hs::JointSolver::kBlocks;
    v.push_back(library_blocks);
    v.push_back(Variant{"replica DENSE_SCHUR"});
    Variant iterative{"ITERATIVE_SCHUR + SCHUR_JACOBI"};
    iterative.linear_solver = ceres::ITERATIVE_SCHUR;
    iterative.preconditioner = ceres::SCHUR_JACOBI;
    v.push_back(iterative);
    Variant sparse{"SPARSE_SCHUR"};
    sparse.linear_solver = ceres::SPARSE_SCHUR;
    v.push_back(sparse);
    Variant loose{"DENSE_SCHUR, <=10 iterations, tol 1e-8"};
    loose.max_iterations = 10;
    loose.tolerance = 1e-8;
    v.push_back(loose);
    Variant lean{"DENSE_SCHUR, explicit ordering, no checks"};
    lean.explicit_ordering = true;
    lean.fast_problem = true;
    v.push_back(lean);
    Variant lean_loose{"lean + <=10 iterations, tol 1e-8"};
    lean_loose.explicit_ordering = true;
    lean_loose.fast_problem = true;
    lean_loose.max_iterations = 10;
    lean_loose.tolerance = 1e-8;
    v.push_back(lean_loose);
    Variant sub{"SolveJoint on 150 samples + closed-form angles"};
    sub.via_library = true;
    sub.subsample = kSubsample;
    v.push_back(sub);
    Variant sub_lean{"lean loose on 150 samples + closed-form angles"};
    sub_lean.explicit_ordering = true;
    sub_lean.fast_problem = true;
    sub_lean.max_iterations = 10;
    sub_lean.tolerance = 1e-8;
    sub_lean.subsample = kSubsample;
    v.push_back(sub_lean);
    return v;
  }();
  return variants;
}

// Evenly spaced samples of a motion (every sample when it has at most `count`).
hs::JointMotion Subsample(const hs::JointMotion& motion, int count) {
  const std::size_t n = motion.relative.size();
  if (count <= 0 || n <= static_cast<std::size_t>(count)) return motion;
  hs::JointMotion out;
  out.parent_origin = motion.parent_origin;
  out.child_origin = motion.child_origin;
  for (int k = 0; k < count; ++k) {
    const std::size_t i = k * (n - 1) / (count - 1);
    out.frames.push_back(motion.frames[i]);
    out.relative.push_back(motion.relative[i]);
  }
  return out;
}

// The structure solved by `variant` (centre and axes), angles in `angles`.
hs::Joint SolveReplica(const Variant& variant, const JointProblem& j, std::vector<double>* angles) {
  const hs::JointMotion motion = Subsample(j.motion, variant.subsample);
  // The estimate's angles belong to the full motion; re-estimate the subsample's start.
  const hs::JointEstimate estimate =
      variant.subsample > 0 ? hs::EstimateJoint(j.def.name, j.def.type, motion) : j.estimate;
  const JointType type = j.def.type;
  const int dof = hs::DegreesOfFreedom(type);
  hs::Joint joint = estimate.joint;
  *angles = estimate.angles;

  if (variant.via_library) {
    hs::JointSynthesisOptions options;
    options.solver = variant.solver;
    const hs::JointSolution s = hs::SolveJoint(j.def.name, type, motion, estimate, options);
    joint = s.joint;
    *angles = s.angles;
  } else {
    const Eigen::Vector3d o = 0.5 * (motion.parent_origin + motion.child_origin);
    const DualQuaterniond to_local = DualQuaterniond::FromTranslation(-o);
    const DualQuaterniond from_local = DualQuaterniond::FromTranslation(o);
    ceres::Problem::Options po;
    if (variant.fast_problem) po.disable_all_safety_checks = true;
    ceres::Problem problem(po);
    Eigen::Vector3d centre = estimate.joint.center - o;
    double rotation[4] = {1, 0, 0, 0};
    double line[6] = {centre.x(), centre.y(), centre.z(), 0, 0, 0};
    if (type == JointType::kRevolute) {
      for (int k = 0; k < 3; ++k) line[3 + k] = estimate.joint.axes[0][k];
    }
    hs::Joint local = estimate.joint;
    local.center -= o;
    auto* ordering = new ceres::ParameterBlockOrdering;
    for (std::size_t i = 0; i < motion.relative.size(); ++i) {
      DualQuaterniond x = to_local * motion.relative[i] * from_local;
      double* theta = &(*angles)[i * dof];
      if (local.Displacement(theta).vector8().dot(x.vector8()) < 0) x = -x;
      switch (type) {
        case JointType::kSpherical:
          problem.AddResidualBlock(
              new ceres::AutoDiffCostFunction<SphericalResidual, 8, 3, 3>(new SphericalResidual{
                  x.vector8(), {local.axes[0], local.axes[1], local.axes[2]}}),
              nullptr, centre.data(), theta);
          break;
        case JointType::kUniversal:
          problem.AddResidualBlock(
              new ceres::AutoDiffCostFunction<UniversalResidual, 8, 3, 4, 2>(
                  new UniversalResidual{x.vector8(), {local.axes[0], local.axes[1]}}),
              nullptr, centre.data(), rotation, theta);
          break;
        case JointType::kRevolute:
          problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RevoluteResidual, 8, 6, 1>(
                                       new RevoluteResidual{x.vector8()}),
                                   nullptr, line, theta);
          break;
        case JointType::kRigid:
          break;
      }
      ordering->AddElementToGroup(theta, 0);
    }
    if (type == JointType::kUniversal) problem.SetManifold(rotation, new ceres::QuaternionManifold);
    if (type == JointType::kRevolute) problem.SetManifold(line, new ceres::LineManifold<3>);
    if (type == JointType::kRevolute) {
      ordering->AddElementToGroup(line, 1);
    } else {
      ordering->AddElementToGroup(centre.data(), 1);
      if (type == JointType::kUniversal) ordering->AddElementToGroup(rotation, 1);
    }

    ceres::Solver::Options solver;
    solver.linear_solver_type = variant.linear_solver;
    solver.preconditioner_type = variant.preconditioner;
    solver.max_num_iterations = variant.max_iterations;
    solver.function_tolerance = variant.tolerance;
    solver.parameter_tolerance = variant.tolerance;
    solver.gradient_tolerance = 1e-2 * variant.tolerance;
    solver.num_threads = 1;
    solver.logging_type = ceres::SILENT;
    if (variant.explicit_ordering) {
      solver.linear_solver_ordering.reset(ordering);
    } else {
      delete ordering;
    }
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);

    switch (type) {
      case JointType::kSpherical:
        joint.center = centre + o;
        break;
      case JointType::kUniversal:
        joint.center = centre + o;
        for (int k = 0; k < 2; ++k) {
          Eigen::Vector3d g;
          ceres::UnitQuaternionRotatePoint(rotation, estimate.joint.axes[k].data(), g.data());
          joint.axes[k] = g.normalized();
        }
        joint.axes[1] =
            (joint.axes[1] - joint.axes[1].dot(joint.axes[0]) * joint.axes[0]).normalized();
        break;
      case JointType::kRevolute: {
        const Eigen::Vector3d point(line[0], line[1], line[2]);
        const Eigen::Vector3d direction = Eigen::Vector3d(line[3], line[4], line[5]).normalized();
        joint.center = point + direction * direction.dot(estimate.joint.center - o - point) + o;
        joint.axes[0] = direction;
        break;
      }
      case JointType::kRigid:
        break;
    }
  }

  if (variant.subsample > 0) {
    // Per-frame inverse kinematics for every frame with the structure held: the closed form.
    angles->resize(j.motion.relative.size() * dof);
    for (std::size_t i = 0; i < j.motion.relative.size(); ++i) {
      hs::EstimateAngles(joint, j.motion.relative[i].real(), &(*angles)[i * dof]);
    }
  }
  return joint;
}

// All 13 joints of a 1,500-frame clip solved by one variant (range 0 indexes Variants()); the
// counters carry the mean over joints of each joint's RMS position error (mm) and rotation error
// (deg) over ALL frames, so a faster variant is seen to keep (or lose) the accuracy.
void BM_SolverVariant(benchmark::State& state) {
  const Variant& variant = Variants()[state.range(0)];
  const std::vector<JointProblem>& problems = GetJointProblems(kVariantFrames);
  std::vector<hs::Joint> joints(problems.size());
  std::vector<std::vector<double>> angles(problems.size());
  for (auto _ : state) {
    for (std::size_t k = 0; k < problems.size(); ++k) {
      joints[k] = SolveReplica(variant, problems[k], &angles[k]);
    }
    benchmark::DoNotOptimize(angles.data());
  }
  double position = 0, rotation = 0;
  for (std::size_t k = 0; k < problems.size(); ++k) {
    const hs::JointErrors e = hs::MeasureJointErrors(
        joints[k], angles[k], problems[k].motion.relative, problems[k].motion.child_origin);
    position += e.position_m.rms;
    rotation += e.rotation_rad.rms;
  }
  state.SetLabel(variant.name);
  state.counters["pos mm"] = 1e3 * position / problems.size();
  state.counters["rot deg"] = rotation / problems.size() * 180.0 / M_PI;
  SetFramesRate(state, kVariantFrames);
}
BENCHMARK(BM_SolverVariant)->DenseRange(0, 9)->Unit(benchmark::kMillisecond);

// Prints per-joint times by type beside the paper's range after the ratios.
class SynthesisReporter : public humsynth::bench::RatioReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      const auto it = run.counters.find("s/joint");
      if (run.run_type == Run::RT_Iteration && it != run.counters.end()) {
        per_joint_.push_back({run.report_label, run.benchmark_name(), it->second.value});
      }
    }
    RatioReporter::ReportRuns(runs);
  }
  void Finalize() override {
    RatioReporter::Finalize();
    if (per_joint_.empty()) return;
    std::printf(
        "\nPer-joint solve time by type (SolveJoint: Ceres LM, structure + every frame's angles)\n"
        "  the paper: 1.263-6.353 ms per joint on average (1.4 GHz Pentium M, its own frame "
        "counts)\n");
    for (const PerJoint& p : per_joint_) {
      std::printf("  %-36s %-14s %9.3f ms/joint\n", p.name.c_str(), p.label.c_str(),
                  1e3 * p.seconds);
    }
  }

 private:
  struct PerJoint {
    std::string label, name;
    double seconds;
  };
  std::vector<PerJoint> per_joint_;
};

}  // namespace

int main(int argc, char** argv) {
  humsynth::app::KeepFreedArraysInTheHeap();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  SynthesisReporter reporter;
  for (const char* size : {"250", "1000", "1500", "4000", "16000"}) {
    reporter.AddRatio(std::string("full / closed-form, ") + size + " frames",
                      std::string("BM_WholeSkeleton/") + size,
                      std::string("BM_ClosedForm/") + size);
  }
  for (const char* size : {"1000", "16000"}) {
    reporter.AddRatio(std::string("subsampled structure / closed-form, ") + size,
                      std::string("BM_WholeSkeletonSubsampled/") + size,
                      std::string("BM_ClosedForm/") + size);
  }
  for (const char* size : {"1000", "16000"}) {
    reporter.AddRatio(
        std::string("--frames-used informative --max-frames 150 / closed-form, ") + size,
        std::string("BM_WholeSkeletonInformative/") + size, std::string("BM_ClosedForm/") + size);
  }
  reporter.AddRatio("paper's blocks / projected, whole skeleton, 1,000 frames",
                    "BM_WholeSkeletonBlocks/1000", "BM_WholeSkeleton/1000");
  reporter.AddRatio("whole skeleton 1,000 / 250 (4 = linear)", "BM_WholeSkeleton/1000",
                    "BM_WholeSkeleton/250");
  reporter.AddRatio("whole skeleton 4,000 / 1,000 (4 = linear)", "BM_WholeSkeleton/4000",
                    "BM_WholeSkeleton/1000");
  reporter.AddRatio("whole skeleton 16,000 / 1,000 (16 = linear)", "BM_WholeSkeleton/16000",
                    "BM_WholeSkeleton/1000");
  reporter.AddRatio("closed form 16,000 / 1,000 (16 = linear)", "BM_ClosedForm/16000",
                    "BM_ClosedForm/1000");
  reporter.AddRatio("segment fit share of whole, 1,000 frames", "BM_StageSegmentFit/1000",
                    "BM_WholeSkeleton/1000");
  reporter.AddRatio("13 SolveJoint share of whole, 1,000 frames", "BM_StageSolveAll/1000",
                    "BM_WholeSkeleton/1000");
  const std::string base = "BM_SolverVariant/0";
  for (std::size_t k = 1; k < Variants().size(); ++k) {
    reporter.AddRatio(std::string("variant: ") + Variants()[k].name,
                      "BM_SolverVariant/" + std::to_string(k), base);
  }
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
