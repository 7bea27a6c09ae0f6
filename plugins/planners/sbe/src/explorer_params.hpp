#pragma once
// The parameters of the `sbe` and `online_insp` planners (Song & Jo 2018,
// Table I, and the switches of the ablations): one declaration per key, read
// into the ExplorerOptions of InspectionExplorer. docs/inspection.md lists
// them with the approximations they stand for.

#include "clustering.hpp"
#include "dual_sampling.hpp"
#include "frontier_cover.hpp"
#include "path_cost.hpp"
#include "sectors.hpp"
#include "surfscout/sdk/params.hpp"
#include "surfscout/sdk/types.hpp"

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
  bool layer_by_layer = false;             // the sector tour finishes a layer before the next
  bool drop_free_tentative_points = true;  // P_surf keeps no point the map knows is free
  int surface_goal_clusters = 20;
  int surface_goal_samples = 3;
  int front_threshold = 100;                  // θ_front
  bool front_threshold_counts_cells = false;  // else frontier points
  bool plan_headings = false;
  bool spin_at_goals = false;
  double heading_spacing_m = 1.5;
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

}  // namespace surfscout
