#pragma once

/// `humsynth batch CAPTURE... -o DIR`: `humsynth run` for many captures, each in its own child
/// process and folder DIR/<name>/, with DIR/summary.csv and DIR/index.html over all of them.

#include <ostream>
#include <string>
#include <vector>

namespace humsynth::app {

/// One capture of a batch: `PATH[:markerset=NAME|FILE][:up=x|y|z]` on the command line or a line
/// of a --list file.
struct BatchCapture {
  std::string path;
  std::string markerset;  ///< empty: run's own choice (markerset.json beside it, else automatic)
  std::string up;
  std::string name;  ///< its folder under DIR: the file's stem, made unique (BatchNames)
};

/// Parses one capture argument; throws InputError naming `where` for an unknown `:key=` or a bad
/// up axis.
BatchCapture ParseBatchCapture(const std::string& argument, const std::string& where);

/// Gives every capture a folder name: the file's stem, or `<parent folder>_<stem>` where two
/// stems collide (then with a counter if those still do). Names depend on the whole list only,
/// so every shard of a split batch names a capture alike.
void AssignBatchNames(std::vector<BatchCapture>& captures);

/// `I/N` with 0 <= I < N; throws InputError otherwise.
struct Shard {
  int index = 0;
  int count = 1;
};
Shard ParseShard(const std::string& text);

struct BatchOptions {
  std::vector<std::string> captures;  ///< arguments as ParseBatchCapture reads them
  /// A file with one capture argument per line ('#' comments); relative capture paths and
  /// marker-set files in it are relative to the file.
  std::string list;
  std::string output;
  int jobs = 1;
  std::string shard;  ///< "I/N", empty: every capture
  /// For captures that name none of their own (empty: run's automatic choice).
  std::string markerset;
  std::string up;
  /// Given to every child `run` as they stand (synth's and replay's options).
  std::vector<std::string> run_arguments;
  bool progress = false;  ///< a line per finished capture on `err`
};

/// Runs the batch and writes DIR/summary.csv and DIR/index.html (over the whole list: captures
/// of other shards appear once their folders are complete). Returns 0 when every capture of this
/// shard has a complete folder, 1 when some failed (each with its reason in summary.csv, on `err`
/// and in DIR/logs/<name>.log). Throws InputError for bad options or an unreadable list.
int RunBatch(const BatchOptions& options, std::ostream& out, std::ostream& err);

}  // namespace humsynth::app
