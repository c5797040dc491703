#include "batch_command.h"

#include <humsynth/synth/base/atomic_file.h>
#include <humsynth/synth/base/input_error.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "batch_index.h"
#include "child_jobs.h"

namespace humsynth::app {
namespace fs = std::filesystem;

namespace {

std::string Trimmed(const std::string& text) {
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t\r\n") - first + 1);
}

// The last line the child wrote that main's catch wrote ("humsynth: …"), else the last line.
std::string ReasonFromLog(const std::string& path) {
  std::ifstream in(path);
  std::string line, last, said;
  while (std::getline(in, line)) {
    line = Trimmed(line);
    if (line.empty()) continue;
    last = line;
    if (line.rfind("humsynth: ", 0) == 0) said = line.substr(10);
  }
  return said.empty() ? last : said;
}

std::vector<BatchCapture> ReadCaptures(const BatchOptions& options) {
  std::vector<BatchCapture> captures;
  for (std::size_t k = 0; k < options.captures.size(); ++k) {
    captures.push_back(
        ParseBatchCapture(options.captures[k], "capture argument " + std::to_string(k + 1)));
  }
  if (!options.list.empty()) {
    std::ifstream in(options.list);
    if (!in) throw InputError(options.list + ": cannot read the capture list");
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      const std::string text = Trimmed(line.substr(0, line.find('#')));
      if (text.empty()) continue;
      BatchCapture capture = ParseBatchCapture(text, options.list + ":" + std::to_string(number));
      // A relative path in a list is relative to the list, so the list can travel with the data;
      // so is a marker-set file (a value with a '/' or ending in .json, not a built-in name).
      const std::string& m = capture.markerset;
      const bool markerset_file = m.find('/') != std::string::npos ||
                                  (m.size() > 5 && m.compare(m.size() - 5, 5, ".json") == 0);
      if (markerset_file && fs::path(m).is_relative()) {
        capture.markerset = (fs::path(options.list).parent_path() / m).lexically_normal().string();
      }
      if (fs::path(capture.path).is_relative()) {
        capture.path =
            (fs::path(options.list).parent_path() / capture.path).lexically_normal().string();
      }
      captures.push_back(capture);
    }
  }
  if (captures.empty()) {
    throw InputError("batch: no captures given; name them as arguments or with --list FILE");
  }
  return captures;
}

BatchRow RowOf(const BatchCapture& capture, const fs::path& dir) {
  BatchRow row;
  row.capture = capture;
  const fs::path run_json = dir / capture.name / "run.json";
  const fs::path failed = dir / "logs" / (capture.name + ".failed");
  if (fs::exists(run_json)) {
    try {
      row.summary = ReadRunSummaryJson(run_json.string());
      row.has_summary = true;
      row.status =
          row.summary.status == RunStatus::kDiverged ? BatchStatus::kDiverged : BatchStatus::kOk;
      if (row.status == BatchStatus::kDiverged) row.reason = "a replay diverged; see its report";
    } catch (const InputError& e) {
      row.status = BatchStatus::kFailed;
      row.reason = e.what();
    }
  } else if (fs::exists(failed)) {
    row.status = BatchStatus::kFailed;
    row.reason = Trimmed(synth::ReadFileBytes(failed.string()));
  } else {
    row.status = BatchStatus::kPending;
    row.reason = "not run yet (another shard's, or interrupted)";
  }
  return row;
}

}  // namespace

BatchCapture ParseBatchCapture(const std::string& argument, const std::string& where) {
  BatchCapture capture;
  // Options follow the path as ":key=value" (a word, then '='); a path may hold ':' elsewhere.
  std::size_t start = std::string::npos;
  for (std::size_t colon = argument.find(':'); colon != std::string::npos;
       colon = argument.find(':', colon + 1)) {
    std::size_t end = colon + 1;
    while (end < argument.size() &&
           (std::isalpha(static_cast<unsigned char>(argument[end])) || argument[end] == '_')) {
      ++end;
    }
    if (end > colon + 1 && end < argument.size() && argument[end] == '=') {
      start = colon;
      break;
    }
  }
  capture.path = argument.substr(0, start);
  if (capture.path.empty()) throw InputError(where + ": '" + argument + "' names no file");
  std::string rest = start == std::string::npos ? "" : argument.substr(start);
  while (!rest.empty()) {
    const std::size_t end = rest.find(':', 1);
    const std::string item = rest.substr(1, end == std::string::npos ? std::string::npos : end - 1);
    rest = end == std::string::npos ? "" : rest.substr(end);
    const std::size_t equals = item.find('=');
    const std::string key = item.substr(0, equals);
    const std::string value = equals == std::string::npos ? "" : item.substr(equals + 1);
    if (key == "markerset" && !value.empty()) {
      capture.markerset = value;
    } else if (key == "up" && (value == "x" || value == "y" || value == "z")) {
      capture.up = value;
    } else {
      throw InputError(where + ": '" + argument + "': expected PATH[:markerset=NAME][:up=x|y|z], " +
                       "got ':" + item + "'");
    }
  }
  return capture;
}

