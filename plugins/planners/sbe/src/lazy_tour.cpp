#include "lazy_tour.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "surfscout/sdk/tour.hpp"

namespace surfscout {
namespace {

/// The refinement of a planSurfaceTour problem whose node n is PathCost node
/// node_ids[n] from sample set node_sets[n]; -1 marks q_curr and q_goal, the
/// problem's fixed ends, which never move. Borrows constraints and path_cost.
ViewRefinement coverRefinement(const CoverConstraints& constraints, const Pose4& q_curr,
                               const Pose4& q_goal, const PathCost& path_cost,
                               const std::vector<int>& node_ids, std::vector<int> node_sets) {
  ViewRefinement refinement;
  for (int id : node_ids) refinement.configurations.push_back(path_cost.node(id));
  refinement.place = [&constraints, &path_cost, q_curr, q_goal, node_sets = std::move(node_sets)](
                         int node, const Vec3& p_W) -> std::optional<Pose4> {
    const int set = node_sets.at(node);
    if (set < 0) return std::nullopt;
    return coverView(p_W, constraints.clusters[set], constraints.options, path_cost.map(),
                     path_cost.checker(), constraints.sensor, q_curr, q_goal,
                     constraints.r_search_W);
  };
  refinement.travel = [&checker = path_cost.checker()](const Pose4& a, const Pose4& b) {
    return checker.isSegmentFree(a, b, UnknownPolicy::kBlocked) ? (b.p_W - a.p_W).norm() : kInf;
  };
  return refinement;
}

/// The PathCost nodes along a refined tour (moved configurations are added as
/// new nodes), or empty when the solver broke the contract: an invalid tour,
/// `refined` not aligned with `order`, or a fixed end moved.
std::vector<int> refinedRoute(const TourProblem& problem, const TourResult& result,
                              PathCost& path_cost, const std::vector<int>& node_ids) {
  if (result.status == TourStatus::kInvalid || result.refined.size() != result.order.size() ||
      checkTour(problem, result.order)) {
    return {};
  }
  std::vector<int> route;
  for (std::size_t k = 0; k < result.order.size(); ++k) {
    const int node = result.order[k];
    const Pose4& original = path_cost.node(node_ids[node]);
    const Pose4& q = result.refined[k];
    if (q.p_W == original.p_W && q.yaw_rad == original.yaw_rad) {
      route.push_back(node_ids[node]);
    } else if (node == problem.start || node == problem.end) {
      return {};
    } else {
      route.push_back(path_cost.addNode(q));
    }
  }
  return route;
}

/// The exact cost of a pair already evaluated, else the straight distance (a
/// lower bound): what the solver sees.
double estimatedCost(const PathCost& path_cost, int u, int v) {
  if (const auto known = path_cost.cachedCost(u, v)) return *known;
  return (path_cost.node(v).p_W - path_cost.node(u).p_W).norm();
}

/// Sum of the exact leg costs along `route` (PathCost nodes).
double routeCost(const std::vector<int>& route, PathCost& path_cost) {
  double cost_m = 0;
  for (std::size_t k = 1; k < route.size(); ++k) cost_m += path_cost.cost(route[k - 1], route[k]);
  return cost_m;
}

/// The lazy solve shared by planSurfaceTour (one set per cluster, GTSP) and
/// orderViews (one set per view, plain TSP so TSP-only solvers work too), as
/// planSurfaceTour documents: rounds of solving on estimated costs and
/// evaluating the tour's legs exactly. One object per call.
class LazyTourSolve {
 public:
  LazyTourSolve(const Pose4& q_curr, const Pose4& q_goal,
                const std::vector<std::vector<Pose4>>& sets, bool clustered,
                const CoverConstraints* constraints, TourSolver& solver, PathCost& path_cost,
                double budget_s);

  InspectionTour solve();

