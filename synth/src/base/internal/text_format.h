#pragma once

// Small pieces every reader and writer of humsynth's text formats shares.

#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/base/number_format.h>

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

// The number formats are public (sim's files write them too); the readers and writers here have
// always called them from this namespace.
using synth::AppendCsvCell;
using synth::FormatDouble;

}  // namespace humsynth::synth::internal
