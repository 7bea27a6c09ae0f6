#pragma once
// TourSolver: orders nodes into a minimum-cost tour (TSP) or picks exactly one
// node per cluster and orders them (GTSP).
//
// Lifecycle: construct(params) -> setup(rng) -> solve()*.
// Contract: the result visits every cluster exactly once (TSP: each node is its
// own cluster), begins at `start` and ends at `end` when they are set; for
// closed tours the return edge is included in the cost. When the wall-clock
// budget runs out the best tour so far is returned with kTimeout.
// Warm starts: a problem may carry a tour to improve on (initial_order, e.g.
// the previous solve's tour of a problem whose costs changed a little); the
// result is then never costlier than it, also when the budget runs out, and
// local-search solvers start from it.
// Moving nodes: a problem may carry a ViewRefinement, which lets a solver move
// the visited configurations within their constraints (see below); solvers
// that do not refine ignore it and their results carry no `refined`.
// Thread safety: one solve() at a time per instance.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "surfscout/sdk/random.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

/// The nodes of a TourProblem as robot configurations that may move: a node
/// stands for "visit something (a surface cluster, say) from a configuration
/// meeting its constraints", and configurations[i] is the one cost() was
/// computed for. A refining solver keeps the order it found and moves the
/// visited configurations, except a fixed start or end, to shorten the tour.
/// Positions move; the caller picks the yaw, because a view's yaw follows from
/// where it is (it faces its target) and the tour cost does not depend on it.
///
/// Contract: `place` and `travel` are deterministic, may be called many times
/// (each is a collision or visibility check for typical callers) from the
/// solving thread, and must stay valid for the solve. The cost of a leg whose
/// ends both kept their configuration is cost(i, j); a leg with a moved end
/// costs travel(a, b), in cost()'s unit, +infinity when it cannot be flown
/// (e.g. the straight segment is blocked: travel need not search detours). A
/// refining solver only returns configurations that `place` produced and legs
/// with finite travel, and never a tour costing more than its unrefined one.
struct ViewRefinement {
  /// configurations[i]: node i's configuration; size num_nodes.
  std::vector<Pose4> configurations;
  /// The configuration that visits node `node` with the body at p_W (the
  /// caller chooses its yaw), or nullopt when no configuration there meets the
  /// node's constraints (e.g. sensor range, incidence angle, line of sight,
  /// free space, search region).
  std::function<std::optional<Pose4>(int node, const Vec3& p_W)> place;
  /// Cost of flying from a to b.
  std::function<double(const Pose4& a, const Pose4& b)> travel;
};

struct TourProblem {
  int num_nodes = 0;
  /// cost(i, j) >= 0; called many times: cache expensive costs behind it.
  std::function<double(int, int)> cost;
  /// GTSP clusters (disjoint, covering all nodes). Empty: plain TSP.
  std::vector<std::vector<int>> clusters;
  std::optional<int> start;  // fixed first node
  std::optional<int> end;    // fixed last node (open path)
  bool closed = false;       // return to the first node
  /// A valid tour of this problem (checkTour) to improve on; empty: none. The
  /// result costs no more than it (tourCost; up to improvementTolerance per
  /// accepted move); an invalid one makes the problem ill-formed (kInvalid).
  std::vector<int> initial_order;
  /// Lets refining solvers move the configurations; ignored by the others.
  std::optional<ViewRefinement> refinement;
};

enum class TourStatus { kOptimal, kSolved, kTimeout, kInvalid };
const char* toString(TourStatus status);

struct TourResult {
  TourStatus status = TourStatus::kInvalid;
  std::string message;
  std::vector<int> order;  // node indices, in visiting order
  /// tourCost(problem, order) when `refined` is empty; otherwise the refined
  /// tour's cost (legs with a moved end at their travel() cost).
  double cost = 0;
  /// Set by refining solvers when the problem has a refinement, empty
  /// otherwise: refined[k] is where node order[k] is visited (its original
  /// configuration when it did not move).
  std::vector<Pose4> refined;
};

class TourSolver {
 public:
  static constexpr const char* kInterfaceName = "tour_solver";
  virtual ~TourSolver() = default;

  virtual void setup(const Rng& rng) = 0;
  virtual TourResult solve(const TourProblem& problem, double budget_s) = 0;
};

}  // namespace surfscout
