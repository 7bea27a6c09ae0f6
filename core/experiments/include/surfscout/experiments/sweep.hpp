#pragma once
// Sweeps: the product of scenes x planners x variants x seeds, each one
// `surfscout run` writing its own results folder under one output folder.
//
// A sweep file (YAML, docs/experiments.md) is validated as a whole like an
// experiment config: every problem is reported at once as a Diagnostic naming
// file, line, column, key, value and rule. The expanded run list is written to
// OUT/sweep.json (the plan), which `--run-index` and `--aggregate` read, so a
// cluster task needs only the output folder.
//
// Results layout: OUT/runs/<scene>/<planner>[/<variant>]/seed_<n>/. A run is
// written into a hidden sibling `.seed_<n>.partial` and renamed into place
// once `surfscout run` has exited with a parseable metrics.json, so a run
// folder exists only complete; a killed run leaves only the partial folder,
// which the next attempt deletes. A run that ended without metrics is kept as
// `seed_<n>.failed` for inspection and retried by the next attempt.
//
// Not thread safe; one sweep process per output folder at a time (the CLI
// holds a lock), except that distinct runs may be prepared and completed
// concurrently by distinct processes (cluster array tasks).

#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "surfscout/host/config.hpp"
#include "surfscout/sdk/errors.hpp"

namespace surfscout {

class PluginHost;

/// The output folder holds something the sweep must not overwrite, or cannot
/// be read back; the message names the folder and what to do.
class SweepError : public InputError {
 public:
  explicit SweepError(const std::string& message) : InputError(message) {}
};

/// One value of an axis: the name used in folders and config patterns and the
/// label used in tables (the name unless the sweep gives one).
struct SweepAxisEntry {
  std::string name;
  std::string label;
};

/// A named set of `--set` overrides that multiplies the run list.
struct SweepVariant {
  std::string name;
  std::vector<Override> sets;
};

/// The paper's figures for one scene x planner cell, keyed by summary metric
/// (completion_time_min, path_length_m, coverage_pct, avg_confidence).
using PaperCell = std::map<std::string, double>;

struct SweepRun {
  std::size_t index = 0;  // position in the plan: the cluster array task id
  std::string scene;
  std::string planner;
  std::string variant;  // "" when the sweep has no variants
  long long seed = 0;
  std::filesystem::path config;  // absolute
  std::vector<Override> sets;    // the sweep's `set`, then the variant's
  std::filesystem::path dir;     // final results folder, relative to OUT
};

struct Sweep {
  std::string name;
  std::filesystem::path file;      // the sweep file as given ("" for a plan read back)
  std::filesystem::path base_dir;  // absolute: runs start here, so relative --set paths
                                   // resolve against the sweep file's folder
  std::vector<SweepAxisEntry> scenes;
  std::vector<SweepAxisEntry> planners;
  std::vector<SweepVariant> variants;  // empty: one run per scene x planner x seed
  std::vector<long long> seeds;
  std::vector<SweepRun> runs;  // scene-major, then planner, variant, seed
  std::string paper_source;    // citation of the paper's figures ("" when none)
  std::map<std::string, std::map<std::string, PaperCell>> paper;  // scene -> planner -> cell
  std::vector<std::string> notes;                                 // printed under the summary table
  // "--set key=value" -> where the sweep file wrote it (source, line, column,
  // path); empty for a plan read back.
  std::map<std::string, Diagnostic> set_origins;
};

/// The summary metrics a `paper:` cell may give.
const std::vector<std::string>& paperMetricNames();

/// Reads and validates a sweep file; resolves the config pattern against the
/// file's folder and checks that every config file exists. Throws ConfigError
/// listing every problem.
Sweep loadSweep(const std::filesystem::path& file);

/// Same for an in-memory text (tests); `base_dir` stands for the file's folder.
Sweep loadSweepText(const std::string& text, const std::string& source_name,
                    const std::filesystem::path& base_dir);

/// Validates each distinct config of the sweep with its overrides, so a bad
/// `set` fails before any run starts. Diagnostics about a `set` or variant
/// value point at its line in the sweep file. Throws ConfigError.
void validateSweepConfigs(const Sweep& sweep, PluginHost& host);

/// The plan as JSON text (OUT/sweep.json) and back. readSweepPlan throws
/// SweepError when OUT/sweep.json is missing or malformed.
std::string sweepPlanJson(const Sweep& sweep);
Sweep readSweepPlan(const std::filesystem::path& out_dir);
std::filesystem::path sweepPlanFile(const std::filesystem::path& out_dir);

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
