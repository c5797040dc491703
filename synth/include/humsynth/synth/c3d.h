#pragma once

/// C3D (www.c3d.org) marker reader and writer. Reads Intel, DEC and MIPS processor types, int16
/// and float storage (the sign of POINT:SCALE), POINT:UNITS mm/cm/m (converted to metres here);
/// residual < 0, exact (0,0,0) and NaN coordinates all mean missing; analog samples are skipped.

#include <humsynth/synth/marker_capture.h>

#include <string>
#include <string_view>

namespace humsynth::synth {

/// Reads `path`; throws InputError naming the file and the byte offset (or parameter) at fault.
MarkerCapture ReadC3d(const std::string& path);

/// Parses C3D bytes; `path` is used only in messages and MarkerCapture::path.
MarkerCapture ParseC3d(std::string_view bytes, const std::string& path);

enum class C3dProcessor { kIntel, kDec, kMips };

struct C3dWriteOptions {
  C3dProcessor processor = C3dProcessor::kIntel;
  bool float_storage = true;  ///< false: int16 with POINT:SCALE = int16_scale
  std::string units = "mm";   ///< "mm", "cm" or "m"
  double int16_scale = 0.1;   ///< file units per int16 step, for int16 storage
};

/// The C3D bytes of `capture` (markers and their labels; missing samples written with
/// residual −1). Throws std::invalid_argument when a coordinate does not fit int16 storage.
std::string EncodeC3d(const MarkerCapture& capture, const C3dWriteOptions& options = {});

/// EncodeC3d written atomically to `path`.
void WriteC3d(const std::string& path, const MarkerCapture& capture,
              const C3dWriteOptions& options = {});

}  // namespace humsynth::synth
