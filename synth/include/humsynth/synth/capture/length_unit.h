#pragma once

/// The length units marker files are written in (C3D POINT:UNITS, TRC Units).

#include <string_view>

namespace humsynth::synth {

enum class LengthUnit { kMillimetre, kCentimetre, kMetre };

/// "mm", "cm", "m": the words the files hold.
std::string_view LengthUnitName(LengthUnit unit);
/// Inverse of LengthUnitName; throws InputError naming `where` and the accepted words.
LengthUnit ParseLengthUnit(std::string_view name, std::string_view where);

}  // namespace humsynth::synth
