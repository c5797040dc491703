#include "batch_index.h"

#include <humsynth/report/html_page.h>

#include <cmath>
#include <cstdio>

#include "number_text.h"

namespace humsynth::app {
namespace {

std::string Quoted(const std::string& cell) {
  if (cell.find_first_of(",\"\r\n") == std::string::npos) return cell;
  std::string quoted = "\"";
  for (char c : cell) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

// `decimals`: 3 in the CSV (a micrometre, for scripts), 1 on the page (for reading).
std::vector<std::string> Cells(const BatchRow& row, int decimals) {
  const ChainSummary& all = row.summary.overall;
  const bool s = row.has_summary;
  return {row.capture.path,
          row.capture.name,
          BatchStatusName(row.status),
          row.reason,
          s ? Fixed(1e3 * all.joint_pos_rms_m, decimals, "") : "",
          s ? Fixed(kDeg * all.joint_rot_rms_rad, decimals, "") : "",
          s ? Fixed(1e3 * all.kinematic_pos_rms_m, decimals, "") : "",
          s ? Fixed(1e3 * all.dynamic_pos_rms_m, decimals, "") : "",
          s ? Fixed(kDeg * all.dynamic_rot_rms_rad, decimals, "") : "",
          s ? Fixed(1e3 * row.summary.kinematic_marker_rms_m, decimals, "") : "",
          s ? Fixed(1e3 * row.summary.dynamic_marker_rms_m, decimals, "") : "",
          s ? Fixed(row.summary.seconds, decimals > 1 ? 2 : 1, "") : "",
          s ? row.capture.name + "/report.html" : ""};
}

}  // namespace

std::string BatchStatusName(BatchStatus status) {
  switch (status) {
    case BatchStatus::kOk:
      return "ok";
    case BatchStatus::kDiverged:
      return "diverged";
    case BatchStatus::kFailed:
      return "failed";
    case BatchStatus::kPending:
      return "pending";
  }
  return "pending";
}

std::string BatchSummaryCsv(const std::vector<BatchRow>& rows) {
  std::string csv =
      "capture,name,status,reason,joint_pos_rms_mm,joint_rot_rms_deg,kinematic_pos_rms_mm,"
      "dynamic_pos_rms_mm,dynamic_rot_rms_deg,kinematic_marker_rms_mm,dynamic_marker_rms_mm,"
      "seconds,report\n";
  for (const BatchRow& row : rows) {
    const std::vector<std::string> cells = Cells(row, 3);
    for (std::size_t c = 0; c < cells.size(); ++c) csv += (c ? "," : "") + Quoted(cells[c]);
    csv += "\n";
  }
  return csv;
}

std::string BatchIndexHtml(const std::vector<BatchRow>& rows, const std::string& title) {
  report::HtmlPage page(title);
  int ok = 0;
  int failed = 0;
  int pending = 0;
  for (const BatchRow& row : rows) {
    if (row.has_summary) ++ok;
    if (row.status == BatchStatus::kFailed) ++failed;
    if (row.status == BatchStatus::kPending) ++pending;
  }
  page.AddParagraph(std::to_string(rows.size()) + " captures: " + std::to_string(ok) +
                    " with a report, " + std::to_string(failed) + " failed, " +
                    std::to_string(pending) +
                    " pending. Errors: the worst joint's rms fit error, the replay's tracking "
                    "error pooled over the chains (rms), and the rms distance of the model's "
                    "markers from the captured ones. Each name links to its report.");
  std::vector<std::vector<std::string>> table;
  std::vector<std::string> links;
  for (const BatchRow& row : rows) {
    std::vector<std::string> cells = Cells(row, 1);
    links.push_back(cells.back());
    cells.pop_back();
    cells.erase(cells.begin());  // the path is long; the name says which
    table.push_back(cells);
  }
  page.AddTable({"name", "status", "reason", "joint pos mm", "joint rot °", "kinematic mm",
                 "dynamic mm", "dynamic °", "kinematic marker mm", "dynamic marker mm", "seconds"},
                table, links, 0);
  return page.Render();
}

}  // namespace humsynth::app
