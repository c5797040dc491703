#pragma once

/// C3D (www.c3d.org) marker reader and writer. Reads Intel, DEC and MIPS processor types, int16
/// and float storage (the sign of POINT:SCALE), POINT:UNITS mm/cm/m (converted to metres here);
/// residual < 0, exact (0,0,0) and NaN coordinates all mean missing; analog samples are skipped.

#include <humsynth/synth/capture/length_unit.h>
#include <humsynth/synth/model/marker_capture.h>

#include <string>
#include <string_view>

namespace humsynth::synth {

/// Reads `path`; throws InputError naming the file and the byte offset (or parameter) at fault.
MarkerCapture ReadC3d(const std::string& path);

/// Parses C3D bytes; `path` is used only in messages and MarkerCapture::path.
///
/// Positions come out in metres (POINT:UNITS mm/cm/m, any case, NUL/space padded; `units` keeps
/// the declared unit). The frame count is the largest of the header's (last - first + 1),
/// POINT:FRAMES (int16 read as unsigned, or float), POINT:LONG_FRAMES and TRIAL:ACTUAL_START/
/// END_FIELD that the data section can hold; disagreements are explained in `notes`. The frame
/// layout is 4 words a point plus header word 3's analog words. `types` follow POINT:ANGLES,
/// FORCES, MOMENTS, POWERS, SCALARS and REACTIONS. X_SCREEN/Y_SCREEN are noted, never trusted:
/// `up_axis` is 'z'. Throws InputError for truncated or inconsistent files, non-finite header
/// floats, a rate that is not positive, unknown processor bytes and unknown units; every count is
/// checked against the file's size before anything is allocated.
MarkerCapture ParseC3d(std::string_view bytes, const std::string& path);

enum class C3dProcessor { kIntel, kDec, kMips };

struct C3dWriteOptions {
  C3dProcessor processor = C3dProcessor::kIntel;
  bool float_storage = true;  ///< false: int16 with POINT:SCALE = int16_scale
  LengthUnit units = LengthUnit::kMillimetre;
  double int16_scale = 0.1;  ///< file units per int16 step, for int16 storage
};

/// The C3D bytes of `capture` (markers and their labels; missing samples written with
/// residual −1). Throws InputError naming the frame and point when a coordinate does not fit the
/// storage.
///
/// Writes POINT (USED, FRAMES, SCALE, RATE, DATA_START, UNITS, LABELS[2..], DESCRIPTIONS[2..],
/// and ANGLES/FORCES/... for non-marker `types`), ANALOG (USED 0) and TRIAL (ACTUAL_START_FIELD,
/// ACTUAL_END_FIELD as 32-bit frame numbers). The first frame is `capture.first_frame` (1 when
/// outside 1..65535). Past 65535 frames the header's last frame saturates and POINT:FRAMES is a
/// float. A visible sample that rounds to exactly (0, 0, 0) in int16 storage reads back missing.
/// Also throws InputError for a scale or rate that is not positive and finite, positions that are
/// not frames x labels, more than 65535 points, labels over 255 characters, or parameters too
/// large for the format.
std::string EncodeC3d(const MarkerCapture& capture, const C3dWriteOptions& options = {});

/// EncodeC3d written atomically to `path`.
void WriteC3d(const std::string& path, const MarkerCapture& capture,
              const C3dWriteOptions& options = {});

}  // namespace humsynth::synth
