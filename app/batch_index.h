#pragma once

/// What `batch` writes over all its captures: DIR/summary.csv and DIR/index.html.

#include <string>
#include <vector>

#include "batch_command.h"
#include "run_summary.h"

namespace humsynth::app {

/// Where one capture of a batch stands: ok, diverged (folder complete, a replay blew up), failed
/// (no folder; see the reason) or pending (not run yet, e.g. another shard's).
enum class BatchStatus { kOk, kDiverged, kFailed, kPending };

/// "ok", "diverged", "failed", "pending": the words of summary.csv's status column.
std::string BatchStatusName(BatchStatus status);

/// One capture's line: its run's summary when its folder is complete.
struct BatchRow {
  BatchCapture capture;
  BatchStatus status = BatchStatus::kPending;
  std::string reason;  ///< why it failed or what it is waiting for; empty when ok
  bool has_summary = false;
  RunSummary summary;
};

/// summary.csv: `capture,name,status,reason,joint_pos_rms_mm,joint_rot_rms_deg,
/// kinematic_pos_rms_mm,dynamic_pos_rms_mm,dynamic_rot_rms_deg,kinematic_marker_rms_mm,
/// dynamic_marker_rms_mm,seconds,report` (overall values: the worst joint, tracking pooled over
/// chains, marker error pooled over markers; empty where not measured), quoted as RFC 4180.
std::string BatchSummaryCsv(const std::vector<BatchRow>& rows);

/// index.html: the same table, each complete capture linked to its report.html.
std::string BatchIndexHtml(const std::vector<BatchRow>& rows, const std::string& title);

}  // namespace humsynth::app
