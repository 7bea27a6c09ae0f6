#pragma once
// The tours of the local inspection path (Song & Jo 2018, IV.D): the GTSP
// through one view of each surface cluster (step 3) and the TSP ordering the
// surface and frontier views (step 5), both from q_curr to q_goal with travel
// costs from PathCost. The costs are evaluated lazily, since a search per
// blocked pair of hundreds of samples is far too slow: only the legs a
// solver's tour uses are searched (planSurfaceTour says how).
//
// Frames: W, metres. Ownership: inputs are borrowed for the call. Reentrant as
// long as the map and checker are not written meanwhile; the PathCost passed
// in is not thread safe.

#include <string>
#include <vector>

#include "clustering.hpp"
#include "dual_sampling.hpp"
#include "path_cost.hpp"
#include "surfscout/sdk/interfaces/tour_solver.hpp"
#include "surfscout/sdk/sensor_model.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

/// Cost used in tour problems for an unreachable pair, so that solvers work on
/// finite numbers; a tour that still needs such an edge is reported kInvalid.
inline constexpr double kUnreachableEdgeCostM = 1e6;

struct InspectionTour {
  TourStatus status = TourStatus::kInvalid;
  std::string message;
  /// The path to fly: first q_curr, last q_goal, A* detours expanded, so
  /// consecutive waypoints are free straight segments. Empty when kInvalid.
  std::vector<Pose4> waypoints;
  /// The visited configurations in order, without q_curr and q_goal.
  std::vector<Pose4> views;
  /// views[k] is a configuration of input set view_sources[k] (a cluster's
  /// sample set for planSurfaceTour, a view for orderViews).
  std::vector<int> view_sources;
  /// Input sets left out because none of their configurations has a path from
  /// q_curr and a path to q_goal.
  std::vector<int> dropped;
  double cost_m = 0;  // length of `waypoints`
  int rounds = 0;     // solve-and-evaluate rounds it took (each a whole solve)
};

/// Solve-and-evaluate rounds of planSurfaceTour and orderViews at most.
inline constexpr int kMaxLazyTourRounds = 32;

/// IV.D step 3: the GTSP visiting one sample of each cluster's set, from
/// q_curr (fixed start) to q_goal (fixed end), costs from `path_cost` (which
/// gets every configuration as a node). The solver must accept clusters
/// (e.g. gtsp_two_opt).
///
/// Costs are evaluated lazily, because an A* per blocked pair of hundreds of
/// samples is far too slow: the solver sees the exact cost of pairs already
/// evaluated and the straight-line distance (a lower bound) for the others;
/// the legs of its tour are then evaluated exactly and the problem re-solved,
/// from that tour (TourProblem::initial_order), until the tour's legs were all
/// exact before solving (it is then as good as
/// a solve on the full matrix would find, since every other tour only looked
/// cheaper). A tour leg with no path makes its samples that cannot be reached
/// from q_curr or cannot reach q_goal leave the problem; a set left empty is
/// reported in `dropped`. At most kMaxLazyTourRounds rounds are solved, so
/// the result does not depend on the machine's speed; budget_s (wall clock)
/// is a safety limit on the whole call (solves and evaluations), and running
/// out of either returns the last tour, exactly costed, with kTimeout. Only
/// the wall-clock limit makes a result depend on the machine. kInvalid (with a message) when q_goal
/// is unreachable or the solver fails.
InspectionTour planSurfaceTour(const Pose4& q_curr, const Pose4& q_goal,
                               const std::vector<std::vector<Pose4>>& samples_per_cluster,
                               TourSolver& solver, PathCost& path_cost, double budget_s);

/// What the views of planSurfaceTour's sample sets must satisfy, so that a
/// solver may move them (TourProblem::refinement, e.g. `nlopt_refined`): a
/// view of set k is any configuration coverView accepts for clusters[k] with
/// these options, the PathCost's map and checker, q_curr and q_goal.
struct CoverConstraints {
  std::vector<SurfaceCluster> clusters;  // one per sample set, in the same order
  DualSamplingOptions options;
  SensorModel sensor;
  Aabb r_search_W;
};

/// planSurfaceTour that lets the solver move the views within `constraints`.
/// Once the lazy rounds have settled the tour, the problem is solved once more
/// with a ViewRefinement: `place` is coverView for the node's cluster, `travel`
/// the straight length when isSegmentFree (UnknownPolicy::kBlocked), +infinity
/// otherwise. When the solver returns refined configurations, they become the
/// views; their legs are costed with path_cost (which gets them as nodes) and
/// the refined tour is kept only when every leg has a path and it is not
/// longer. A solver that does not refine gives the plain tour at the price of
/// that one more solve. Throws std::invalid_argument when constraints.clusters
/// and samples_per_cluster differ in size.
InspectionTour planSurfaceTour(const Pose4& q_curr, const Pose4& q_goal,
                               const std::vector<std::vector<Pose4>>& samples_per_cluster,
                               const CoverConstraints& constraints, TourSolver& solver,
                               PathCost& path_cost, double budget_s);

/// IV.D step 5 ordering: the open TSP path through every view from q_curr to
/// q_goal (both fixed), costs from `path_cost`, evaluated lazily as in
/// planSurfaceTour; views with no path from q_curr or to q_goal are dropped.
/// A plain TSP, so any TourSolver works.
InspectionTour orderViews(const Pose4& q_curr, const Pose4& q_goal, const std::vector<Pose4>& views,
                          TourSolver& solver, PathCost& path_cost, double budget_s);

}  // namespace surfscout
