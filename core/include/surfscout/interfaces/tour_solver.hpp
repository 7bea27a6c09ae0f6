#pragma once
// TourSolver: orders nodes into a minimum-cost tour (TSP) or picks exactly one
// node per cluster and orders them (GTSP).
//
// Lifecycle: construct(params) -> setup(rng) -> solve()*.
// Contract: the result visits every cluster exactly once (TSP: each node is its
// own cluster), begins at `start` and ends at `end` when they are set; for
// closed tours the return edge is included in the cost. When the wall-clock
// budget runs out the best tour so far is returned with kTimeout.
// Thread safety: one solve() at a time per instance.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "surfscout/random.hpp"

namespace surfscout {

struct TourProblem {
  int num_nodes = 0;
  /// cost(i, j) >= 0; called many times: cache expensive costs behind it.
  std::function<double(int, int)> cost;
  /// GTSP clusters (disjoint, covering all nodes). Empty: plain TSP.
  std::vector<std::vector<int>> clusters;
  std::optional<int> start;  // fixed first node
  std::optional<int> end;    // fixed last node (open path)
  bool closed = false;       // return to the first node
};

enum class TourStatus { kOptimal, kSolved, kTimeout, kInvalid };
const char* toString(TourStatus status);

struct TourResult {
  TourStatus status = TourStatus::kInvalid;
  std::string message;
  std::vector<int> order;  // node indices, in visiting order
  double cost = 0;
};

class TourSolver {
 public:
  static constexpr const char* kInterfaceName = "tour_solver";
  virtual ~TourSolver() = default;

  virtual void setup(const Rng& rng) = 0;
  virtual TourResult solve(const TourProblem& problem, double budget_s) = 0;
};

}  // namespace surfscout
