#pragma once

/// Numbers as every humsynth text file writes them.

#include <cmath>
#include <cstdio>
#include <string>

namespace humsynth::synth {

/// `value` with 17 significant digits, enough to read back the same double.
inline std::string FormatDouble(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

/// Appends ",value" to a CSV row; NaN (unknown) becomes an empty cell.
inline void AppendCsvCell(std::string& row, double value) {
  row += ',';
  if (!std::isnan(value)) row += FormatDouble(value);
}

}  // namespace humsynth::synth
