// The --out folder of the commands: every run writes into a fresh staging folder inside it
// (".quadsim-partial.<pid>.<n>") and, when it finished, replaces what the previous run wrote
// there (named by the manifest ".quadsim-outputs" that every run leaves) with its own files, so
// that a new run never leaves an earlier run's files beside the new ones. Files the user put
// into the folder are never touched: a final name that exists and is not in the previous run's
// manifest is refused (OutputConflict) before anything moves. A run that fails removes its
// staging folder (and the folder itself if it created it and it is empty): nothing is left
// behind; the staging folder is also registered with the signal guard (apps/cli/guard.h), which
// removes it when the process is interrupted or crashes, and a later run into the same folder
// removes the staging folders of runs whose process no longer exists.
#ifndef QUADSIM_APPS_CLI_OUT_DIR_H_
#define QUADSIM_APPS_CLI_OUT_DIR_H_

#include <string>
#include <vector>

#include "apps/io/outputs.h"

namespace quadsim {

// A final name that is the user's own file (it exists and the previous run did not write it).
struct OutputConflict : OutputError {
  using OutputError::OutputError;
};

class StagedOutputDir {
 public:
  // Creates `dir` if needed and the staging folder in it. Throws OutputError
  // (apps/io/outputs.h) when the folder cannot be used, and OutputConflict when one of
  // `sure_names` (files the command writes in any case, e.g. metrics.json) is the user's: then
  // before any work, not only at Commit.
  explicit StagedOutputDir(std::string dir, const std::vector<std::string>& sure_names = {});
  // Not committed: removes the staging folder, and `dir` if this object created it and it is
  // empty.
  ~StagedOutputDir();
  StagedOutputDir(const StagedOutputDir&) = delete;
  StagedOutputDir& operator=(const StagedOutputDir&) = delete;

  // Where the run writes its files.
  const std::string& stage() const { return stage_; }
  const std::string& dir() const { return dir_; }
  // The final path of a path inside stage() (other paths unchanged).
  std::string Final(const std::string& staged_path) const;
  // The one line (no newline) for an output that could not be written, from an OutputError's
  // text, with the staging folder's paths given as their final ones: "quadsim:
  // o/timeseries.csv: cannot write: the disk is full (No space left on device); partial outputs
  // removed". Control characters escaped.
  std::string FailureLine(const std::string& what) const;
  // Removes the entries the manifest of the previous run names, moves the staged entries into
  // dir() and writes the new manifest. Throws OutputConflict, naming the file, when a staged
  // name is already in dir() and not in the manifest (nothing moved then), else OutputError.
  void Commit();

 private:
  std::string dir_, stage_;
  int guard_slot_ = -1;
  bool created_ = false;
  bool committed_ = false;
};

}  // namespace quadsim

#endif  // QUADSIM_APPS_CLI_OUT_DIR_H_
