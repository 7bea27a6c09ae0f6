#pragma once
// Sweeps: the product of scenes x planners x variants x seeds, each one
// `surfscout run` writing its own results folder under one output folder.
// These are the types the sweep file (sweep_file.hpp), the plan
// (sweep_plan.hpp) and the run folders (sweep_runs.hpp) share.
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

}  // namespace surfscout
