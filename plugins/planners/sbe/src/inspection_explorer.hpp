#pragma once
// The online-inspection exploration loop shared by `sbe` (Song & Jo 2018,
// Algorithm 1) and `online_insp` (Song & Jo 2017, SBE without the surface part
// and without sector ordering): pick a goal configuration by the RRT gain of
// IV.B, then fly a local inspection path towards it (Algorithm 2), replanned
// whenever more than θ_front new frontier cells appeared.
//
// The local path is built from the toolkit of this folder, through the core
// interfaces (VolumetricMap, CollisionChecker, TourSolver, SensorModel) alone:
//   surface part   clusterSurfacePoints -> sampleCoverRegion (dual sampling)
//                  -> planSurfaceTour (GTSP)
//   frontier part  dropCoveredFrontiers -> primalSampleCover (streaming set
//                  cover) -> orderViews (TSP) -> shortenPath (Englot & Hover)
// docs/inspection.md lists the parameters and the approximations.
//
// plan() hands out one waypoint of the current local path per call, so the
// run loop integrates the measurements of every leg before the planner decides
// whether to replan. The member functions are defined by topic: the lifecycle
// and plan() in inspection_explorer.cpp, the goal search in explorer_goals.cpp,
// the inspection targets in explorer_targets.cpp, the local path in
// explorer_replan.cpp, the headings between its views in explorer_headings.cpp.
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "clustering.hpp"
#include "explorer_params.hpp"
#include "path_cost.hpp"
#include "sectors.hpp"
#include "surface_region.hpp"
#include "surfscout/sdk/interfaces/planner.hpp"
#include "surfscout/sdk/interfaces/sampler.hpp"
#include "surfscout/sdk/interfaces/surface_analyzer.hpp"
#include "surfscout/sdk/interfaces/tour_solver.hpp"
#include "surfscout/sdk/lifecycle.hpp"
#include "surfscout/sdk/params.hpp"
#include "surfscout/sdk/timing.hpp"

namespace surfscout {

class InspectionExplorer final : public Planner {
 public:
  InspectionExplorer(std::string name, const ParamSet& params, bool with_sectors,
                     bool with_surface);

  void setup(const PlannerContext& context) override;
  PlanResult plan(const Pose4& q_curr) override;
  std::map<std::string, double> moduleCpuTimes() const override { return cpu_s_; }
  std::map<std::string, double> statistics() const override;
  /// The sectors (IV.A) as boxes named "sectors", when sector ordering is on.
  PlannerOverlays overlays() const override;

 private:
  enum class GoalOutcome { kFound, kRetry, kDone };
  // PlanResult::mode of the waypoints: what the robot flies them for.
  static constexpr const char* kGoalFlight = "goal_flight";
  static constexpr const char* kRelocation = "relocation";
  static constexpr const char* kSurfaceTour = "surface_tour";
  static constexpr const char* kFrontierViews = "frontier_views";
  struct Goal {
    Pose4 q;
    const char* mode = kGoalFlight;       // kGoalFlight or kRelocation
    Aabb r_search_W;                      // where targets are looked for and samples may lie
    int next_sector = -1;                 // s_next, -1 in global mode
    std::string reason;                   // how it was chosen, for the log and messages
    std::vector<Vec3> surface_targets_W;  // low-confidence clusters its gain counted
    std::vector<Pose4> branch;            // tree path from where it was chosen; empty if none
  };
  struct GoalSearch {
    std::optional<Goal> goal;  // none: nothing in the region is worth flying to
    bool stuck = false;        // the tree could not grow from q_curr at all
    std::string message;
  };
  /// The sector order of a goal choice (IV.A): the unvisited sectors from the
  /// current one, with the metric closure of the sector graph.
  struct SectorPlan {
    int current = -1;  // the sector holding q_curr, -1 outside every sector
    std::vector<int> order;
    std::vector<std::vector<double>> distances;
  };
  /// What the gain of a goal candidate (Eq. 1) is measured in.
  struct GainQuery {
    Aabb region_W;
    std::optional<Vec3> toward_W;      // the next sector's vertex: D_E is the distance to it
    double min_gain_m3 = 0;            // candidates that see less are not worth flying to
    std::vector<std::size_t> targets;  // goal_clusters_ inside region_W
  };
  struct GoalCandidate {
    Pose4 q;
    double score = 0;
    bool in_tree = true;  // else a dual sample: reachability still unchecked
    std::vector<std::size_t> seen;
    std::size_t node = 0;  // its tree node, when in_tree
  };
  /// The surface part of a local path (Algorithm 2, lines 1-4): the clusters
  /// its views cover (one per view), the views and the tour through them.
  struct SurfacePart {
    std::vector<SurfaceCluster> clusters;
    std::vector<Pose4> views;
    std::vector<Pose4> path;
  };
  /// The frontier part (Algorithm 2, lines 5-6) before the tour: the frontier
  /// cells, the points of them no surface view sees, and their primal views.
  struct FrontierPart {
    std::vector<Vec3> cells;
    std::vector<Vec3> frontiers;
    std::vector<Pose4> views;
  };
  /// A waypoint of the local path with what it is flown for: a view's own
  /// mode, and the mode of the next view (or the goal) on the way to it.
  struct Waypoint {
    Pose4 q;
    const char* mode = kGoalFlight;
    bool view = false;  // a surface or frontier view, whose yaw is what it sees by
  };