 private:
  using Clock = std::chrono::steady_clock;
  /// The problem of one round over the candidates still in: node n is
  /// candidate active[n]; cluster_of_set[k] is set k's cluster, -1 when all of
  /// its candidates left.
  struct Round {
    std::vector<int> active{0, 1};
    std::vector<std::vector<int>> clusters{{0}, {1}};
    std::vector<int> cluster_of_set;
  };
  struct Legs {
    bool learned = false;       // an estimated leg turned out longer
    std::vector<int> stranded;  // candidates on legs with no path
  };
  /// A tour as PathCost nodes and the input set of each visited node.
  struct Route {
    std::vector<int> nodes;
    std::vector<int> sources;
  };

  double remainingS() const;
  Round nextRound() const;
  TourProblem roundProblem(const Round& round) const;
  /// The previous round's tour as nodes of `round`, which differs from it only
  /// in what was learned: the solver's start. Empty for the first round and
  /// when one of its candidates left the problem.
  std::vector<int> warmStart(const Round& round) const;
  /// Evaluates the legs of the solver's `order` exactly.
  Legs evaluateLegs(const Round& round, const std::vector<int>& order);
  /// Removes the stranded candidates cut off from q_curr or q_goal; true when
  /// any was.
  bool pruneStranded(const std::vector<int>& stranded);
  Route routeOf(const Round& round, const std::vector<int>& order) const;
  /// The refinement solve with CoverConstraints: the refined route replaces
  /// `route` when every leg has a path and it is not longer.
  void refine(TourProblem& problem, const Round& round, Route& route, InspectionTour& tour);
  /// Fills the waypoints, views and cost of `tour` along `route`.
  void expand(const Route& route, InspectionTour& tour);

