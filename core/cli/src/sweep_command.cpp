#include "surfscout/cli/sweep_command.hpp"

#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "surfscout/cli/cli_support.hpp"
#include "surfscout/experiments/slurm.hpp"
#include "surfscout/experiments/sweep_execution.hpp"
#include "surfscout/experiments/sweep_file.hpp"
#include "surfscout/experiments/sweep_plan.hpp"
#include "surfscout/experiments/sweep_runs.hpp"
#include "surfscout/experiments/sweep_summary.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sim/mission.hpp"

namespace surfscout {
namespace {

namespace fs = std::filesystem;

int sweepFile(const SweepOptions& options) {
  const Sweep sweep = loadSweep(options.file);
  PluginHost host;
  host.loadDefaultPaths();
  cli::requireCleanLoad(host);
  validateSweepConfigs(sweep, host);
  const fs::path out_dir =
      fs::absolute(options.out_dir.empty() ? fs::path("results") / sweep.name : options.out_dir)
          .lexically_normal();
  try {
    checkResultsFolder(out_dir, isSweepFolder);
  } catch (const ResultsFolderError& e) {
    throw SweepError(std::string("--out: ") + e.what());
  }
  fs::create_directories(out_dir);
  const FolderLock lock = lockSweepFolder(out_dir);
  checkNoForeignRuns(sweep, out_dir);
  if (options.dry_run) {
    listRuns(sweep, out_dir);
    return 0;
  }
  writeFileAtomically(sweepPlanFile(out_dir), sweepPlanJson(sweep));
  if (options.emit == "slurm") {
    emitSlurm(sweep, out_dir, options.jobs);
    return 0;
  }
  const int jobs = options.jobs.value_or(1);
  const bool bar = !options.no_progress && ::isatty(::fileno(stderr));
  const std::size_t failed = runPending(sweep, out_dir, jobs, bar);
  std::cout << writeSweepSummary(sweep, out_dir) << "\nresults: " << out_dir.string() << "\n";
  if (failed) {
    std::cerr << failed << " run(s) failed; rerun the same command to retry them\n";
    return kExitRunsFailed;
  }
  return 0;
}

}  // namespace

CLI::App* addSweepSubcommand(CLI::App& app, SweepOptions& options) {
  auto* cmd = app.add_subcommand(
      "sweep", "Run scenes x planners x seeds of a sweep file, resumably, and summarise them");
  auto* file = cmd->add_option("sweep", options.file, "Sweep file (YAML, docs/experiments.md)");
  auto* out =
      cmd->add_option("--out", options.out_dir, "Output folder (default results/<sweep name>)");
  cmd->add_option("--jobs", options.jobs,
                  "Runs at a time (default 1); with --emit slurm, array tasks at a time "
                  "(default: no limit)")
      ->check(CLI::Range(1, 4096));
  cmd->add_flag("--no-progress", options.no_progress, "One line per run even on a terminal");
  auto* dry = cmd->add_flag("--dry-run", options.dry_run,
                            "Validate, list the runs and their state, run nothing");
  auto* emit = cmd->add_option("--emit", options.emit,
                               "Write a job array over the runs instead of running them")
                   ->check(CLI::IsMember({"slurm"}));
  auto* aggregate = cmd->add_option("--aggregate", options.aggregate,
                                    "Only recompute results.csv and the summaries of this folder");
  auto* index = cmd->add_option("--run-index", options.run_index,
                                "Run only run I of the plan in --out (a Slurm array task)");
  index->needs(out)->excludes(file)->excludes(emit)->excludes(dry);
  aggregate->excludes(file)->excludes(out)->excludes(index)->excludes(emit)->excludes(dry);
  emit->excludes(dry);
  return cmd;
}

int runSweepCommand(const SweepOptions& options) {
  try {
    if (!options.aggregate.empty()) {
      const fs::path out_dir = fs::absolute(options.aggregate).lexically_normal();
      const Sweep sweep = readSweepPlan(out_dir);
      warnIncompleteRuns(sweep, out_dir, std::cerr);
      std::cout << writeSweepSummary(sweep, out_dir);
      return 0;
    }
    if (options.run_index) return runOne(fs::absolute(options.out_dir), *options.run_index);
    if (options.file.empty()) {
      std::cerr << "sweep: a sweep file is required (or --aggregate DIR, or --run-index I --out "
                   "DIR)\n";
      return kExitBadInput;
    }
    return sweepFile(options);
  } catch (const SweepError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
}

}  // namespace surfscout