  // Goals (explorer_goals.cpp).
  GoalOutcome chooseGoal(const Pose4& q_curr, std::string& message);
  /// Sets goal_ to a goal towards the first sector of the order that has one;
  /// false (with the sampler's message) when the tree cannot grow at all.
  bool sectorGoal(const Pose4& q_curr, std::string& stuck_message);
  SectorPlan planSectors(const Pose4& q_curr);
  GoalSearch goalInRegion(const Pose4& q_curr, const Aabb& gain_region_W,
                          const std::optional<Vec3>& toward_W, double min_gain_m3);
  /// Appends the candidate q, reached over distance_m, to `out` with its score
  /// (Eq. 1), unless it sees less than query.min_gain_m3.
  void scoreCandidate(const Pose4& q, double distance_m, bool in_tree, const GainQuery& query,
                      std::vector<GoalCandidate>& out) const;
  /// Scored views of the nearest low-confidence clusters of the query.
  std::vector<GoalCandidate> surfaceGoalCandidates(const Pose4& q_curr, const GainQuery& query);
  Goal goalOf(const GoalCandidate& candidate, const SampleTree& tree, const Pose4& q_curr);
  /// The best reachable frontier view seeing at least min_gain_m3, if any.
  std::optional<Goal> relocationGoal(const Pose4& q_curr, double min_gain_m3);
  /// A free body position (unknown blocked) in the box at most a few cells
  /// from anchor_W, nearest rings first.
  std::optional<Vec3> freePositionNear(const Vec3& anchor_W) const;
  Aabb inspectionRegion(const Pose4& q_curr, const Pose4& q_goal) const;
  /// Clusters of P_surf around q_curr not yet inspected, for the goal gain.
  void updateGoalClusters(const Pose4& q_curr);

  // Targets (explorer_targets.cpp).
  /// The local cube of the surface analysis around q_curr, clipped to the box.
  Aabb localRegion(const Pose4& q_curr) const;
  /// P_surf of region_W, restricted to the surface-containing region.
  std::vector<SurfacePoint> lowConfidence(const Aabb& region_W);
  std::vector<SurfacePoint> analyzeLowConfidence(const Aabb& region_W);
  std::vector<SurfaceCluster> surfaceClusters(const Pose4& q_curr, const Aabb& r_search_W);
  /// seesSurfacePoint for a cluster, at θ_min-inc.
  bool sees(const Pose4& q, const SurfaceCluster& cluster) const;
  /// Frontier cells of the region outside the surface-containing part.
  std::vector<Vec3> frontierCells(const Aabb& region_W, const SurfaceRegion& surface_region) const;
  SurfaceRegion surfaceRegion(const Aabb& region_W) const;
  /// X_front: the frontier cells binned on a grid of frontier_point_spacing_m,
  /// one cell per bin (the one nearest the bin's mean).
  std::vector<Vec3> frontierPoints(const std::vector<Vec3>& cells_W) const;
  /// The frontier points (front_threshold_counts = points) or cells the
  /// given frontier cells fall in, as sorted unique grid keys.
  std::vector<std::uint64_t> frontierKeys(const std::vector<Vec3>& cells_W) const;

  // The local path (explorer_replan.cpp).
  bool replan(const Pose4& q_curr);
  SurfacePart surfacePart(const Pose4& q_curr, PathCost& cost);
  FrontierPart frontierPart(const SurfacePart& surface);
  /// shortenPath on the toured waypoints, keeping every cluster and frontier
  /// point some waypoint sees in view.
  std::vector<Pose4> shortened(const std::vector<Pose4>& waypoints,
                               const std::vector<SurfaceCluster>& clusters,
                               const std::vector<Vec3>& frontiers) const;
  /// The path after q_curr (waypoints[0]) with each waypoint's mode.
  std::vector<Waypoint> labelled(const std::vector<Pose4>& waypoints, const SurfacePart& surface,
                                 const FrontierPart& frontier) const;

  // Headings (explorer_headings.cpp).
  /// `path` with its legs split every heading_spacing_m and each waypoint
  /// that is not a view (nor the goal) facing the most visible unknown volume
  /// the yaw rate allows; unchanged when plan_headings is off.
  std::vector<Waypoint> withHeadings(const Pose4& q_curr, std::vector<Waypoint> path) const;

  bool reached(const Pose4& a, const Pose4& b) const;

  std::string name_;
  Lifecycle lifecycle_;
  ExplorerOptions options_;
  PluginChoice sampler_choice_;
  PluginChoice tsp_choice_;
  std::optional<PluginChoice> gtsp_choice_;
  std::optional<PluginChoice> analyzer_choice_;
  PlannerContext context_;
  Rng rng_{0};
  std::unique_ptr<Sampler> sampler_;
  std::unique_ptr<TourSolver> tsp_;
  std::unique_ptr<TourSolver> gtsp_;
  std::unique_ptr<SurfaceAnalyzer> analyzer_;

  std::vector<Sector> sectors_;
  std::vector<bool> visited_;
  std::optional<Goal> goal_;
  std::vector<Waypoint> path_;  // waypoints still to fly towards goal_
  std::optional<Pose4> last_sent_;
  std::unordered_set<std::uint64_t> known_frontier_;  // frontierKeys at the last replan
  SurfaceRegion surface_region_;                      // at the last replan
  int empty_goals_ = 0;
  static constexpr int kSpinTurns = 4;  // quarter turns of a look around
  int spin_turns_left_ = 0;
  std::vector<SurfaceCluster> goal_clusters_;
  /// lowConfidence() of the current plan() call: the region and its points.
  std::optional<std::pair<Aabb, std::vector<SurfacePoint>>> analysis_cache_;
  std::vector<Vec3> inspected_W_;    // surface targets of the goals reached
  std::vector<Vec3> relocated_W_;    // frontier anchors already chosen as relocation goals
  std::vector<Vec3> unreachable_W_;  // goals whose path was not found

  std::map<std::string, double> cpu_s_;
  LatencyRecorder replan_latency_;
  LatencyRecorder goal_latency_;
  std::map<std::string, double> counts_;
};

}  // namespace surfscout
