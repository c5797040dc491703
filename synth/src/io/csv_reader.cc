#include "io/internal/csv_reader.h"

#include <charconv>
#include <cmath>

#include "base/internal/text_format.h"

namespace humsynth::synth::internal {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

void Split(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(Trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) return;
    start = comma + 1;
  }
}

}  // namespace

CsvReader::CsvReader(std::string text, std::string path)
    : text_(std::move(text)), path_(std::move(path)) {
  const std::size_t end = text_.find('\n');
  const std::string_view first = std::string_view(text_).substr(0, end);
  if (Trim(first).empty()) throw InputError(path_ + ": line 1: empty, expected a header line");
  std::vector<std::string_view> cells;
  Split(first, cells);
  for (std::string_view cell : cells) header_.emplace_back(cell);
  next_ = end == std::string::npos ? text_.size() : end + 1;
}

bool CsvReader::NextRow(std::vector<std::string_view>& cells) {
  while (next_ < text_.size()) {
    const std::size_t end = text_.find('\n', next_);
    const std::string_view line =
        std::string_view(text_).substr(next_, end == std::string::npos ? end : end - next_);
    next_ = end == std::string::npos ? text_.size() : end + 1;
    ++line_;
    if (Trim(line).empty()) continue;
    Split(line, cells);
    if (cells.size() != header_.size()) {
      throw InputError(path_ + ": line " + std::to_string(line_) + ": expected " +
                       std::to_string(header_.size()) + " cells as in the header, got " +
                       std::to_string(cells.size()));
    }
    return true;
  }
  return false;
}

std::string CsvReader::Where(int column) const {
  std::string s = path_ + ": line " + std::to_string(line_) + ", column " + std::to_string(column);
  if (column >= 1 && column <= static_cast<int>(header_.size())) {
    s += " (" + header_[column - 1] + ")";
  }
  return s;
}

double CsvReader::Time(const std::vector<std::string_view>& cells,
                       std::vector<double>& times) const {
  const double time = Number(cells[0], 1, false);
  if (!times.empty() && !(time > times.back())) {
    throw InputError(Where(1) + ": time " + std::string(cells[0]) +
                     " does not increase (the row before has " + FormatDouble(times.back()) +
                     ")");
  }
  times.push_back(time);
  return time;
}

double CsvReader::Number(std::string_view cell, int column, bool allow_empty) const {
  if (cell.empty()) {
    if (allow_empty) return std::nan("");
    throw InputError(Where(column) + ": empty, expected a number");
  }
  std::string_view digits = cell;
  if (digits.front() == '+') digits.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec != std::errc() || end != digits.data() + digits.size() || !std::isfinite(value)) {
    throw InputError(Where(column) + ": '" + std::string(cell) + "' is not a finite number");
  }
  return value;
}

bool CsvReader::Pose(const std::vector<std::string_view>& cells, int first,
                     DualQuaterniond& pose) const {
  int empty = 0;
  for (int k = 0; k < 7; ++k) empty += cells[first + k].empty();
  if (empty == 7) return false;
  double v[7];
  for (int k = 0; k < 7; ++k) {
    if (cells[first + k].empty()) {
      throw InputError(Where(first + k + 1) +
                       ": empty while other cells of this pose are not (all seven or none)");
    }
    v[k] = Number(cells[first + k], first + k + 1, false);
  }
  const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  const double norm = q.norm();
  if (std::abs(norm - 1.0) > kUnitTolerance) {
    throw InputError(Where(first + 4) + ": the quaternion (" + std::string(cells[first + 3]) +
                     ", " + std::string(cells[first + 4]) + ", " + std::string(cells[first + 5]) +
                     ", " + std::string(cells[first + 6]) + ") has norm " + std::to_string(norm) +
                     ", expected a unit quaternion qw,qx,qy,qz");
  }
  pose =
      DualQuaterniond::FromRotationTranslation(q.normalized(), Eigen::Vector3d(v[0], v[1], v[2]));
  return true;
}

void CsvReader::FailHeader(int column, const std::string& expected) const {
  const std::string got =
      column <= static_cast<int>(header_.size()) ? "'" + header_[column - 1] + "'" : "nothing";
  throw InputError(path_ + ": line 1, column " + std::to_string(column) + ": expected " + expected +
                   ", got " + got);
}

}  // namespace humsynth::synth::internal
