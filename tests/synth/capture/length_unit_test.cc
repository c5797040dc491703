#include <gtest/gtest.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/capture/length_unit.h>

#include <string>

namespace humsynth::synth {
namespace {

TEST(LengthUnit, NamesAreTheFilesWordsAndParseBack) {
  for (const LengthUnit unit :
       {LengthUnit::kMillimetre, LengthUnit::kCentimetre, LengthUnit::kMetre}) {
    EXPECT_EQ(ParseLengthUnit(LengthUnitName(unit), "units"), unit);
  }
  EXPECT_EQ(LengthUnitName(LengthUnit::kMillimetre), "mm");
  EXPECT_EQ(LengthUnitName(LengthUnit::kCentimetre), "cm");
  EXPECT_EQ(LengthUnitName(LengthUnit::kMetre), "m");
}

TEST(LengthUnit, AnOtherWordNamesWhereAndTheAcceptedWords) {
  try {
    ParseLengthUnit("in", "TRC output units");
    FAIL() << "inches were taken";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "TRC output units must be mm, cm or m, got 'in'");
  }
  EXPECT_THROW(ParseLengthUnit("MM", "units"), InputError);  // the words, exactly
}

}  // namespace
}  // namespace humsynth::synth
