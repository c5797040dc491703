#pragma once

#include <stdexcept>
#include <string>

namespace humsynth {

/// Bad input: a file, an option or data that humsynth cannot use. The message names the file and
/// the place (frame, marker, line, byte offset) and the offending value. The command-line program
/// turns it into exit status 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace humsynth
