#pragma once
// `surfscout tour`: solves one TSPLIB / GTSP-LIB file with a tour solver plugin
// and prints the result as one JSON object.

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

namespace surfscout {

struct TourOptions {
  std::string solver = "gtsp_two_opt";
  std::string file;
  std::uint64_t seed = 1;
  double budget_s = 10.0;
};

/// Declares the `tour` subcommand on `app`, bound to `options` (which must
/// outlive parsing).
CLI::App* addTourSubcommand(CLI::App& app, TourOptions& options);

/// Loads the plugins from the default paths, reads the file (readTsplib),
/// solves it with the solver (default parameters, seeded) within the budget of
/// wall-clock time and prints to stdout
///   {"instance", "solver", "status", "cost", "reported_optimum", "gap_percent",
///    "time_s", "tour": [1-based node ids], "message"}
/// (reported_optimum and gap_percent are null when the optimum is unknown).
/// Returns 0, or 2 with a message on stderr for an unreadable file, an unknown
/// solver or a problem the solver rejects, or 3 when the solver throws (the
/// message names it and the call).
int runTourCommand(const TourOptions& options);

}  // namespace surfscout
