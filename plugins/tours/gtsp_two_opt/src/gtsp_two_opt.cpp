// `gtsp_two_opt`: GTSP tours (one node per cluster; open or closed; optional
// fixed start and end node) after Hu & Raidl (2008). A tour is a cluster order
// plus a node per cluster. For a fixed order the best nodes are a shortest path
// through the layered graph of the clusters ("cluster optimisation"). The
// generalised 2-opt neighbourhood evaluates a reversal of slots [i, j] of the
// order with every node re-chosen: a shortest path from the labels of the
// unchanged prefix, back through the reversed segment, to the labels of the
// unchanged suffix, O((j - i) s^2) for clusters of s nodes. Two lower bounds,
// kept up to date in O(s^2) as the segment grows, skip almost every reversal
// unevaluated, and don't-look bits confine the search after a kick to where
// the tour changed. Or-opt moves of 1-3 clusters (a single cluster re-choosing
// its node) follow, then iterated local search: kicks of the best tour, each
// followed by the descent, `max_restarts` times or until the budget runs out.
// A problem's initial tour replaces the nearest-neighbour construction and
// gets `warm_start_restarts` kicks.
// A plain TSP is the case of singleton clusters. Costs may be asymmetric.
//
// Files: gtsp_frame.* (the problem as a cycle of slots), gtsp_search.* (the
// search loop and cluster optimisation), gtsp_moves.cpp (2-opt and Or-opt);
// this file is the plugin adapter.
#include <memory>
#include <string>
#include <utility>

#include "gtsp_frame.hpp"
#include "gtsp_search.hpp"
#include "surfscout/sdk/interfaces/tour_solver.hpp"
#include "surfscout/sdk/lifecycle.hpp"
#include "surfscout/sdk/plugin_api.hpp"
#include "surfscout/sdk/tour.hpp"

namespace surfscout::gtsp_two_opt {
namespace {

/// At most this many movable clusters: every order is tried (kOptimal).
constexpr int kMaxFreeForEnumeration = 3;

class GtspTwoOptSolver final : public TourSolver {
 public:
  explicit GtspTwoOptSolver(const ParamSet& params)
      : lifecycle_("gtsp_two_opt"),
        max_restarts_(params.getInt("max_restarts")),
        warm_start_restarts_(params.getInt("warm_start_restarts")),
        rng_(0) {}

  void setup(const Rng& rng) override {
    lifecycle_.requireNotSetUp("setup");
    rng_ = rng;
    lifecycle_.markSetUp();
  }

  TourResult solve(const TourProblem& problem, double budget_s) override {
    lifecycle_.requireSetUp("solve");
    TourBudget budget(budget_s);
    TourResult result;
    if (auto error = checkProblem(problem)) return invalid(*error);
    if (problem.num_nodes == 0) {
      result.status = TourStatus::kOptimal;
      return result;
    }
    std::string error;
    auto weights = cacheCosts(problem, error);
    if (!weights) return invalid(error);
    const Frame frame(problem, std::move(*weights));
    Search search(frame, budget);

    Tour best;
    if (frame.numFree() <= kMaxFreeForEnumeration) {
      best = search.enumerate();
      result.status = TourStatus::kOptimal;
    } else {
      // Each solve replays the same stream: same seed and problem, same tour.
      Rng rng = rng_;
      const bool warm = !problem.initial_order.empty();
      best = warm ? frame.tour(problem.initial_order) : search.construct();
      search.descend(best, true);
      const long long max_restarts = warm ? warm_start_restarts_ : max_restarts_;
      long long restarts = 0;
      for (; restarts < max_restarts && !budget.expired(); ++restarts) {
        Tour t = best;
        search.kick(t, rng);
        search.descend(t, false);
        // Equal costs are accepted so the search can drift along plateaus.
        if (t.cost <= best.cost + improvementTolerance(best.cost)) best = std::move(t);
      }
      // Don't-look bits may leave moves untried: end in a true local optimum.
      if (restarts > 0) search.descend(best, true);
      if (budget.hasExpired()) {
        result.status = TourStatus::kTimeout;
        result.message = "wall-clock budget of " + std::to_string(budget_s) + " s ran out after " +
                         std::to_string(restarts) + " of " + std::to_string(max_restarts) +
                         " restarts";
      } else {
        result.status = TourStatus::kSolved;
      }
    }
    result.order = frame.order(best.sel);
    TourProblem cached = problem;
    cached.cost = [&frame](int i, int j) { return frame.cost(i, j); };
    result.cost = tourCost(cached, result.order);
    return result;
  }

 private:
  static TourResult invalid(std::string message) {
    TourResult result;
    result.status = TourStatus::kInvalid;
    result.message = std::move(message);
    return result;
  }

  Lifecycle lifecycle_;
  long long max_restarts_;
  long long warm_start_restarts_;
  Rng rng_;
};

}  // namespace
}  // namespace surfscout::gtsp_two_opt

SURFSCOUT_PLUGIN(registry) {
  surfscout::ParamSpecs specs;
  specs
      .integer("max_restarts", 200, 0, 1e7, "",
               "Double-bridge kicks of the best tour, each followed by the descent (0: one "
               "descent from the nearest-neighbour tour)")
      .integer("warm_start_restarts", 20, 0, 1e7, "",
               "Kicks instead of max_restarts when the problem carries an initial tour: it is "
               "the local optimum of a problem that changed little, so fewer are needed");
  registry.add<surfscout::TourSolver>(
      "gtsp_two_opt",
      "GTSP and TSP (open or closed, fixed start/end): generalised 2-opt with optimal node "
      "choice per cluster order (Hu & Raidl 2008), Or-opt, iterated local search",
      specs, [](const surfscout::ParamSet& p) {
        return std::make_unique<surfscout::gtsp_two_opt::GtspTwoOptSolver>(p);
      });
}
