#pragma once

// Helpers shared by the test suites: fixed-seed random samples and tolerance checks that print
// both values when they fail.

#include <gtest/gtest.h>
#include <humsynth/synth/math/dual_quaternion.h>
#include <humsynth/synth/base/input_error.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <sstream>
#include <vector>

namespace humsynth::testing {

/// The shared folder of real captures (../shared beside the repository, or $HUMSYNTH_SHARED_DIR
/// as CTest sets it), or an empty path when it is absent: a user's fresh clone has none.
inline std::filesystem::path SharedDir() {
  const char* env = std::getenv("HUMSYNTH_SHARED_DIR");
  std::filesystem::path dir = env && *env ? env : HUMSYNTH_DEFAULT_SHARED_DIR;
  return std::filesystem::is_directory(dir / "mocap") ? dir : std::filesystem::path();
}

/// Skips the current test, saying why, when the shared captures are absent.
// Statistical tests that solve whole noisy skeletons take seconds in release and many
// minutes under the asan preset (sanitized autodiff), which would sink CI. Their code paths are the
// same ones the small exact tests drive under the sanitizers; the statistics are checked in the
// release run, so the sanitizer run skips them.
#if defined(__SANITIZE_ADDRESS__)
#define HUMSYNTH_SKIP_UNDER_SANITIZERS()                                                  \
  GTEST_SKIP() << "statistical test: runs in the release build only (too slow under the " \
                  "sanitizers)"
#else
#define HUMSYNTH_SKIP_UNDER_SANITIZERS() static_cast<void>(0)
#endif

#define HUMSYNTH_REQUIRE_SHARED_MOCAP()                                                         \
  do {                                                                                          \
    if (::humsynth::testing::SharedDir().empty()) {                                             \
      GTEST_SKIP() << "../shared/mocap is not beside this clone (set HUMSYNTH_SHARED_DIR to a " \
                      "folder holding mocap/); this test reads real captures and is skipped";   \
    }                                                                                           \
  } while (false)

/// Every random sample in the suite comes from this seed, so a failure reproduces exactly.
inline constexpr std::uint64_t kSeed = 20261213;

class Sampler {
 public:
  explicit Sampler(std::uint64_t seed = kSeed) : rng_(seed) {}

  double Uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }

  Eigen::Vector3d Vector(double half_width) {
    return {Uniform(-half_width, half_width), Uniform(-half_width, half_width),
            Uniform(-half_width, half_width)};
  }

  Eigen::Vector3d UnitVector() {
    // Normalised Gaussian vectors are uniform on the sphere.
    std::normal_distribution<double> n(0.0, 1.0);
    Eigen::Vector3d v(n(rng_), n(rng_), n(rng_));
    return v.normalized();
  }

  Eigen::Quaterniond Rotation() {
    std::normal_distribution<double> n(0.0, 1.0);
    return Eigen::Quaterniond(n(rng_), n(rng_), n(rng_), n(rng_)).normalized();
  }

  /// A right-handed orthonormal triad (the columns of a random rotation).
  std::vector<Eigen::Vector3d> Triad() {
    const Eigen::Matrix3d r = Rotation().toRotationMatrix();
    return {r.col(0), r.col(1), r.col(2)};
  }

  /// A unit dual quaternion with a uniformly random rotation and a translation in a 4 m cube,
  /// the size of a capture volume.
  synth::DualQuaterniond Displacement() {
    const Eigen::Quaterniond r = Rotation();
    return synth::DualQuaterniond::FromRotationTranslation(r, Vector(2.0));
  }

 private:
  std::mt19937_64 rng_;
};

/// Identity, near-identity (rotations and translations of 1e-9 to 1e-3) and `random_count`
/// random displacements: the sample the property tests run over.
inline std::vector<synth::DualQuaterniond> DisplacementSample(int random_count = 200) {
  using synth::DualQuaterniond;
  std::vector<DualQuaterniond> sample = {DualQuaterniond::Identity()};
  for (double tiny : {1e-9, 1e-6, 1e-3}) {
    const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 3).normalized();
    const Eigen::Quaterniond r(Eigen::AngleAxisd(tiny, axis));
    sample.push_back(DualQuaterniond::FromRotation(r));
    sample.push_back(DualQuaterniond::FromTranslation(tiny * Eigen::Vector3d(0.3, 0.5, -0.8)));
    sample.push_back(
        DualQuaterniond::FromRotationTranslation(r, tiny * axis.cross(Eigen::Vector3d::UnitX())));
  }
  Sampler sampler;
  for (int i = 0; i < random_count; ++i) sample.push_back(sampler.Displacement());
  return sample;
}

template <typename A, typename B>
::testing::AssertionResult MatrixNear(const A& actual, const B& expected, double tol) {
  const double diff = (actual - expected).norm();
  if (diff <= tol) return ::testing::AssertionSuccess();
  std::ostringstream out;
  out << "difference " << diff << " > " << tol << "\n  actual:   " << actual.transpose()
      << "\n  expected: " << expected.transpose();
  return ::testing::AssertionFailure() << out.str();
}

/// Expects `call()` to throw an InputError whose message holds every piece of `parts`.
template <typename Call>
::testing::AssertionResult ThrowsInputErrorWith(Call&& call,
                                                const std::vector<std::string>& parts) {
  try {
    call();
  } catch (const InputError& e) {
    const std::string message = e.what();
    for (const std::string& part : parts) {
      if (message.find(part) == std::string::npos) {
        return ::testing::AssertionFailure()
               << "message \"" << message << "\" lacks \"" << part << "\"";
      }
    }
    return ::testing::AssertionSuccess() << message;
  }
  return ::testing::AssertionFailure() << "no InputError";
}

/// Coefficient-wise: ‖a − b‖ ≤ tol over the 8 coefficients.
inline ::testing::AssertionResult DqNear(const synth::DualQuaterniond& actual,
                                         const synth::DualQuaterniond& expected, double tol) {
  return MatrixNear(actual.vector8(), expected.vector8(), tol);
}

/// As DqNear, accepting either sign of `expected` (the same displacement).
inline ::testing::AssertionResult SameDisplacement(const synth::DualQuaterniond& actual,
                                                   const synth::DualQuaterniond& expected,
                                                   double tol) {
  const bool flip = actual.vector8().dot(expected.vector8()) < 0.0;
  return DqNear(actual, flip ? -expected : expected, tol);
}

}  // namespace humsynth::testing
