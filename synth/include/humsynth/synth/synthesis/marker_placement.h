#pragma once

/// Where each captured marker sits on the synthesized skeleton.

#include <humsynth/synth/model/segment_frames.h>
#include <humsynth/synth/model/skeleton.h>

#include <vector>

namespace humsynth::synth {

/// Every marker of `frames.markers` that the cluster of a segment in `skeleton` lists, fixed in
/// that segment: its position in the segment's captured frame averaged over every frame where
/// both are seen (P_s(f)⁻¹·marker(f), so no single frame's noise decides it), carried to the
/// model's reference configuration by the segment's frame site and written in the body frame
/// (Skeleton::BodyOrigin). A marker that two clusters list goes to the segment it stays the more
/// rigidly with (the smaller rms spread of those positions). In frames.markers' order; site
/// names by MarkerSiteName.
std::vector<SkeletonMarker> PlaceMarkers(const Skeleton& skeleton, const SegmentFrames& frames);

}  // namespace humsynth::synth
