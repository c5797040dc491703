#pragma once

/// skeleton.json (`humsynth.skeleton/1`, docs/file-formats.md): the Skeleton as a file.

#include <humsynth/synth/model/skeleton.h>

#include <string>

namespace humsynth::synth {

/// skeleton.json text (numbers round-trip).
std::string SkeletonToJson(const Skeleton& skeleton);
/// Parses skeleton.json; throws InputError naming the file and the field at fault.
Skeleton ParseSkeleton(const std::string& text, const std::string& path);
Skeleton ReadSkeleton(const std::string& path);
/// SkeletonToJson written atomically.
void WriteSkeleton(const std::string& path, const Skeleton& skeleton);

}  // namespace humsynth::synth
