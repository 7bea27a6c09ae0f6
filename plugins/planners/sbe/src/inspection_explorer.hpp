#pragma once
// The online-inspection exploration loop shared by `sbe` (Song & Jo 2018,
// Algorithm 1) and `online_insp` (Song & Jo 2017, SBE without the surface part
// and without sector ordering): pick a goal configuration by the RRT gain of
// IV.B, then fly a local inspection path towards it (Algorithm 2), replanned
// whenever more than θ_front new frontier cells appeared.
//
// plan() hands out one waypoint of the current local path per call, so the
// run loop integrates the measurements of every leg before the planner decides
// whether to replan.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "inspection.hpp"
#include "sectors.hpp"
#include "surfscout/sdk/interfaces/planner.hpp"
#include "surfscout/sdk/interfaces/sampler.hpp"
#include "surfscout/sdk/interfaces/surface_analyzer.hpp"
#include "surfscout/sdk/interfaces/tour_solver.hpp"
#include "surfscout/sdk/lifecycle.hpp"
#include "surfscout/sdk/params.hpp"
#include "surfscout/sdk/timing.hpp"

namespace surfscout {

struct ExplorerOptions {
  bool use_sectors = true;  // IV.A; off for online_insp and the ablation
  bool use_surface = true;  // IV.C + the surface part of IV.D; off likewise
  Vec3 sector_size_m{10, 10, 5};
  SectorGraphOptions sector_graph;
  double lambda = 0.5;  // 1/m
  int goal_tree_nodes = 40;
  int max_goal_tree_nodes = 160;
  double sampler_budget_s = 5.0;
  double min_gain_m3 = 0.5;
  double global_min_gain_m3 = 5.0;  // goals after the sector order is exhausted
  double surface_gain_m3_per_point = 0.5;
  bool structure_first = true;             // sectors with mapped structure lead the order
  bool visit_passed_sectors = false;       // visited = held the robot at any waypoint
  bool drop_free_tentative_points = true;  // P_surf keeps no point the map knows is free
  int surface_goal_clusters = 20;
  int surface_goal_samples = 3;
  int front_threshold = 100;  // θ_front
  double surface_region_distance_m = 1.0;
  double frontier_point_spacing_m = 1.5;
  double local_region_m = 16.0;
  double inspection_margin_m = 5.0;
  double goal_tolerance_m = 0.05;
  int relocation_candidates = 12;
  double relocation_lambda = 0.05;  // 1/m
  double relocation_spacing_m = 2.0;
  int done_after_empty_goals = 3;
  double tour_budget_s = 30.0;
  ClusteringOptions clustering;
  DualSamplingOptions dual;
  PrimalSamplingOptions primal;
  PathCostOptions path_cost;
};

/// Reads the options from a ParamSet built from explorerParamSpecs(with_*)
/// (keys that a variant does not declare keep the ExplorerOptions default).
ExplorerOptions explorerOptions(const ParamSet& params, bool with_sectors, bool with_surface);
/// The parameters of a variant, each declared once here.
ParamSpecs explorerParamSpecs(bool with_sectors, bool with_surface);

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
  struct Goal {
    Pose4 q;
    Aabb r_search_W;                      // where targets are looked for and samples may lie
    int next_sector = -1;                 // s_next, -1 in global mode
    std::string reason;                   // how it was chosen, for the log and messages
    std::vector<Vec3> surface_targets_W;  // low-confidence clusters its gain counted
    std::vector<Pose4> branch;            // tree path from where it was chosen; empty if none
  };
  /// The surface-containing region of IV (Algorithm 1, DivideParts): points
  /// within a distance of an occupied cell, answered from a hash grid of the
  /// occupied cell centres with cells of that distance.
  class SurfaceRegion {
   public:
    SurfaceRegion() = default;
    SurfaceRegion(const std::vector<Vec3>& occupied_W, double distance_m);
    bool contains(const Vec3& p_W) const;

   private:
    std::uint64_t bin(const Vec3& p_W) const;
    double distance_m_ = 1.0;
    std::unordered_map<std::uint64_t, std::vector<Vec3>> bins_;
  };

  GoalOutcome chooseGoal(const Pose4& q_curr, std::string& message);
  struct GoalSearch {
    std::optional<Goal> goal;  // none: nothing in the region is worth flying to
    bool stuck = false;        // the tree could not grow from q_curr at all
    std::string message;
  };
  GoalSearch goalInRegion(const Pose4& q_curr, const Aabb& gain_region_W,
                          const std::optional<Vec3>& toward_W, double min_gain_m3);
  /// The best reachable frontier view seeing at least min_gain_m3, if any.
  std::optional<Goal> relocationGoal(const Pose4& q_curr, double min_gain_m3);
  Aabb inspectionRegion(const Pose4& q_curr, const Pose4& q_goal) const;
  bool replan(const Pose4& q_curr);
  /// The local cube of the surface analysis around q_curr, clipped to the box.
  Aabb localRegion(const Pose4& q_curr) const;
  /// P_surf of region_W, restricted to the surface-containing region.
  std::vector<SurfacePoint> lowConfidence(const Aabb& region_W);
  std::vector<SurfacePoint> analyzeLowConfidence(const Aabb& region_W);
  std::vector<SurfaceCluster> surfaceClusters(const Pose4& q_curr, const Aabb& r_search_W);
  /// Clusters of P_surf around q_curr not yet inspected, for the goal gain.
  void updateGoalClusters(const Pose4& q_curr);
  /// seesSurfacePoint for a cluster, at θ_min-inc.
  bool sees(const Pose4& q, const SurfaceCluster& cluster) const;
  /// Frontier cells of the region outside the surface-containing part.
  std::vector<Vec3> frontierCells(const Aabb& region_W, const SurfaceRegion& surface_region) const;
  SurfaceRegion surfaceRegion(const Aabb& region_W) const;
  /// X_front: the frontier cells binned on a grid of frontier_point_spacing_m,
  /// one cell per bin (the one nearest the bin's mean).
  std::vector<Vec3> frontierPoints(const std::vector<Vec3>& cells_W) const;
  std::uint64_t keyOf(const Vec3& p_W) const;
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
  std::vector<Pose4> path_;  // waypoints still to fly towards goal_
  std::optional<Pose4> last_sent_;
  std::unordered_set<std::uint64_t> known_frontier_;  // frontier cells at the last replan
  SurfaceRegion surface_region_;                      // at the last replan
  int empty_goals_ = 0;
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
