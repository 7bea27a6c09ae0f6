#include "explorer_params.hpp"

#include <string>

#include "sbe_internal.hpp"

namespace surfscout {
namespace {

/// The keys of both variants.
void addCommonParams(ParamSpecs& specs) {
  specs.plugin("sampler", "sampler", "rrt", "Tree sampler of the goal search (IV.B)")
      .plugin("tour_solver", "tour_solver", "two_opt",
              "TSP solver: sector order (IV.A) and the order of the inspection views (IV.D 5)")
      .real("lambda", 0.5, 0.0, 100.0, "1/m",
            "λ: distance penalty of the goal gain, exp(-λ (D_T + D_E)) (Table I)")
      .integer("goal_tree_nodes", 40, 2, 100000, "", "RRT nodes grown per goal search")
      .integer("max_goal_tree_nodes", 160, 2, 100000, "",
               "Nodes grown at most (doubling) while no node sees min_gain_m3")
      .real("sampler_budget_s", 5.0, 0.01, 3600, "s", "Wall-clock safety limit of one tree")
      .real("min_gain_m3", 0.5, 0.0, 1e6, "m^3",
            "Visible unknown volume a goal must see; below it the search region counts as "
            "explored")
      .integer("front_threshold", 100, 0, 1000000, "",
               "θ_front: replan the local path when more new frontier points (or cells, "
               "front_threshold_counts) appeared (Table I)")
      .text("front_threshold_counts", "points", {"points", "cells"},
            "What θ_front counts: new frontier points X_front, one per cube of "
            "frontier_point_spacing_m (the paper's), or new frontier cells of the map (nearly "
            "every leg then replans: the tour churns)")
      .boolean("plan_headings", false,
               "Between views, split legs every heading_spacing_m and turn the camera to the most "
               "visible unknown volume the yaw rate allows (false = the paper: keep the yaw the "
               "leg began with)")
      .boolean("spin_at_goals", false,
               "Turn a full circle in place (four checked quarter turns) at every goal reached "
               "(false = the paper: fly on to the next goal)")
      .real("heading_spacing_m", 1.5, 0.1, 100.0, "m",
            "Leg length at which plan_headings adds a waypoint with its own heading")
      .real("surface_region_distance_m", 1.0, 0.0, 10.0, "m",
            "Cells within this distance of an occupied cell form the surface-containing "
            "region; frontiers there are left to the surface part")
      .real("frontier_point_spacing_m", 1.5, 0.05, 20.0, "m",
            "X_front: one frontier point per cube of this size")
      .real("inspection_margin_m", 5.0, 0.0, 100.0, "m",
            "Without a sector pair, R_search is the box around q_curr and q_goal grown by this")
      .real("d_sample_m", 1.5, 0.0, 20.0, "m",
            "d_sample: primal samples lie within this distance of the path (Table I)")
      .integer("primal_max_samples", 400, 1, 1000000, "",
               "Primal (frontier) configurations drawn per replan")
      .real("facing_probability", 0.5, 0.0, 1.0, "",
            "Chance that a primal sample faces the nearest uncovered frontier point")
      .integer("relocation_candidates", 12, 0, 10000, "",
               "When no goal is worth flying to: how many frontier clusters, best ranked "
               "first, are tried as a reachable relocation goal (0 = never relocate)")
      .real("relocation_lambda", 0.05, 0.0, 100.0, "1/m",
            "Relocation ranks frontier clusters by the unknown volume visible from a free pose "
            "next to them (best of 8 headings) times exp(-this * straight distance)")
      .real("relocation_spacing_m", 2.0, 0.0, 100.0, "m",
            "A frontier cluster within this distance of an earlier relocation goal is not "
            "chosen again (it stayed a frontier: the robot cannot see past it)")
      .integer("done_after_empty_goals", 3, 1, 1000, "",
               "Report done after this many goal searches in a row found nothing")
      .real("tour_budget_s", 30.0, 0.001, 3600, "s",
            "Wall-clock safety limit of one tour solve with its path evaluations; the solver's "
            "restarts and at most 32 lazy rounds bound it normally. A solve that hits it depends "
            "on the machine's speed, and the run is no longer reproducible")
      .real("goal_tolerance_m", 0.05, 1e-6, 10.0, "m", "Distance at which a goal counts as reached")
      .real("astar_margin_m", 2.0, 0.0, 1000.0, "m",
            "A* edge costs: the search box around both ends grows by this first")
      .real("astar_max_margin_m", 16.0, 0.0, 1000.0, "m", "... and doubles up to this")
      .integer("astar_max_expansions", 300000, 1, 100000000, "",
               "Cells one A* search may expand before the pair counts as unreachable");
}

/// The keys of the sector order (IV.A), `sbe` only.
void addSectorParams(ParamSpecs& specs) {
  specs.boolean("use_sectors", true, "Ablation switch: order sectors (IV.A); off = global goals")
      .list("sector_size_m", {10, 10, 5}, 3, 0.1, 1000, "m", "Sector size (Table I)")
      .real("adjacency_resolution_m", 2.4, 0.01, 100, "m",
            "θ_adj-res: smallest cell of the sector adjacency graph (Table I)")
      .real("global_min_gain_m3", 5.0, 0.0, 1e6, "m^3",
            "Once every sector is visited, a goal of the global phase must see this much; "
            "otherwise the robot relocates to a frontier (equal to min_gain_m3: the paper's single "
            "threshold)")
      .boolean("structure_first", true,
               "Visit the unvisited sectors that hold mapped structure (an occupied cell) "
               "first, in the tour's order, then the rest (false = the paper's shortest tour)")
      .boolean("visit_passed_sectors", false,
               "Every sector the robot has been in at a waypoint counts as visited (the paper's "
               "'already passed sectors'); false = only the sector holding it when a goal is "
               "chosen")
      .boolean("layer_by_layer", false,
               "The sector tour visits each layer (the sectors of one height band) in one run, "
               "the robot's first, as a facade survey flies its passes; structure_first then "
               "orders within each layer (false = the paper's shortest tour, which climbs "
               "wherever the next sector is nearest)");
}

/// The keys of the surface part (IV.C, IV.D 1-3), `sbe` only.
void addSurfaceParams(ParamSpecs& specs) {
  specs
      .boolean("use_surface_part", true,
               "Ablation switch: inspect low-confidence surfaces (IV.C, IV.D 1-3)")
      .plugin("gtsp_solver", "tour_solver", "gtsp_two_opt",
              "GTSP solver of the surface tour (IV.D 3), e.g. gtsp_two_opt")
      .plugin("analysis", "surface_analyzer", "poisson",
              "Surface analysis giving P_surf (IV.C); its low_conf_threshold is θ_low-conf")
      .real("surface_gain_m3_per_point", 0.5, 0.0, 1e6, "m^3",
            "Goal gain of each visible low-confidence surface point, counted as unknown "
            "volume (0 = unknown volume only, the paper's Eq. 1)")
      .boolean("drop_free_tentative_points", true,
               "Drop a tentative surface point from P_surf when the map knows both it and the "
               "point half a cell behind it (against its normal) to be free: no surface can be "
               "there, Poisson bulged into free space (false = the paper's P_surf)")
      .integer("surface_goal_clusters", 20, 0, 100000, "",
               "Goal candidates also include views of this many nearest low-confidence "
               "clusters (0 = tree nodes only)")
      .integer("surface_goal_samples", 3, 1, 1000, "", "Views drawn per such cluster")
      .real("local_region_m", 16.0, 1.0, 1000.0, "m",
            "Edge of the cube around the robot the surface analysis runs on")
      .real("min_incidence_deg", 60.0, 1.0, 90.0, "deg",
            "θ_min-inc: largest angle between a surface normal and the view (Table I)")
      .real("cluster_distance_m", 1.0, 0.01, 100.0, "m", "θ_clustdist (Table I)")
      .real("cluster_angle_deg", 30.0, 0.1, 180.0, "deg", "θ_clustangle (Table I)")
      .integer("min_cluster_size", 5, 1, 1000000, "", "Smaller surface clusters are dropped")
      .integer("samples_per_cluster", 10, 1, 10000, "", "Dual samples wanted per cluster")
      .integer("dual_max_attempts", 300, 1, 1000000, "", "Dual-sampling draws per cluster")
      .real("min_view_distance_m", 3.0, 0.0, 100.0, "m",
            "Dual samples (surface views) lie at least this far from their cluster: a view "
            "from afar sees more around it (0 = from the sensor's min range, the paper's cover "
            "region)")
      .real("max_detour_ratio", 1.5, 1.0, 100.0, "",
            "Dual samples with |q_curr q| + |q q_goal| above this times |q_curr q_goal| are "
            "rejected")
      .real("min_detour_allowance_m", 8.0, 0.0, 1000.0, "m",
            "... but a detour of this much over the direct distance is always allowed (0 = "
            "the paper's bound alone, which rejects nearly everything when the goal is near)");
}

}  // namespace

using sbe_internal::fmt1;

ParamSpecs explorerParamSpecs(bool with_sectors, bool with_surface) {
  ParamSpecs specs;
  addCommonParams(specs);
  if (with_sectors) addSectorParams(specs);
  if (with_surface) addSurfaceParams(specs);
  return specs;
}

ExplorerOptions explorerOptions(const ParamSet& p, bool with_sectors, bool with_surface) {
  ExplorerOptions o;
  o.lambda = p.getDouble("lambda");
  o.goal_tree_nodes = static_cast<int>(p.getInt("goal_tree_nodes"));
  o.max_goal_tree_nodes = static_cast<int>(p.getInt("max_goal_tree_nodes"));
  o.sampler_budget_s = p.getDouble("sampler_budget_s");
  o.min_gain_m3 = p.getDouble("min_gain_m3");
  o.front_threshold = static_cast<int>(p.getInt("front_threshold"));
  o.front_threshold_counts_cells = p.getString("front_threshold_counts") == "cells";
  o.plan_headings = p.getBool("plan_headings");
  o.spin_at_goals = p.getBool("spin_at_goals");
  o.heading_spacing_m = p.getDouble("heading_spacing_m");
  o.surface_region_distance_m = p.getDouble("surface_region_distance_m");
  o.frontier_point_spacing_m = p.getDouble("frontier_point_spacing_m");
  o.inspection_margin_m = p.getDouble("inspection_margin_m");
  o.primal.sample_distance_m = p.getDouble("d_sample_m");
  o.primal.max_samples = static_cast<int>(p.getInt("primal_max_samples"));
  o.primal.facing_probability = p.getDouble("facing_probability");
  o.relocation_candidates = static_cast<int>(p.getInt("relocation_candidates"));
  o.relocation_lambda = p.getDouble("relocation_lambda");
  o.relocation_spacing_m = p.getDouble("relocation_spacing_m");
  o.done_after_empty_goals = static_cast<int>(p.getInt("done_after_empty_goals"));
  o.tour_budget_s = p.getDouble("tour_budget_s");
  o.goal_tolerance_m = p.getDouble("goal_tolerance_m");
  o.path_cost.search_margin_m = p.getDouble("astar_margin_m");
  o.path_cost.max_search_margin_m = p.getDouble("astar_max_margin_m");
  o.path_cost.max_expansions = static_cast<std::size_t>(p.getInt("astar_max_expansions"));
  o.use_sectors = with_sectors && p.getBool("use_sectors");
  if (with_sectors) {
    const auto& size = p.getList("sector_size_m");
    o.sector_size_m = Vec3(size[0], size[1], size[2]);
    o.sector_graph.adjacency_resolution_m = p.getDouble("adjacency_resolution_m");
    o.global_min_gain_m3 = p.getDouble("global_min_gain_m3");
    o.structure_first = p.getBool("structure_first");
    o.visit_passed_sectors = p.getBool("visit_passed_sectors");
    o.layer_by_layer = p.getBool("layer_by_layer");
  }
  o.use_surface = with_surface && p.getBool("use_surface_part");
  if (with_surface) {
    o.local_region_m = p.getDouble("local_region_m");
    o.surface_gain_m3_per_point = p.getDouble("surface_gain_m3_per_point");
    o.drop_free_tentative_points = p.getBool("drop_free_tentative_points");
    o.surface_goal_clusters = static_cast<int>(p.getInt("surface_goal_clusters"));
    o.surface_goal_samples = static_cast<int>(p.getInt("surface_goal_samples"));
    o.dual.min_incidence_deg = p.getDouble("min_incidence_deg");
    o.clustering.cluster_distance_m = p.getDouble("cluster_distance_m");
    o.clustering.cluster_angle_deg = p.getDouble("cluster_angle_deg");
    o.clustering.min_cluster_size = static_cast<int>(p.getInt("min_cluster_size"));
    o.dual.samples_per_cluster = static_cast<int>(p.getInt("samples_per_cluster"));
    o.dual.max_attempts = static_cast<int>(p.getInt("dual_max_attempts"));
    o.dual.max_detour_ratio = p.getDouble("max_detour_ratio");
    o.dual.min_detour_allowance_m = p.getDouble("min_detour_allowance_m");
    o.dual.min_view_distance_m = p.getDouble("min_view_distance_m");
  }
  if (o.max_goal_tree_nodes < o.goal_tree_nodes) {
    throw ParamError(p.owner + ".max_goal_tree_nodes = " + std::to_string(o.max_goal_tree_nodes) +
                     ": must be >= goal_tree_nodes (" + std::to_string(o.goal_tree_nodes) + ")");
  }
  if (o.path_cost.max_search_margin_m < o.path_cost.search_margin_m) {
    throw ParamError(p.owner + ".astar_max_margin_m = " + fmt1(o.path_cost.max_search_margin_m) +
                     ": must be >= astar_margin_m (" + fmt1(o.path_cost.search_margin_m) + ")");
  }
  return o;
}

}  // namespace surfscout