  const Clock::time_point deadline_;
  const Pose4& q_curr_;
  const Pose4& q_goal_;
  const std::vector<std::vector<Pose4>>& sets_;
  bool clustered_;
  const CoverConstraints* constraints_;
  TourSolver& solver_;
  PathCost& path_cost_;
  // Candidates: [0] = q_curr, [1] = q_goal, then every configuration.
  std::vector<int> ids_;            // as PathCost nodes
  std::vector<int> set_of_;         // the input set of each, -1 for q_curr and q_goal
  std::vector<bool> removed_;       // left the problem: cut off from q_curr or q_goal
  std::vector<int> previous_tour_;  // the last round's tour, as candidates
};

LazyTourSolve::LazyTourSolve(const Pose4& q_curr, const Pose4& q_goal,
                             const std::vector<std::vector<Pose4>>& sets, bool clustered,
                             const CoverConstraints* constraints, TourSolver& solver,
                             PathCost& path_cost, double budget_s)
    : deadline_(Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(std::max(0.0, budget_s)))),
      q_curr_(q_curr),
      q_goal_(q_goal),
      sets_(sets),
      clustered_(clustered),
      constraints_(constraints),
      solver_(solver),
      path_cost_(path_cost),
      ids_{path_cost.addNode(q_curr), path_cost.addNode(q_goal)},
      set_of_{-1, -1} {
  for (std::size_t k = 0; k < sets.size(); ++k) {
    for (const Pose4& q : sets[k]) {
      ids_.push_back(path_cost.addNode(q));
      set_of_.push_back(static_cast<int>(k));
    }
  }
  removed_.assign(ids_.size(), false);
}

double LazyTourSolve::remainingS() const {
  return std::max(0.0, std::chrono::duration<double>(deadline_ - Clock::now()).count());
}

InspectionTour LazyTourSolve::solve() {
  InspectionTour tour;
  for (int number = 1;; ++number) {
    tour.rounds = number;
    const Round current = nextRound();
    TourProblem problem = roundProblem(current);
    problem.initial_order = warmStart(current);
    const TourResult result = solver_.solve(problem, remainingS());
    if (result.status == TourStatus::kInvalid) {
      tour.message = "tour solver: " + result.message;
      return tour;
    }
    previous_tour_.clear();
    for (int n : result.order) previous_tour_.push_back(current.active[n]);

    // Evaluate the legs exactly; a leg that was only estimated may be longer.
    const Legs legs = evaluateLegs(current, result.order);
    const bool time_left = remainingS() > 0 && number < kMaxLazyTourRounds;
    if (legs.learned && time_left) continue;
    if (!legs.stranded.empty()) {
      // Configurations on pathless legs that are cut off from q_curr or q_goal
      // leave the problem; if none is, q_goal itself is out of reach.
      const bool pruned = pruneStranded(legs.stranded);
      if (pruned && time_left) continue;
      tour.message = pruned
                         ? "ran out of time while removing unreachable configurations"
                         : "every tour needs a leg with no path (is q_goal reachable from q_curr?)";
      return tour;
    }

    tour.status = legs.learned ? TourStatus::kTimeout : result.status;
    tour.message = result.message;
    Route route = routeOf(current, result.order);
    problem.initial_order = result.order;
    if (constraints_ && !legs.learned && remainingS() > 0) refine(problem, current, route, tour);
    expand(route, tour);
    for (std::size_t k = 0; k < sets_.size(); ++k) {
      if (current.cluster_of_set[k] < 0) tour.dropped.push_back(static_cast<int>(k));
    }
    return tour;
  }
}

LazyTourSolve::Round LazyTourSolve::nextRound() const {
  Round round;
  round.cluster_of_set.assign(sets_.size(), -1);
  for (std::size_t c = 2; c < ids_.size(); ++c) {
    if (removed_[c]) continue;
    const int node = static_cast<int>(round.active.size());
    round.active.push_back(static_cast<int>(c));
    int& cluster = round.cluster_of_set[set_of_[c]];
    if (cluster < 0) {
      cluster = static_cast<int>(round.clusters.size());
      round.clusters.emplace_back();
    }
    round.clusters[cluster].push_back(node);
  }
  return round;
}

TourProblem LazyTourSolve::roundProblem(const Round& round) const {
  TourProblem problem;
  problem.num_nodes = static_cast<int>(round.active.size());
  problem.cost = [&path_cost = path_cost_, &ids = ids_, &active = round.active](int a, int b) {
    const double c = estimatedCost(path_cost, ids[active[a]], ids[active[b]]);
    return std::isfinite(c) ? c : kUnreachableEdgeCostM;
  };
  if (clustered_) problem.clusters = round.clusters;
  problem.start = 0;
  problem.end = 1;
  return problem;
}

std::vector<int> LazyTourSolve::warmStart(const Round& round) const {
  std::vector<int> node_of(ids_.size(), -1);
  for (std::size_t n = 0; n < round.active.size(); ++n)
    node_of[round.active[n]] = static_cast<int>(n);
  std::vector<int> order;
  for (int c : previous_tour_) {
    if (node_of[c] < 0) return {};
    order.push_back(node_of[c]);
  }
  return order;
}

LazyTourSolve::Legs LazyTourSolve::evaluateLegs(const Round& round, const std::vector<int>& order) {
  Legs legs;
  for (std::size_t k = 1; k < order.size(); ++k) {
    const int u = round.active[order[k - 1]];
    const int v = round.active[order[k]];
    const bool known = path_cost_.cachedCost(ids_[u], ids_[v]).has_value();
    const double exact = path_cost_.cost(ids_[u], ids_[v]);
    if (!known && exact > (path_cost_.node(ids_[v]).p_W - path_cost_.node(ids_[u]).p_W).norm()) {
      legs.learned = true;
    }
    if (!std::isfinite(exact)) {
      legs.stranded.push_back(u);
      legs.stranded.push_back(v);
    }
  }
  return legs;
}

bool LazyTourSolve::pruneStranded(const std::vector<int>& stranded) {
  bool pruned = false;
  for (int c : stranded) {
    if (c < 2 || removed_[c]) continue;
    if (!std::isfinite(path_cost_.cost(ids_[0], ids_[c])) ||
        !std::isfinite(path_cost_.cost(ids_[c], ids_[1]))) {
      removed_[c] = true;
      pruned = true;
    }
  }
  return pruned;
}

LazyTourSolve::Route LazyTourSolve::routeOf(const Round& round,
                                            const std::vector<int>& order) const {
  Route route;
  for (int n : order) {
    route.nodes.push_back(ids_[round.active[n]]);
    route.sources.push_back(set_of_[round.active[n]]);
  }
  return route;
}

void LazyTourSolve::refine(TourProblem& problem, const Round& round, Route& route,
                           InspectionTour& tour) {
  std::vector<int> node_ids;
  std::vector<int> node_sets;
  for (int c : round.active) {
    node_ids.push_back(ids_[c]);
    node_sets.push_back(set_of_[c]);
  }
  problem.refinement =
      coverRefinement(*constraints_, q_curr_, q_goal_, path_cost_, node_ids, std::move(node_sets));
  const TourResult refined = solver_.solve(problem, remainingS());
  if (refined.refined.empty()) return;
  const double unrefined_m = routeCost(route.nodes, path_cost_);
  std::vector<int> refined_route = refinedRoute(problem, refined, path_cost_, node_ids);
  const double refined_m = refined_route.empty() ? kInf : routeCost(refined_route, path_cost_);
  std::ostringstream note;
  if (refined_m <= unrefined_m) {
    route.nodes = std::move(refined_route);
    route.sources.clear();
    for (int n : refined.order) route.sources.push_back(set_of_[round.active[n]]);
    tour.status = refined.status;
    note << refined.message;
  } else {
    note << "refined tour rejected (" << refined_m << " m with paths, unrefined " << unrefined_m
         << " m): " << refined.message;
  }
  tour.message = note.str();
}

void LazyTourSolve::expand(const Route& route, InspectionTour& tour) {
  tour.waypoints.push_back(q_curr_);
  for (std::size_t k = 1; k < route.nodes.size(); ++k) {
    const std::vector<Pose4> leg = path_cost_.path(route.nodes[k - 1], route.nodes[k]);
    tour.waypoints.insert(tour.waypoints.end(), leg.begin() + 1, leg.end());
    tour.cost_m += path_cost_.cost(route.nodes[k - 1], route.nodes[k]);
    if (k + 1 < route.nodes.size()) {
      tour.views.push_back(path_cost_.node(route.nodes[k]));
      tour.view_sources.push_back(route.sources[k]);
    }
  }
}

}  // namespace

