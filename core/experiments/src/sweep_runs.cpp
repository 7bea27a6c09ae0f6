#include "surfscout/experiments/sweep_runs.hpp"

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "surfscout/sim/results_folder.hpp"
#include "sweep_internal.hpp"

namespace surfscout {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* const kRunFileName = "run.json";
const char* const kMetricsFileName = "metrics.json";

bool hasMetrics(const fs::path& dir) {
  const auto metrics = readJson(dir / kMetricsFileName);
  return metrics && metrics->contains("completion_time_s") &&
         (*metrics)["completion_time_s"].is_number();
}

}  // namespace

std::vector<std::string> runArguments(const SweepRun& run, const fs::path& out) {
  std::vector<std::string> args{
      "run",   run.config.string(), "--seed",       std::to_string(run.seed),
      "--out", out.string(),        "--no-progress"};
  for (const auto& o : run.sets) {
    args.push_back("--set");
    args.push_back(o.path + "=" + o.value);
  }
  return args;
}

const char* toString(RunState state) {
  switch (state) {
    case RunState::kNotStarted:
      return "not_started";
    case RunState::kInterrupted:
      return "interrupted";
    case RunState::kFailed:
      return "failed";
    case RunState::kFinished:
      return "finished";
    case RunState::kForeign:
      return "foreign";
  }
  return "unknown";
}

fs::path finalRunDir(const fs::path& out_dir, const SweepRun& run) { return out_dir / run.dir; }

fs::path partialRunDir(const fs::path& out_dir, const SweepRun& run) {
  const fs::path final_dir = finalRunDir(out_dir, run);
  return final_dir.parent_path() / ("." + final_dir.filename().string() + ".partial");
}

fs::path failedRunDir(const fs::path& out_dir, const SweepRun& run) {
  const fs::path final_dir = finalRunDir(out_dir, run);
  return final_dir.parent_path() / (final_dir.filename().string() + ".failed");
}

bool isRunLeftover(const fs::path& dir) {
  const std::string name = dir.filename().string();
  return (name.starts_with(".") && name.ends_with(".partial")) || name.ends_with(".failed");
}

RunState inspectRun(const fs::path& out_dir, const SweepRun& run) {
  const fs::path final_dir = finalRunDir(out_dir, run);
  if (fs::exists(final_dir) && hasMetrics(final_dir)) {
    const auto recorded = readJson(final_dir / kRunFileName);
    if (!recorded) return RunState::kForeign;
    json identity = *recorded;
    identity.erase("command");
    return identity == runIdentity(run) ? RunState::kFinished : RunState::kForeign;
  }
  if (fs::exists(partialRunDir(out_dir, run)) || fs::exists(final_dir)) {
    return RunState::kInterrupted;
  }
  if (fs::exists(failedRunDir(out_dir, run))) return RunState::kFailed;
  return RunState::kNotStarted;
}

void warnIncompleteRuns(const Sweep& sweep, const fs::path& out_dir, std::ostream& err) {
  for (const SweepRun& run : sweep.runs) {
    if (inspectRun(out_dir, run) == RunState::kInterrupted &&
        fs::exists(finalRunDir(out_dir, run))) {
      err << "warning: " << (finalRunDir(out_dir, run) / kMetricsFileName).string()
          << ": missing or not a complete result; the run counts as interrupted and is left out\n";
    }
  }
}

fs::path prepareRun(const fs::path& out_dir, const SweepRun& run,
                    const std::vector<std::string>& command) {
  const RunState state = inspectRun(out_dir, run);
  if (state == RunState::kFinished || state == RunState::kForeign) {
    throw SweepError(finalRunDir(out_dir, run).string() + ": holds a finished run (" +
                     toString(state) + "); not overwriting it");
  }
  const fs::path partial = partialRunDir(out_dir, run);
  fs::remove_all(partial);
  fs::remove_all(failedRunDir(out_dir, run));
  fs::remove_all(finalRunDir(out_dir, run));
  fs::create_directories(partial);
  markRunFolder(partial);  // the child `surfscout run` writes into it beside run.json
  json record = runIdentity(run);
  record["command"] = command;
  writeFileAtomically(partial / kRunFileName, record.dump(2) + "\n");
  return partial;
}

bool completeRun(const fs::path& out_dir, const SweepRun& run, bool child_exited) {
  const fs::path partial = partialRunDir(out_dir, run);
  if (child_exited && hasMetrics(partial)) {
    fs::rename(partial, finalRunDir(out_dir, run));
    return true;
  }
  const fs::path failed = failedRunDir(out_dir, run);
  fs::remove_all(failed);
  fs::rename(partial, failed);
  return false;
}

}  // namespace surfscout
