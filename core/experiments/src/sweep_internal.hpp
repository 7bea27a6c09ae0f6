#pragma once
// JSON helpers shared by the sweep's sources (sweep_file.cpp, sweep_plan.cpp,
// sweep_runs.cpp): how a run's overrides and definition are written, and how
// a JSON file is read back. Internal to the experiments library, not installed.

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "surfscout/experiments/sweep.hpp"

namespace surfscout {

/// The overrides as "key=value" texts, in order.
inline nlohmann::json setsJson(const std::vector<Override>& sets) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& o : sets) out.push_back(o.path + "=" + o.value);
  return out;
}

/// What makes a finished run this run: the config file name rather than its
/// path, so that a moved checkout still resumes.
inline nlohmann::json runIdentity(const SweepRun& run) {
  return nlohmann::json{{"scene", run.scene},
                        {"planner", run.planner},
                        {"variant", run.variant},
                        {"seed", run.seed},
                        {"config", run.config.filename().string()},
                        {"sets", setsJson(run.sets)}};
}

/// The JSON object in `file`; nullopt when the file is missing, not JSON or
/// not an object.
inline std::optional<nlohmann::json> readJson(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return std::nullopt;
  return j;
}

}  // namespace surfscout
