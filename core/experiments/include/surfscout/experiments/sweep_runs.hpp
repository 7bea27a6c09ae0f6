#pragma once
// The runs of a sweep on disk: their folders, where each stands, and the
// steps around one `surfscout run`.
//
// Results layout: OUT/runs/<scene>/<planner>[/<variant>]/seed_<n>/. A run is
// written into a hidden sibling `.seed_<n>.partial` and renamed into place
// once `surfscout run` has exited with a parseable metrics.json, so a run
// folder exists only complete; a killed run leaves only the partial folder,
// which the next attempt deletes. A run that ended without metrics is kept as
// `seed_<n>.failed` for inspection and retried by the next attempt.

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "surfscout/experiments/sweep.hpp"

namespace surfscout {

/// Arguments after the program name for `surfscout run` writing into `out`.
std::vector<std::string> runArguments(const SweepRun& run, const std::filesystem::path& out);

enum class RunState {
  kNotStarted,
  kInterrupted,  // a partial folder: killed while running
  kFailed,       // ended without metrics
  kFinished,
  kForeign,  // a finished run of a different definition (other seed, config or sets)
};

const char* toString(RunState state);

std::filesystem::path finalRunDir(const std::filesystem::path& out_dir, const SweepRun& run);
std::filesystem::path partialRunDir(const std::filesystem::path& out_dir, const SweepRun& run);
std::filesystem::path failedRunDir(const std::filesystem::path& out_dir, const SweepRun& run);

/// True for the folders a sweep leaves beside its runs (partialRunDir,
/// failedRunDir): not results, whatever they hold.
bool isRunLeftover(const std::filesystem::path& dir);

/// Where the run stands, from its folders alone.
RunState inspectRun(const std::filesystem::path& out_dir, const SweepRun& run);

/// Prints a warning to `err` for each final run folder without a readable,
/// complete metrics.json (a run writes it last and atomically, so such a
/// folder was changed by hand): what `sweep --aggregate` and `report` leave
/// out, said instead of silently.
void warnIncompleteRuns(const Sweep& sweep, const std::filesystem::path& out_dir,
                        std::ostream& err);

/// Deletes whatever an earlier attempt left (partial or failed folder, a final
/// folder without valid metrics), creates the partial folder with run.json
/// (the run's definition and command line) and returns it. Never touches a
/// finished run: throws SweepError for kFinished and kForeign.
std::filesystem::path prepareRun(const std::filesystem::path& out_dir, const SweepRun& run,
                                 const std::vector<std::string>& command);

/// After the child ended: renames the partial folder into place when the child
/// exited by itself (`child_exited`: not killed, exit code 0, or 1 for a run
/// with collisions) and left a parseable metrics.json, and returns true;
/// otherwise renames it to the failed folder and returns false.
bool completeRun(const std::filesystem::path& out_dir, const SweepRun& run, bool child_exited);

}  // namespace surfscout
