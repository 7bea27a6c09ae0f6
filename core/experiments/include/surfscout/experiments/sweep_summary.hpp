#pragma once
// Aggregation of a sweep's results folders: one row per run with every metric
// of its metrics.json (results.csv), and the mean and standard deviation of
// the paper's figures per scene x planner (x variant) cell (summary.md,
// summary.csv), with the paper's values beside ours when the sweep gives them.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "surfscout/experiments/sweep.hpp"
#include "surfscout/experiments/sweep_runs.hpp"

namespace surfscout {

/// One run's state and its metrics.json flattened to dotted keys
/// ("cpu_time_s.planning", "confidence_histogram.3"); lists of objects (the
/// coverage curve) are left out. Empty maps unless the run finished.
struct RunRecord {
  SweepRun run;
  RunState state = RunState::kNotStarted;
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> texts;
};

/// Reads every run of the sweep from `out_dir`.
std::vector<RunRecord> collectRunRecords(const Sweep& sweep, const std::filesystem::path& out_dir);

/// Sample mean and standard deviation (n - 1); std is NaN below two values,
/// mean is NaN for none.
struct MeanStd {
  double mean = 0;
  double std = 0;
  std::size_t n = 0;
};
MeanStd meanStd(const std::vector<double>& values);

struct CellSummary {
  std::string scene;
  std::string planner;
  std::string variant;
  std::size_t runs = 0;                    // in the plan
  std::size_t finished = 0;                // with metrics
  std::map<std::string, MeanStd> metrics;  // keyed by paperMetricNames()
  double collisions_total = 0;
  std::map<std::string, std::size_t> terminated_by;  // reason -> finished runs
};

/// One cell per scene x planner x variant, in plan order.
std::vector<CellSummary> summarizeRuns(const std::vector<RunRecord>& records);

/// results.csv: sweep.* columns, status, the key metrics, then every other
/// metric in name order; a run without metrics has empty metric fields.
std::string resultsCsv(const std::vector<RunRecord>& records);

/// Markdown in the paper's Table II layout: a column per cell, a row per
/// metric, "mean ± std" with the paper's value in parentheses.
std::string summaryMarkdown(const Sweep& sweep, const std::vector<CellSummary>& cells);

/// One row per cell: mean and std of each metric, and the paper's value.
std::string summaryCsv(const Sweep& sweep, const std::vector<CellSummary>& cells);

/// Writes results.csv, summary.md and summary.csv into `out_dir` atomically
/// and returns the Markdown.
std::string writeSweepSummary(const Sweep& sweep, const std::filesystem::path& out_dir);

}  // namespace surfscout
