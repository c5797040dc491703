#pragma once

/// Segment masses, centres of mass and radii of gyration of an adult, for the avatar's bodies.
///
/// Source: P. de Leva, "Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters",
/// Journal of Biomechanics 29(9):1223-1230, 1996, Table 4, the male column (the table's female
/// column differs by under 2 % of body mass per segment). de Leva's endpoints are matched to the
/// joints humsynth synthesizes:
///
/// - pelvis: lower trunk, omphalion → mid hip centres; ours lumbar centre → mid hip centres
/// - thorax: upper trunk (C7 → xiphoid) over middle trunk (xiphoid → omphalion); lumbar → neck
/// - head: head, C7 → vertex (Table 4's second head definition); neck → head end
/// - upper_arm, forearm: shoulder → elbow and elbow → wrist joint centres, as ours
/// - hand: wrist joint centre → tip of the middle finger; wrist → hand end
/// - thigh, shank: hip → knee and knee → ankle joint centres, as ours
/// - foot: heel → toe tip; ankle → foot end
///
/// The thorax combines de Leva's upper and middle trunk (their lengths 242.1 and 215.5 mm in his
/// Table 4 set where each sits along the combined segment) with the parallel-axis theorem.

#include <string_view>

namespace humsynth::mjcf_export {

/// One segment's inertial parameters, every length as a fraction of the segment's length from its
/// proximal to its distal point (the table above).
struct SegmentInertia {
  double mass_fraction = 0.0;  ///< of the whole body's mass
  double com_fraction = 0.0;   ///< centre of mass from the proximal point towards the distal one
  /// Radii of gyration about the centre of mass: about the antero-posterior axis (de Leva's
  /// "sagittal" column), the medio-lateral axis ("transverse") and the segment's long axis.
  double radius_anteroposterior = 0.0;
  double radius_mediolateral = 0.0;
  double radius_longitudinal = 0.0;
};

/// The parameters of one of the 15 segments (`thigh_l`, `hand_r`, …), or nullptr for any
/// other name. Left and right share their values. The 15 mass fractions sum to 1.
const SegmentInertia* DeLevaSegmentInertia(std::string_view segment);

}  // namespace humsynth::mjcf_export
