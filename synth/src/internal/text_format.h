#pragma once

// Small pieces every reader and writer of humsynth's text formats shares.

#include <humsynth/synth/input_error.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace humsynth::synth::internal {

/// Parses JSON text; a syntax error becomes an InputError naming the file and byte offset.
template <typename Json = nlohmann::json>
Json ParseJson(const std::string& text, const std::string& path) {
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path + ": byte " + std::to_string(e.byte) + ": not valid JSON (" + e.what() +
                     ")");
  }
}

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

}  // namespace humsynth::synth::internal
