#pragma once

// The reference configuration, estimated better than one frame can: every captured pose is
// measured from the reference frame, so that frame's marker noise is a constant error of each
// segment's whole trajectory. The joint fit's child offset K absorbs the part of it the joint
// model can tell from motion; the turn about the joint's own hinges it cannot (the angles absorb
// it), and that turn is found here from the reference frame's markers with the joint as pivot:
// a lever arm of the whole segment instead of the marker cluster's own few centimetres.

#include <humsynth/synth/model/joint_models.h>
#include <humsynth/synth/model/segment_frames.h>

#include <vector>

namespace humsynth::synth::internal {

// One joint of the skeleton for the reference fit: `joint` and `offset` (its fit's K) in the
// parent segment's captured frame, the link of the parent segment's joint (−1 for the pelvis,
// whose captured frame is the world's definition), and the child's track.
struct ReferenceLink {
  int parent = -1;
  Joint joint;
  DualQuaterniond offset;
  const SegmentTrack* child = nullptr;
};

// θ* of every link (parents before children) that best places every child's marker shape onto
// what the reference frame saw, all at once, so a segment's markers also steer its ancestors'
// turns (a flexed elbow's forearm fixes the upper arm's turn about its own long axis):
//   min Σ_links Σ_k ‖K_child(θ*)·shape_k − seen_k‖²,  K_child = K_parent·J(θ*)·offset.
// A rigid link gets 6 numbers instead: the turn (rotation vector) about its centre and shift of
// its child's reference pose, so the trunk is placed by the trunk's and the arms' markers
// together. Hinges no marker constrains stay at 0.
std::vector<std::vector<double>> ReferenceAngles(const std::vector<ReferenceLink>& links);

// Moves the zero of `joint`'s angles to θ*: J(θ) = J'(θ − θ*)·J(θ*) with the axes of J' turned by
// the hinges before them (g_k' = R_1(θ1*)⋯R_{k−1}(θ_{k−1}*)·g_k). The angles of every sample
// (sample-major) drop by θ*, and the offset K becomes J(θ*)·K, so the model J·K of every sample
// is unchanged. For a rigid joint (6 numbers, see ReferenceAngles) only K changes.
void MoveAngleZero(const std::vector<double>& theta_star, Joint& joint, std::vector<double>& angles,
                   DualQuaterniond& offset);

}  // namespace humsynth::synth::internal
