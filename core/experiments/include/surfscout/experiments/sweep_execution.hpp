#pragma once
// Running a sweep's runs: each a child `surfscout run` in its partial folder,
// up to `jobs` at a time, moved into its final or failed folder when it ends
// (docs/experiments.md). Resumable: finished runs are never redone.
//
// Thread safety: one sweep per output folder at a time (FolderLock).

#include <cstddef>
#include <filesystem>

#include "surfscout/experiments/sweep.hpp"
#include "surfscout/host/error_report.hpp"

namespace surfscout {

/// Holds an exclusive lock on OUT/.sweep.lock for its lifetime; the kernel
/// drops it when the process dies, however it dies. Throws SweepError when
/// another sweep holds it.
class FolderLock {
 public:
  explicit FolderLock(const std::filesystem::path& out_dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

/// Refuses an output folder that holds finished runs of another definition:
/// mixing them into one summary would be wrong, deleting them unasked worse.
/// Throws SweepError listing them.
void checkNoForeignRuns(const Sweep& sweep, const std::filesystem::path& out_dir);

/// Prints every run of the plan with its state, and the counts per state.
void listRuns(const Sweep& sweep, const std::filesystem::path& out_dir);

/// Runs every unfinished run, `jobs` at a time, with a progress bar on stderr
/// (`bar`) or a line per run; returns how many failed.
std::size_t runPending(const Sweep& sweep, const std::filesystem::path& out_dir, int jobs,
                       bool bar);

/// What a cluster array task runs: run `index` of the plan in `out_dir`.
/// Returns 0 when it finished (or had already), 1 when it failed, 2 for an
/// index outside the plan.
int runOne(const std::filesystem::path& out_dir, std::size_t index);

}  // namespace surfscout