InspectionTour planSurfaceTour(const Pose4& q_curr, const Pose4& q_goal,
                               const std::vector<std::vector<Pose4>>& samples_per_cluster,
                               TourSolver& solver, PathCost& path_cost, double budget_s) {
  return LazyTourSolve(q_curr, q_goal, samples_per_cluster, true, nullptr, solver, path_cost,
                       budget_s)
      .solve();
}

InspectionTour planSurfaceTour(const Pose4& q_curr, const Pose4& q_goal,
                               const std::vector<std::vector<Pose4>>& samples_per_cluster,
                               const CoverConstraints& constraints, TourSolver& solver,
                               PathCost& path_cost, double budget_s) {
  if (constraints.clusters.size() != samples_per_cluster.size()) {
    throw std::invalid_argument("planSurfaceTour: CoverConstraints::clusters has " +
                                std::to_string(constraints.clusters.size()) + " clusters for " +
                                std::to_string(samples_per_cluster.size()) +
                                " sample sets; there must be one per set");
  }
  return LazyTourSolve(q_curr, q_goal, samples_per_cluster, true, &constraints, solver, path_cost,
                       budget_s)
      .solve();
}

InspectionTour orderViews(const Pose4& q_curr, const Pose4& q_goal, const std::vector<Pose4>& views,
                          TourSolver& solver, PathCost& path_cost, double budget_s) {
  std::vector<std::vector<Pose4>> sets;
  sets.reserve(views.size());
  for (const Pose4& q : views) sets.push_back({q});
  return LazyTourSolve(q_curr, q_goal, sets, false, nullptr, solver, path_cost, budget_s).solve();
}

}  // namespace surfscout
