#pragma once

/// skeleton.json (`humsynth.skeleton/1`, docs/file-formats.md): the Skeleton as a file.

#include <humsynth/synth/model/skeleton.h>

#include <string>

namespace humsynth::synth {

/// skeleton.json text (numbers round-trip). The markers, when the skeleton has any, are the
/// top-level object `markers`: label → `segment`, `local` [x,y,z] (the segment's body frame) and
/// `site`, in the skeleton's order.
std::string SkeletonToJson(const Skeleton& skeleton);
/// Parses skeleton.json; throws InputError naming the file and the field at fault. `markers` is
/// optional (files written before markers were fitted have none) and read in the file's order;
/// each needs a segment of the file's `segments`, a finite [x,y,z] and a site `marker_<name>`
/// (letters, digits, '_', '.', '-') no other marker has.
Skeleton ParseSkeleton(const std::string& text, const std::string& path);
Skeleton ReadSkeleton(const std::string& path);
/// SkeletonToJson written atomically.
void WriteSkeleton(const std::string& path, const Skeleton& skeleton);

}  // namespace humsynth::synth
