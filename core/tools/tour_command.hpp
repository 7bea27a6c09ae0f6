#pragma once
// `surfscout tour`: solves one TSPLIB / GTSP-LIB file with a tour solver plugin
// and prints the result as one JSON object.

#include <cstdint>
#include <string>

namespace surfscout {

/// Loads the plugins from the default paths, reads `file` (readTsplib), solves
/// it with tour solver `solver` (default parameters, seeded with `seed`) within
/// `budget_s` seconds of wall-clock time and prints to stdout
///   {"instance", "solver", "status", "cost", "reported_optimum", "gap_percent",
///    "time_s", "tour": [1-based node ids], "message"}
/// (reported_optimum and gap_percent are null when the optimum is unknown).
/// Returns 0, or 2 with a message on stderr for an unreadable file, an unknown
/// solver or a problem the solver rejects.
int runTourCommand(const std::string& solver, const std::string& file, std::uint64_t seed,
                   double budget_s);

}  // namespace surfscout