void AssignBatchNames(std::vector<BatchCapture>& captures) {
  std::map<std::string, int> stems;
  for (const BatchCapture& c : captures) ++stems[fs::path(c.path).stem().string()];
  std::set<std::string> taken;
  for (BatchCapture& c : captures) {
    const fs::path path(c.path);
    std::string name = path.stem().string();
    if (stems[name] > 1) name = path.parent_path().filename().string() + "_" + name;
    std::string unique = name;
    for (int k = 2; taken.count(unique); ++k) unique = name + "_" + std::to_string(k);
    taken.insert(unique);
    c.name = unique;
  }
}

Shard ParseShard(const std::string& text) {
  Shard shard;
  const std::size_t slash = text.find('/');
  try {
    std::size_t used_i = 0, used_n = 0;
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    shard.index = std::stoi(text.substr(0, slash), &used_i);
    shard.count = std::stoi(text.substr(slash + 1), &used_n);
    if (used_i != slash || used_n != text.size() - slash - 1) throw std::invalid_argument("rest");
  } catch (const std::exception&) {
    throw InputError("--shard: expected I/N (two whole numbers), got '" + text + "'");
  }
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count) {
    throw InputError("--shard " + text +
                     ": expected 0 <= I < N (I counts from 0, so a Slurm array "
                     "--array=0-" +
                     std::to_string(std::max(shard.count, 1) - 1) + " fits)");
  }
  return shard;
}

int RunBatch(const BatchOptions& options, std::ostream& out, std::ostream& err) {
  if (options.jobs < 1)
    throw InputError("--jobs: expected at least 1, got " + std::to_string(options.jobs));
  const Shard shard = options.shard.empty() ? Shard{} : ParseShard(options.shard);
  std::vector<BatchCapture> captures = ReadCaptures(options);
  AssignBatchNames(captures);
  const fs::path dir(options.output);
  fs::create_directories(dir / "logs");

  std::vector<ChildJob> jobs;
  std::vector<std::size_t> job_capture;
  int skipped = 0;
  for (std::size_t k = 0; k < captures.size(); ++k) {
    if (static_cast<int>(k % shard.count) != shard.index) continue;
    BatchCapture& c = captures[k];
    if (c.markerset.empty()) c.markerset = options.markerset;
    if (c.up.empty()) c.up = options.up;
    if (fs::exists(dir / c.name / "run.json")) {  // complete: run.json is written last
      ++skipped;
      continue;
    }
    ChildJob job;
    job.arguments = {"run", c.path, "-o", (dir / c.name).string(), "--quiet"};
    if (!c.markerset.empty())
      job.arguments.insert(job.arguments.end(), {"--markerset", c.markerset});
    if (!c.up.empty()) job.arguments.insert(job.arguments.end(), {"--up", c.up});
    job.arguments.insert(job.arguments.end(), options.run_arguments.begin(),
                         options.run_arguments.end());
    job.log_path = (dir / "logs" / (c.name + ".log")).string();
    jobs.push_back(job);
    job_capture.push_back(k);
  }
  if (options.progress) {
    err << "batch: " << jobs.size() << " to run, " << skipped << " already complete, "
        << options.jobs << " at a time\n";
  }

  int failed = 0;
  std::size_t finished = 0;
  RunChildJobs(jobs, options.jobs, [&](std::size_t j, const ChildOutcome& outcome) {
    const BatchCapture& c = captures[job_capture[j]];
    const fs::path failed_file = dir / "logs" / (c.name + ".failed");
    ++finished;
    std::error_code ec;
    if (fs::exists(dir / c.name / "run.json")) {
      fs::remove(failed_file, ec);
      if (options.progress) {
        err << "batch: [" << finished << "/" << jobs.size() << "] " << c.name << ": done in "
            << outcome.seconds << " s\n";
      }
      return;
    }
    ++failed;
    std::string reason = outcome.signal ? "crashed (signal " + std::to_string(outcome.signal) + ")"
                                        : ReasonFromLog(jobs[j].log_path);
    if (reason.empty()) reason = "exit status " + std::to_string(outcome.exit_status);
    synth::WriteFileAtomically(failed_file.string(), reason + "\n");
    err << "batch: " << c.name << " (" << c.path << ") failed: " << reason
        << " (log: " << jobs[j].log_path << ")\n";
  });

  std::vector<BatchRow> rows;
  for (const BatchCapture& c : captures) rows.push_back(RowOf(c, dir));
  synth::WriteFileAtomically((dir / "summary.csv").string(), BatchSummaryCsv(rows));
  synth::WriteFileAtomically((dir / "index.html").string(),
                             BatchIndexHtml(rows, "humsynth batch: " + dir.filename().string()));
  int ok = 0;
  for (const BatchRow& row : rows) ok += row.has_summary ? 1 : 0;
  out << "batch: " << jobs.size() << " run, " << skipped << " already complete, " << failed
      << " failed; " << ok << " of " << rows.size() << " captures have a report\n"
      << "summary: " << (dir / "summary.csv").string() << "\n"
      << "index:   " << (dir / "index.html").string() << "   (open it in a browser)\n";
  return failed ? 1 : 0;
}

}  // namespace humsynth::app
