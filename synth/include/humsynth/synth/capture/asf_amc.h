#pragma once

/// Acclaim ASF (skeleton) and AMC (motion) files, as the CMU database ships them, and segment
/// frames straight from their bones (no marker fit), like BVH.
///
/// Conventions of the format, as implemented: every bone's `direction` and `axis` are given in the
/// global frame at rest; `axis ax ay az XYZ` is the bone's local frame C = Rz(az)·Ry(ay)·Rx(ax);
/// an AMC line gives the bone's dof values in the order its `dof` line lists them, composed as
/// M = Rz(rz)·Ry(ry)·Rx(rx); the bone's rotation in global-aligned terms is C·M·C⁻¹ after its
/// parent's. A bone starts where its parent ends and ends at start + rotation·direction·length.
/// The root takes TX TY TZ RX RY RZ in its `order`. Lengths are in units of
/// (1/length)·inches (CMU: `length 0.45`), converted to metres here; angles in degrees. The
/// axes are Y up.

#include <humsynth/synth/math/dual_quaternion.h>
#include <humsynth/synth/model/segment_frames.h>

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace humsynth::synth {

struct AsfBone {
  std::string name;
  int parent = -1;  ///< index into AsfSkeleton::bones; −1 for the root
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< unit, global frame at rest
  double length_m = 0.0;
  Eigen::Matrix3d axis = Eigen::Matrix3d::Identity();  ///< C, global ← bone-local
  std::vector<int> dof;  ///< per AMC value: 0..2 = rx, ry, rz; 3..5 = tx, ty, tz
};

struct AsfSkeleton {
  std::string path;
  std::vector<AsfBone> bones;  ///< the root first, parents before children
  double metres_per_unit = 0.0254 / 0.45;
  std::vector<std::string> notes;

  int BoneIndex(std::string_view name) const;
};

struct AmcMotion {
  std::string path;
  int frame_count = 0;
  double rate_hz = 120.0;  ///< AMC files carry no rate; the CMU database's is 120 Hz
  /// Per frame, per bone, the bone's dof values as in the file (degrees; root translations in
  /// file units).
  std::vector<std::vector<std::vector<double>>> values;
  std::vector<std::string> notes;
};

/// Throws InputError naming the file and line for malformed input.
AsfSkeleton ParseAsf(std::string_view text, const std::string& path);
AsfSkeleton ReadAsf(const std::string& path);
AmcMotion ParseAmc(std::string_view text, const std::string& path, const AsfSkeleton& skeleton,
                   double rate_hz = 120.0);
AmcMotion ReadAmc(const std::string& path, const AsfSkeleton& skeleton, double rate_hz = 120.0);

/// The ASF that belongs to an AMC file: `<stem>.asf` beside it, else the only .asf in its folder,
/// else the .asf whose name starts with the AMC's subject number (CMU: 07_05-walk.amc ↔
/// 07-walk.asf). Throws InputError when none or several match.
std::string FindAsfFor(const std::string& amc_path);

/// world ← bone at `frame` (origin at the bone's start, axes global-aligned at rest), metres,
/// the file's (Y-up) axes.
std::vector<DualQuaterniond> BonePoses(const AsfSkeleton& skeleton, const AmcMotion& motion,
                                       int frame);

/// (segment, bone) pairs for the CMU ASF names: pelvis root, thorax thorax, head head,
/// upper_arm lhumerus, forearm lradius, hand lhand, thigh lfemur, shank ltibia, foot lfoot.
std::vector<std::pair<std::string, std::string>> CmuAsfMapping();

/// Segment frames from the mapped bones, world-aligned at `reference_frame`, Z up.
SegmentFrames SegmentFramesFromAsfAmc(const AsfSkeleton& skeleton, const AmcMotion& motion,
                                      char up = 'y', int reference_frame = 0);

}  // namespace humsynth::synth
