#pragma once
// The plan of a sweep: its expanded run list, written to OUT/sweep.json, which
// `--run-index` and `--aggregate` read, so a cluster task needs only the
// output folder.

#include <filesystem>
#include <string>

#include "surfscout/experiments/sweep.hpp"

namespace surfscout {

/// The plan as JSON text (OUT/sweep.json) and back. readSweepPlan throws
/// SweepError when OUT/sweep.json is missing or malformed.
std::string sweepPlanJson(const Sweep& sweep);
Sweep readSweepPlan(const std::filesystem::path& out_dir);
std::filesystem::path sweepPlanFile(const std::filesystem::path& out_dir);

}  // namespace surfscout
