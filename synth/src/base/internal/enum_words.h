#pragma once

// The words of an option that names a choice: one table per enum, so an option's name and its
// parse can never disagree, and every wrong word gets the same message.

#include <humsynth/synth/base/input_error.h>

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace humsynth::synth::internal {

template <typename Enum, std::size_t N>
using EnumWords = std::array<std::pair<Enum, std::string_view>, N>;

/// The word of `value`. A value outside the table can only come from a cast in code, so it
/// throws std::invalid_argument.
template <typename Enum, std::size_t N>
std::string_view WordOf(Enum value, const EnumWords<Enum, N>& words) {
  for (const auto& [v, word] : words) {
    if (v == value) return word;
  }
  throw std::invalid_argument("no word for the value " + std::to_string(static_cast<int>(value)));
}

/// The value `word` names; throws InputError "<where> must be a, b or c, got '<word>'".
template <typename Enum, std::size_t N>
Enum ValueOf(std::string_view word, std::string_view where, const EnumWords<Enum, N>& words) {
  for (const auto& [v, w] : words) {
    if (w == word) return v;
  }
  std::string accepted;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) accepted += i + 1 == N ? " or " : ", ";
    accepted += words[i].second;
  }
  throw InputError(std::string(where) + " must be " + accepted + ", got '" + std::string(word) +
                   "'");
}

}  // namespace humsynth::synth::internal
