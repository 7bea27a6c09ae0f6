#pragma once
// Running a sweep's runs: each a child `surfscout run` in its partial folder,
// up to `jobs` at a time, moved into its final or failed folder when it ends
// (docs/experiments.md). Resumable: finished runs are never redone.
//
// Thread safety: one sweep per output folder at a time (lockSweepFolder).

#include <cstddef>
#include <filesystem>

#include "surfscout/experiments/sweep.hpp"
#include "surfscout/host/error_report.hpp"
#include "surfscout/sim/results_folder.hpp"

namespace surfscout {

/// Whether `out_dir`, a folder, is a sweep's: it holds the plan or runs/.
bool isSweepFolder(const std::filesystem::path& out_dir);

/// The lock one sweep holds on its output folder (results_folder.hpp's
/// FolderLock); throws ResultsFolderError when another sweep holds it.
FolderLock lockSweepFolder(const std::filesystem::path& out_dir);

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
