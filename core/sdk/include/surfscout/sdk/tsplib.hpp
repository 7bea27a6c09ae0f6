#pragma once
// TSPLIB and GTSP-LIB instances read from files, the standard benchmarks of
// the tour solvers (../shared/gtsplib; `surfscout tour`).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "surfscout/sdk/errors.hpp"
#include "surfscout/sdk/interfaces/tour_solver.hpp"

namespace surfscout {

/// A TSPLIB or GTSP-LIB file that cannot be read: "FILE:LINE: what is wrong".
class TsplibError : public InputError {
 public:
  explicit TsplibError(const std::string& message) : InputError(message) {}
};

/// A TSPLIB (TYPE TSP) or GTSP-LIB (TYPE GTSP) instance. Tours are closed.
struct TsplibInstance {
  std::string name;
  /// problem.cost(i, j) is the weight between 0-based nodes i and j. It reads
  /// its own shared copy of the file's weights (EXPLICIT) or coordinates
  /// (EUC_2D), so the instance can be copied or destroyed while copies of
  /// `problem` live on.
  TourProblem problem;
  /// The OPTIMUM or BEST_KNOWN header value; otherwise the optimum reported in
  /// the literature for the GTSP-LIB instances in ../shared/gtsplib (by NAME).
  std::optional<double> reported_optimum;
};

/// Reads a TSPLIB file: EDGE_WEIGHT_TYPE EUC_2D (weights rounded to the nearest
/// integer as TSPLIB defines) or EXPLICIT with EDGE_WEIGHT_FORMAT FULL_MATRIX,
/// UPPER_ROW, LOWER_ROW, UPPER_DIAG_ROW or LOWER_DIAG_ROW; GTSP_SETS with a
/// GTSP_SET_SECTION of lines `set-id node... -1` (1-based ids). Throws
/// TsplibError "FILE:LINE: what is wrong" for unreadable, unsupported or
/// malformed files.
TsplibInstance readTsplib(const std::filesystem::path& file);

}  // namespace surfscout
