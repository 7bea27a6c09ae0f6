#pragma once
// `surfscout sweep`: runs every scene x planner x variant x seed of a sweep
// file as a child `surfscout run`, up to --jobs at a time, resumably, then
// aggregates results.csv and the summary tables (docs/experiments.md). Also
// emits a Slurm job array over the same runs (--emit slurm), runs one of them
// (--run-index, what an array task calls) and re-aggregates (--aggregate).

#include <CLI/CLI.hpp>

#include <filesystem>
#include <optional>
#include <string>

namespace surfscout {

struct SweepOptions {
  std::filesystem::path file;            // the sweep file; empty with --aggregate / --run-index
  std::filesystem::path out_dir;         // "" = results/<sweep name>
  std::optional<int> jobs;               // parallel runs (1 unless given); Slurm's array throttle
  bool no_progress = false;              // log lines instead of a progress bar on a terminal
  bool dry_run = false;                  // validate, list the runs and their state, run nothing
  std::string emit;                      // "slurm": write the job array instead of running
  std::filesystem::path aggregate;       // recompute the summary of this output folder
  std::optional<std::size_t> run_index;  // run only this run of --out's plan
};

/// Declares the `sweep` subcommand and its flags on `app`, bound to `options`
/// (which must outlive parsing).
CLI::App* addSweepSubcommand(CLI::App& app, SweepOptions& options);

/// Returns 0 when every run finished, 1 when some failed (the summary covers
/// the rest), 2 for bad input (sweep file, configs, an output folder holding
/// other results), with the message on stderr. Throws ConfigError for an
/// invalid sweep file or config.
int runSweepCommand(const SweepOptions& options);

}  // namespace surfscout
