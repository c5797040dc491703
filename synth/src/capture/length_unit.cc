#include <humsynth/synth/capture/length_unit.h>

#include "base/internal/enum_words.h"

namespace humsynth::synth {
namespace {

constexpr internal::EnumWords<LengthUnit, 3> kWords = {
    {{LengthUnit::kMillimetre, "mm"}, {LengthUnit::kCentimetre, "cm"}, {LengthUnit::kMetre, "m"}}};

}  // namespace

std::string_view LengthUnitName(LengthUnit unit) { return internal::WordOf(unit, kWords); }

LengthUnit ParseLengthUnit(std::string_view name, std::string_view where) {
  return internal::ValueOf(name, where, kWords);
}

}  // namespace humsynth::synth
