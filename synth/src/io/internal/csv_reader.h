#pragma once

// Comma-separated text as humsynth writes it (trajectory.csv, segments.csv): one header line, then
// rows of numbers where an empty cell means "unknown". Every message names the file, the line and
// the column (counted from 1, with the header's name for it).

#include <humsynth/synth/math/dual_quaternion.h>
#include <humsynth/synth/base/input_error.h>

#include <string>
#include <string_view>
#include <vector>

namespace humsynth::synth::internal {

class CsvReader {
 public:
  /// Splits the header line; throws InputError when the text is empty.
  CsvReader(std::string text, std::string path);

  const std::vector<std::string>& header() const { return header_; }
  const std::string& path() const { return path_; }
  /// The line of the row NextRow() returned last (the header is line 1).
  int line() const { return line_; }

  /// The next non-blank line split at commas (cells trimmed of spaces and a trailing '\r'); false
  /// at the end. Throws InputError when the cell count differs from the header's.
  bool NextRow(std::vector<std::string_view>& cells);

  /// "<path>: line L, column C (name)" for the current row; line 1 for the header before any row.
  std::string Where(int column) const;

  /// The cell as a finite double; an empty cell is NaN when `allow_empty`. Throws InputError naming
  /// the place and the text otherwise.
  double Number(std::string_view cell, int column, bool allow_empty) const;

  /// The row's first cell as its time, appended to `times`: a finite number above the row
  /// before's, else InputError naming the place.
  double Time(const std::vector<std::string_view>& cells, std::vector<double>& times) const;

  /// Seven cells x,y,z,qw,qx,qy,qz from index `first` (0-based) as world ← frame. All empty: false
  /// (unknown). Some empty, a non-number, or a quaternion whose norm is off 1 by more than
  /// kUnitTolerance: InputError naming the cell. The quaternion is normalised.
  bool Pose(const std::vector<std::string_view>& cells, int first, DualQuaterniond& pose) const;

  /// Files written with 6 significant digits leave |q| within ~2e-6 of 1; swapped or missing
  /// columns are off by far more.
  static constexpr double kUnitTolerance = 1e-5;

  /// Throws InputError at the header's `column` saying what was expected there.
  [[noreturn]] void FailHeader(int column, const std::string& expected) const;

 private:
  std::string text_;
  std::string path_;
  std::vector<std::string> header_;
  std::size_t next_ = 0;  // offset of the line after the current one
  int line_ = 1;
};

}  // namespace humsynth::synth::internal
