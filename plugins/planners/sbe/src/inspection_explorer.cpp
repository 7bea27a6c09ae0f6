#include "inspection_explorer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "surfscout/sdk/grid_key.hpp"
#include "surfscout/sdk/interfaces/collision_checker.hpp"
#include "surfscout/sdk/interfaces/surface_model.hpp"
#include "surfscout/sdk/interfaces/volumetric_map.hpp"
#include "surfscout/sdk/registry.hpp"
#include "surfscout/sdk/sample_request.hpp"

namespace surfscout {
namespace {

// Headings tried at a relocation pose; 8 cover the circle with any sensor of
// more than 45 degrees horizontal field of view.
constexpr int kRelocationYaws = 8;
// Candidate goals this close to one whose path was not found are skipped.
constexpr double kUnreachableRadiusM = 0.5;

Aabb boundingBox(const Aabb& a, const Aabb& b) {
  return Aabb{a.min.cwiseMin(b.min), a.max.cwiseMax(b.max)};
}

Aabb grown(const Aabb& a, double margin_m) {
  return Aabb{a.min - Vec3::Constant(margin_m), a.max + Vec3::Constant(margin_m)};
}

std::string fmt1(double v) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  out << v;
  return out.str();
}

}  // namespace

// ------------------------------------------------------------- parameters

ParamSpecs explorerParamSpecs(bool with_sectors, bool with_surface) {
  ParamSpecs specs;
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
               "θ_front: replan the local path when more new frontier cells appeared (Table I)")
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
  if (with_sectors) {
    specs.boolean("use_sectors", true, "Ablation switch: order sectors (IV.A); off = global goals")
        .list("sector_size_m", {10, 10, 5}, 3, 0.1, 1000, "m", "Sector size (Table I)")
        .real("adjacency_resolution_m", 2.4, 0.01, 100, "m",
              "θ_adj-res: smallest cell of the sector adjacency graph (Table I)")
        .real(
            "global_min_gain_m3", 5.0, 0.0, 1e6, "m^3",
            "Once every sector is visited, a goal of the global phase must see this much; "
            "otherwise the robot relocates to a frontier (equal to min_gain_m3: the paper's single "
            "threshold)")
        .boolean("structure_first", true,
                 "Visit the unvisited sectors that hold mapped structure (an occupied cell) "
                 "first, in the tour's order, then the rest (false = the paper's shortest tour)")
        .boolean("visit_passed_sectors", false,
                 "Every sector the robot has been in at a waypoint counts as visited (the paper's "
                 "'already passed sectors'); false = only the sector holding it when a goal is "
                 "chosen");
  }
  if (with_surface) {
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
        .real("max_detour_ratio", 1.5, 1.0, 100.0, "",
              "Dual samples with |q_curr q| + |q q_goal| above this times |q_curr q_goal| are "
              "rejected")
        .real("min_detour_allowance_m", 8.0, 0.0, 1000.0, "m",
              "... but a detour of this much over the direct distance is always allowed (0 = "
              "the paper's bound alone, which rejects nearly everything when the goal is near)");
  }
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

// ---------------------------------------------------------- surface region

InspectionExplorer::SurfaceRegion::SurfaceRegion(const std::vector<Vec3>& occupied_W,
                                                 double distance_m)
    : distance_m_(std::max(distance_m, 1e-6)) {
  for (const Vec3& p : occupied_W) bins_[bin(p)].push_back(p);
}

std::uint64_t InspectionExplorer::SurfaceRegion::bin(const Vec3& p_W) const {
  return packCellKey(cellIndex(p_W, distance_m_));
}

bool InspectionExplorer::SurfaceRegion::contains(const Vec3& p_W) const {
  if (bins_.empty()) return false;
  const Eigen::Vector3i c = cellIndex(p_W, distance_m_);
  const double d2 = distance_m_ * distance_m_;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        const auto it = bins_.find(packCellKey(c + Eigen::Vector3i(dx, dy, dz)));
        if (it == bins_.end()) continue;
        for (const Vec3& o : it->second) {
          if ((o - p_W).squaredNorm() <= d2) return true;
        }
      }
    }
  }
  return false;
}

// -------------------------------------------------------------- lifecycle

InspectionExplorer::InspectionExplorer(std::string name, const ParamSet& params, bool with_sectors,
                                       bool with_surface)
    : name_(std::move(name)),
      lifecycle_(name_),
      options_(explorerOptions(params, with_sectors, with_surface)),
      sampler_choice_(params.getPlugin("sampler")),
      tsp_choice_(params.getPlugin("tour_solver")) {
  if (options_.use_surface) {
    gtsp_choice_ = params.getPlugin("gtsp_solver");
    analyzer_choice_ = params.getPlugin("analysis");
  }
}

void InspectionExplorer::setup(const PlannerContext& context) {
  lifecycle_.requireNotSetUp("setup");
  if (!context.registry || !context.map || !context.checker) {
    throw LifecycleError(name_ + "::setup(): the context needs a registry, a map and a checker");
  }
  context_ = context;
  rng_ = context.rng.derive(name_ + ".inspection");
  sampler_ = context.registry->create<Sampler>(sampler_choice_);
  sampler_->setup(*context.checker, context.rng.derive(name_ + ".sampler"));
  tsp_ = context.registry->create<TourSolver>(tsp_choice_);
  tsp_->setup(context.rng.derive(name_ + ".tsp"));
  // Without a surface model (e.g. the planner conformance suite) there is
  // nothing to analyse: the surface part is off, and statistics() says so.
  if (options_.use_surface && context.surface) {
    gtsp_ = context.registry->create<TourSolver>(*gtsp_choice_);
    gtsp_->setup(context.rng.derive(name_ + ".gtsp"));
    analyzer_ = context.registry->create<SurfaceAnalyzer>(*analyzer_choice_);
    analyzer_->setup();
  }
  if (options_.use_sectors) {
    sectors_ = makeSectors(context.box_W, options_.sector_size_m);
    visited_.assign(sectors_.size(), false);
  }
  lifecycle_.markSetUp();
}

std::map<std::string, double> InspectionExplorer::statistics() const {
  std::map<std::string, double> stats = counts_;
  stats.merge(replan_latency_.summary("replan_latency"));
  stats.merge(goal_latency_.summary("goal_latency"));
  stats["surface_part_active"] = analyzer_ ? 1.0 : 0.0;
  stats["sector_ordering_active"] = options_.use_sectors ? 1.0 : 0.0;
  if (options_.use_sectors) {
    stats["sectors"] = static_cast<double>(sectors_.size());
    stats["sectors_visited"] =
        static_cast<double>(std::count(visited_.begin(), visited_.end(), true));
  }
  return stats;
}

PlannerOverlays InspectionExplorer::overlays() const {
  PlannerOverlays overlays;
  if (options_.use_sectors) {
    auto& boxes = overlays.boxes_W["sectors"];
    for (const Sector& sector : sectors_) boxes.push_back(sector.box_W);
  }
  return overlays;
}

// ------------------------------------------------------------------ plan

bool InspectionExplorer::reached(const Pose4& a, const Pose4& b) const {
  return (a.p_W - b.p_W).norm() <= options_.goal_tolerance_m;
}

PlanResult InspectionExplorer::plan(const Pose4& q_curr) {
  lifecycle_.requireSetUp("plan");
  analysis_cache_.reset();  // the model has integrated new frames since the last call
  PlanResult result;
  if (last_sent_ && !reached(q_curr, *last_sent_)) {
    // The run loop stopped short (a segment turned out blocked): the rest of
    // the path starts from somewhere else now.
    path_.clear();
    ++counts_["aborted_paths"];
  }
  last_sent_.reset();
  if (options_.visit_passed_sectors) {
    const int passed = sectorContaining(sectors_, q_curr.p_W);
    if (passed >= 0) visited_[passed] = true;
  }
  if (goal_ && path_.empty() && reached(q_curr, goal_->q)) {
    inspected_W_.insert(inspected_W_.end(), goal_->surface_targets_W.begin(),
                        goal_->surface_targets_W.end());
    goal_.reset();
    ++counts_["goals_reached"];
  }
  if (!goal_) {
    std::string message;
    const GoalOutcome outcome = chooseGoal(q_curr, message);
    if (outcome == GoalOutcome::kDone) {
      result.status = PlanStatus::kDone;
      result.message = message;
      return result;
    }
    if (outcome == GoalOutcome::kRetry) {
      result.status = PlanStatus::kFailed;
      result.message = message;
      return result;
    }
  }

  std::size_t fresh = 0;
  if (!path_.empty()) {  // an empty path is replanned anyway
    ScopedCpuTimer timer(cpu_s_, "frontier_check");
    for (const Vec3& cell : frontierCells(goal_->r_search_W, surface_region_))
      fresh += known_frontier_.count(keyOf(cell)) ? 0 : 1;
  }
  if (path_.empty() || fresh > static_cast<std::size_t>(options_.front_threshold)) {
    if (!path_.empty()) ++counts_["replans_by_new_frontiers"];
    if (!replan(q_curr)) {
      if (path_.empty() && goal_->branch.size() > 1 && reached(q_curr, goal_->branch.front())) {
        // Fly the goal's own tree branch instead.
        path_.assign(goal_->branch.begin() + 1, goal_->branch.end());
        ++counts_["branch_fallbacks"];
      } else if (path_.empty()) {
        result.status = PlanStatus::kFailed;
        result.message = "no path to the goal (" + goal_->reason + "); choosing another";
        unreachable_W_.push_back(goal_->q.p_W);
        goal_.reset();
        return result;
      } else {
        ++counts_["replans_kept_old_path"];  // the old path is still flyable
      }
    }
  }
  result.status = PlanStatus::kPath;
  result.waypoints = {path_.front()};
  path_.erase(path_.begin());
  last_sent_ = result.waypoints.front();
  result.message = goal_->reason + ", " + std::to_string(path_.size()) + " waypoints left";
  return result;
}

// ------------------------------------------------------------------ goals

InspectionExplorer::GoalOutcome InspectionExplorer::chooseGoal(const Pose4& q_curr,
                                                               std::string& message) {
  const auto start = LatencyRecorder::Clock::now();
  goal_.reset();
  updateGoalClusters(q_curr);
  if (options_.use_sectors) {
    std::vector<int> order;
    std::vector<std::vector<double>> distances;
    int current = -1;
    {
      ScopedCpuTimer timer(cpu_s_, "sector_order");
      current = sectorContaining(sectors_, q_curr.p_W);
      if (current >= 0) visited_[current] = true;
      const SectorGraph graph = buildSectorGraph(*context_.map, sectors_, options_.sector_graph);
      sectors_ = graph.sectors;
      std::vector<int> unvisited;
      for (const Sector& s : sectors_) {
        if (!s.has_free) visited_[s.id] = true;
        if (!visited_[s.id]) unvisited.push_back(s.id);
      }
      if (current >= 0 && !unvisited.empty()) {
        distances = sectorDistances(graph);
        order = sectorOrder(current, unvisited, distances, *tsp_, options_.tour_budget_s);
        if (options_.structure_first) {
          // Empty sectors (open sky above the structures) add volume, not
          // surface: visited early they make the 90 % rule stop the run
          // before the structures are seen.
          std::stable_partition(order.begin(), order.end(),
                                [&](int s) { return sectors_[s].has_structure; });
        }
      }
    }
    for (const int next : order) {
      if (!std::isfinite(distances[current][next])) {
        visited_[next] = true;  // no way there even through unknown space
        continue;
      }
      const Aabb region = boundingBox(sectors_[current].box_W, sectors_[next].box_W);
      GoalSearch search =
          goalInRegion(q_curr, region, sectors_[next].vertex_W, options_.min_gain_m3);
      if (search.stuck) {
        // The tree cannot leave q_curr at all: that says nothing about the
        // sectors, so none is given up; the run loop looks around first.
        goal_latency_.addSince(start);
        message = "goal search: " + search.message;
        return GoalOutcome::kRetry;
      }
      if (search.goal) {
        search.goal->r_search_W = region;
        search.goal->next_sector = next;
        search.goal->reason = "sector " + std::to_string(next) + " via " + std::to_string(current);
        goal_ = std::move(search.goal);
        break;
      }
      visited_[next] = true;  // nothing left to see there from here
      ++counts_["sectors_skipped"];
    }
  }
  const double global_min_gain =
      options_.use_sectors ? options_.global_min_gain_m3 : options_.min_gain_m3;
  if (!goal_) {
    // Small gains are worth a short hop inside a sector, but once the order is
    // done they keep the robot hopping between leftovers near it while a
    // large unknown region waits behind a frontier further away (on
    // powerplant: two hours around the buildings, the hall never entered).
    GoalSearch search = goalInRegion(q_curr, context_.box_W, std::nullopt, global_min_gain);
    if (search.goal) {
      search.goal->r_search_W = inspectionRegion(q_curr, search.goal->q);
      search.goal->reason = "global goal";
      goal_ = std::move(search.goal);
    } else if (auto relocation = relocationGoal(q_curr, global_min_gain)) {
      goal_ = std::move(relocation);
      ++counts_["relocations"];
    }
  }
  goal_latency_.addSince(start);
  if (goal_) {
    empty_goals_ = 0;
    ++counts_["goals"];
    path_.clear();
    known_frontier_.clear();
    surface_region_ = SurfaceRegion();
    return GoalOutcome::kFound;
  }
  ++empty_goals_;
  if (empty_goals_ >= options_.done_after_empty_goals) {
    message = "no configuration sees " + fmt1(global_min_gain) +
              " m^3 of unknown space and no frontier is reachable (" +
              std::to_string(empty_goals_) + " searches in a row)";
    return GoalOutcome::kDone;
  }
  message = "no goal found (search " + std::to_string(empty_goals_) + ")";
  return GoalOutcome::kRetry;
}

InspectionExplorer::GoalSearch InspectionExplorer::goalInRegion(const Pose4& q_curr,
                                                                const Aabb& gain_region_W,
                                                                const std::optional<Vec3>& toward_W,
                                                                double min_gain_m3) {
  ScopedCpuTimer timer(cpu_s_, "goal");
  std::vector<std::size_t> targets;  // goal_clusters_ inside the region
  for (std::size_t c = 0; c < goal_clusters_.size(); ++c) {
    if (gain_region_W.contains(goal_clusters_[c].p_W)) targets.push_back(c);
  }
  struct Candidate {
    Pose4 q;
    double score = 0;
    bool in_tree = true;  // else a dual sample: reachability still unchecked
    std::vector<std::size_t> seen;
    std::size_t node = 0;  // its tree node, when in_tree
  };
  // Gain (Eq. 1), with the visible low-confidence surface counted as volume
  // (surface_gain_m3_per_point); candidates that see less than min_gain_m3
  // are not worth flying to.
  const auto score = [&](const Pose4& q, double distance_m, bool in_tree,
                         std::vector<Candidate>& out) {
    Candidate c{q, 0, in_tree, {}};
    double surface_points = 0;
    for (const std::size_t t : targets) {
      if (!sees(q, goal_clusters_[t])) continue;
      c.seen.push_back(t);
      surface_points += static_cast<double>(goal_clusters_[t].members.size());
    }
    const double gain = context_.map->visibleUnknownVolume(q, context_.sensor, gain_region_W) +
                        options_.surface_gain_m3_per_point * surface_points;
    if (gain < min_gain_m3) return;
    const double d_e = toward_W ? (q.p_W - *toward_W).norm() : 0.0;
    c.score = gain * std::exp(-options_.lambda * (distance_m + d_e));
    out.push_back(std::move(c));
  };

  std::vector<Candidate> candidates;
  // Views of the nearest low-confidence clusters join the tree's nodes: the
  // tree rarely grows round a structure to the faces nobody has seen closely,
  // and the straight distance stands in for D_T (the winner's path is checked).
  std::vector<std::size_t> nearest = targets;
  std::sort(nearest.begin(), nearest.end(), [&](std::size_t a, std::size_t b) {
    return (goal_clusters_[a].p_W - q_curr.p_W).squaredNorm() <
           (goal_clusters_[b].p_W - q_curr.p_W).squaredNorm();
  });
  nearest.resize(std::min<std::size_t>(nearest.size(), options_.surface_goal_clusters));
  DualSamplingOptions dual = options_.dual;
  dual.samples_per_cluster = options_.surface_goal_samples;
  dual.max_detour_ratio = std::numeric_limits<double>::max();  // no goal to detour from yet
  for (const std::size_t t : nearest) {
    const Pose4 target{goal_clusters_[t].p_W, 0.0};
    for (const Pose4& q :
         sampleCoverRegion(goal_clusters_[t], dual, *context_.map, *context_.checker,
                           context_.sensor, q_curr, target, gain_region_W, rng_))
      score(q, (q.p_W - q_curr.p_W).norm(), false, candidates);
  }

  int nodes = options_.goal_tree_nodes;
  std::optional<PathCost> cost;
  while (true) {
    const SampleTree tree = sampler_->grow(SampleRequest{
        q_curr, gain_region_W, nodes, options_.sampler_budget_s, UnknownPolicy::kBlocked});
    checkSampleTree(tree, sampler_choice_.type);
    if (tree.status == SampleStatus::kNoSample || tree.nodes.size() < 2) {
      GoalSearch stuck;
      stuck.stuck = true;
      stuck.message = tree.status == SampleStatus::kNoSample
                          ? "sampler: " + tree.message
                          : "the tree did not grow beyond q_curr";
      return stuck;
    }
    std::vector<Candidate> all = candidates;
    for (std::size_t i = 1; i < tree.nodes.size(); ++i) {
      const std::size_t before = all.size();
      score(tree.nodes[i].q, tree.nodes[i].path_length_m, true, all);
      if (all.size() > before) all.back().node = i;
    }
    std::stable_sort(all.begin(), all.end(),
                     [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
    for (const Candidate& c : all) {
      // A goal whose path was not found once is not tried again: the same
      // search from the same place would only choose it again.
      const bool failed_before =
          std::any_of(unreachable_W_.begin(), unreachable_W_.end(),
                      [&](const Vec3& p) { return (p - c.q.p_W).norm() < kUnreachableRadiusM; });
      if (failed_before) continue;
      if (!c.in_tree) {
        if (!cost) cost.emplace(*context_.map, *context_.checker, options_.path_cost);
        const int from = cost->addNode(q_curr);
        if (!std::isfinite(cost->cost(from, cost->addNode(c.q)))) continue;
      }
      GoalSearch found;
      found.goal = Goal{};
      found.goal->q = c.q;
      for (const std::size_t t : c.seen)
        found.goal->surface_targets_W.push_back(goal_clusters_[t].p_W);
      if (c.in_tree) {
        // The branch is a flyable path (free tree edges), kept for when the
        // A* of the local planner finds none on the lattice it searches.
        for (std::size_t k = c.node; k != 0; k = static_cast<std::size_t>(tree.nodes[k].parent))
          found.goal->branch.push_back(tree.nodes[k].q);
        found.goal->branch.push_back(q_curr);
        std::reverse(found.goal->branch.begin(), found.goal->branch.end());
      } else {
        ++counts_["surface_goals"];
      }
      return found;
    }
    if (nodes >= options_.max_goal_tree_nodes) return {};
    nodes = std::min(options_.max_goal_tree_nodes, 2 * nodes);
    candidates.clear();  // already found unreachable or below the threshold
  }
}

bool InspectionExplorer::sees(const Pose4& q, const SurfaceCluster& cluster) const {
  return seesSurfacePoint(q, cluster.p_W, cluster.normal_W, options_.dual.min_incidence_deg,
                          context_.sensor, *context_.map);
}

void InspectionExplorer::updateGoalClusters(const Pose4& q_curr) {
  goal_clusters_.clear();
  if (!analyzer_ || options_.surface_gain_m3_per_point <= 0) return;
  const Aabb local = localRegion(q_curr);
  std::vector<SurfacePoint> points;
  for (const SurfacePoint& p : lowConfidence(local)) {
    // Surfaces a goal was already chosen for are not a reason to come back:
    // that bounds the run when some surface never gets confident.
    const bool inspected = std::any_of(
        inspected_W_.begin(), inspected_W_.end(),
        [&](const Vec3& q) { return (q - p.p_W).norm() < options_.clustering.cluster_distance_m; });
    if (!inspected) points.push_back(p);
  }
  ScopedCpuTimer timer(cpu_s_, "clustering_sampling");
  goal_clusters_ = clusterSurfacePoints(points, options_.clustering, rng_);
}

std::optional<InspectionExplorer::Goal> InspectionExplorer::relocationGoal(const Pose4& q_curr,
                                                                           double min_gain_m3) {
  if (options_.relocation_candidates == 0) return std::nullopt;
  ScopedCpuTimer timer(cpu_s_, "relocation");
  const VolumetricMap& map = *context_.map;
  const CollisionChecker& checker = *context_.checker;
  const double step = map.resolution();
  struct Target {
    Vec3 anchor_W;
    Pose4 q;
    double score;
  };
  std::vector<Target> targets;
  for (const FrontierCluster& cluster : map.frontierClusters(context_.box_W)) {
    if (cluster.cells_W.empty()) continue;
    // The cluster's cell nearest its centre: a curved frontier's centre may
    // lie in unknown space or in a wall.
    const Vec3 anchor = *std::min_element(
        cluster.cells_W.begin(), cluster.cells_W.end(), [&](const Vec3& a, const Vec3& b) {
          return (a - cluster.center_W).squaredNorm() < (b - cluster.center_W).squaredNorm();
        });
    const bool chosen_before = std::any_of(
        relocated_W_.begin(), relocated_W_.end(),
        [&](const Vec3& p) { return (p - anchor).norm() < options_.relocation_spacing_m; });
    if (chosen_before) continue;
    // A frontier cell borders unknown space, so the robot's body rarely fits
    // there with unknown blocked: look for a free pose a few cells around it.
    std::optional<Vec3> p_W;
    for (int k = 0; k <= 4 && !p_W; ++k) {
      for (int dx = -1; dx <= 1 && !p_W; ++dx) {
        for (int dy = -1; dy <= 1 && !p_W; ++dy) {
          for (int dz = -1; dz <= 1 && !p_W; ++dz) {
            const Vec3 p = anchor + k * step * Vec3(dx, dy, dz);
            if (context_.box_W.contains(p) &&
                checker.isFree(Pose4{p, 0.0}, UnknownPolicy::kBlocked))
              p_W = p;
          }
        }
      }
    }
    if (!p_W) continue;
    // What the robot would see there, not the frontier's size, decides: the
    // free cells along a structure whose inside was never seen are frontier
    // cells too, but a view of them shows almost nothing.
    Target best{anchor, Pose4{*p_W, 0.0}, 0.0};
    for (int i = 0; i < kRelocationYaws; ++i) {
      const Pose4 q{*p_W, 2.0 * std::numbers::pi * i / kRelocationYaws};
      if (!checker.isFree(q, UnknownPolicy::kBlocked)) continue;
      const double gain = map.visibleUnknownVolume(q, context_.sensor, context_.box_W);
      if (gain > best.score) {
        best.q = q;
        best.score = gain;
      }
    }
    if (best.score < min_gain_m3) continue;
    best.score *= std::exp(-options_.relocation_lambda * (*p_W - q_curr.p_W).norm());
    targets.push_back(best);
  }
  std::stable_sort(targets.begin(), targets.end(),
                   [](const Target& a, const Target& b) { return a.score > b.score; });
  PathCost cost(map, checker, options_.path_cost);
  const int from = cost.addNode(q_curr);
  for (std::size_t i = 0;
       i < targets.size() && i < static_cast<std::size_t>(options_.relocation_candidates); ++i) {
    const Target& target = targets[i];
    if (!std::isfinite(cost.cost(from, cost.addNode(target.q)))) continue;
    relocated_W_.push_back(target.anchor_W);
    Goal goal;
    goal.q = target.q;
    goal.r_search_W = inspectionRegion(q_curr, goal.q);
    goal.reason =
        "relocation to a frontier " + fmt1((target.q.p_W - q_curr.p_W).norm()) + " m away";
    return goal;
  }
  return std::nullopt;
}

Aabb InspectionExplorer::inspectionRegion(const Pose4& q_curr, const Pose4& q_goal) const {
  const Aabb ends{q_curr.p_W.cwiseMin(q_goal.p_W), q_curr.p_W.cwiseMax(q_goal.p_W)};
  return grown(ends, options_.inspection_margin_m).intersection(context_.box_W);
}

// ------------------------------------------------------------- targets

std::uint64_t InspectionExplorer::keyOf(const Vec3& p_W) const {
  return packCellKey(cellIndex(p_W, context_.map->resolution()));
}

InspectionExplorer::SurfaceRegion InspectionExplorer::surfaceRegion(const Aabb& region_W) const {
  std::vector<Vec3> occupied;
  const Aabb around =
      grown(region_W, options_.surface_region_distance_m).intersection(context_.box_W);
  for (const MapCell& cell : context_.map->cells(around)) {
    if (cell.state == CellState::kOccupied) occupied.push_back(cell.center_W);
  }
  return SurfaceRegion(occupied, options_.surface_region_distance_m);
}

std::vector<Vec3> InspectionExplorer::frontierCells(const Aabb& region_W,
                                                    const SurfaceRegion& surface_region) const {
  std::vector<Vec3> cells;
  for (const FrontierCluster& cluster : context_.map->frontierClusters(region_W)) {
    for (const Vec3& c : cluster.cells_W) {
      if (!surface_region.contains(c)) cells.push_back(c);
    }
  }
  return cells;
}

std::vector<Vec3> InspectionExplorer::frontierPoints(const std::vector<Vec3>& cells_W) const {
  struct Bin {
    Vec3 sum = Vec3::Zero();
    std::vector<Vec3> cells;
  };
  std::map<std::uint64_t, Bin> bins;  // ordered: the same points in the same order every run
  for (const Vec3& c : cells_W) {
    Bin& bin = bins[packCellKey(cellIndex(c, options_.frontier_point_spacing_m))];
    bin.sum += c;
    bin.cells.push_back(c);
  }
  std::vector<Vec3> points;
  points.reserve(bins.size());
  for (const auto& [key, bin] : bins) {
    const Vec3 mean = bin.sum / static_cast<double>(bin.cells.size());
    points.push_back(
        *std::min_element(bin.cells.begin(), bin.cells.end(), [&](const Vec3& a, const Vec3& b) {
          return (a - mean).squaredNorm() < (b - mean).squaredNorm();
        }));
  }
  return points;
}

Aabb InspectionExplorer::localRegion(const Pose4& q_curr) const {
  const Vec3 half = Vec3::Constant(0.5 * options_.local_region_m);
  return Aabb{q_curr.p_W - half, q_curr.p_W + half}.intersection(context_.box_W);
}

std::vector<SurfacePoint> InspectionExplorer::lowConfidence(const Aabb& region_W) {
  // A goal search and the replan after it, in the same plan() call, analyse
  // the same cube of the same surface model: one analysis serves both.
  if (analysis_cache_ && analysis_cache_->first.min == region_W.min &&
      analysis_cache_->first.max == region_W.max) {
    return analysis_cache_->second;
  }
  std::vector<SurfacePoint> points = analyzeLowConfidence(region_W);
  analysis_cache_.emplace(region_W, points);
  return points;
}

std::vector<SurfacePoint> InspectionExplorer::analyzeLowConfidence(const Aabb& region_W) {
  ScopedCpuTimer timer(cpu_s_, "surface_analysis");
  const SurfaceAnalysis analysis = analyzer_->analyze(context_.surface->extract(region_W), region_W,
                                                      context_.surface->resolution());
  if (analysis.status == SurfaceAnalysis::Status::kFailed) {
    ++counts_["surface_analysis_failures"];
    return {};
  }
  // Only the surface-containing region (DivideParts): Poisson also closes
  // its surface far out in unknown space, where there is nothing to inspect.
  const SurfaceRegion near = surfaceRegion(region_W);
  std::vector<SurfacePoint> points;
  for (const SurfacePoint& p : analysis.low_confidence) {
    if (!near.contains(p.p_W)) continue;
    if (options_.drop_free_tentative_points && inKnownFreeSpace(p, *context_.map)) {
      ++counts_["free_tentative_points_dropped"];
      continue;
    }
    points.push_back(p);
  }
  return points;
}

std::vector<SurfaceCluster> InspectionExplorer::surfaceClusters(const Pose4& q_curr,
                                                                const Aabb& r_search_W) {
  std::vector<SurfacePoint> targets;
  for (const SurfacePoint& p : lowConfidence(localRegion(q_curr))) {
    if (r_search_W.contains(p.p_W)) targets.push_back(p);
  }
  counts_["low_confidence_points"] += static_cast<double>(targets.size());
  ScopedCpuTimer timer(cpu_s_, "clustering_sampling");
  return clusterSurfacePoints(targets, options_.clustering, rng_);
}

// ---------------------------------------------------------------- replan

bool InspectionExplorer::replan(const Pose4& q_curr) {
  const auto start = LatencyRecorder::Clock::now();
  const Goal& goal = *goal_;
  const VolumetricMap& map = *context_.map;
  const CollisionChecker& checker = *context_.checker;
  const SensorModel& sensor = context_.sensor;
  surface_region_ = surfaceRegion(goal.r_search_W);
  PathCost cost(map, checker, options_.path_cost);

  // Surface part (Algorithm 2, lines 1-4).
  std::vector<SurfaceCluster> clusters;
  std::vector<Pose4> surface_views;
  std::vector<Pose4> surface_path;
  if (analyzer_) {
    std::vector<SurfaceCluster> candidates = surfaceClusters(q_curr, goal.r_search_W);
    std::vector<std::vector<Pose4>> samples;
    {
      ScopedCpuTimer timer(cpu_s_, "clustering_sampling");
      for (SurfaceCluster& cluster : candidates) {
        std::vector<Pose4> s = sampleCoverRegion(cluster, options_.dual, map, checker, sensor,
                                                 q_curr, goal.q, goal.r_search_W, rng_);
        if (s.empty()) continue;
        samples.push_back(std::move(s));
        clusters.push_back(std::move(cluster));
      }
    }
    counts_["surface_clusters"] += static_cast<double>(clusters.size());
    if (!clusters.empty()) {
      ScopedCpuTimer timer(cpu_s_, "gtsp");
      const InspectionTour tour =
          planSurfaceTour(q_curr, goal.q, samples,
                          CoverConstraints{clusters, options_.dual, sensor, goal.r_search_W},
                          *gtsp_, cost, options_.tour_budget_s);
      if (tour.status == TourStatus::kInvalid) {
        // No tour through the views (e.g. q_goal is only reachable by a
        // passage the tour's legs miss): the direct path below still may be.
        ++counts_["surface_tours_failed"];
        clusters.clear();
      } else {
        surface_views = tour.views;
        surface_path = tour.waypoints;
        std::vector<SurfaceCluster> kept;
        for (const int source : tour.view_sources) kept.push_back(clusters[source]);
        clusters = std::move(kept);
      }
    }
  }
  if (surface_path.empty()) {
    const int a = cost.addNode(q_curr);
    const int b = cost.addNode(goal.q);
    surface_path = cost.path(a, b);
    if (surface_path.empty()) return false;
  }

  // Frontier part (Algorithm 2, lines 5-6).
  std::vector<Vec3> cells;
  std::vector<Vec3> frontiers;
  std::vector<Pose4> frontier_views;
  {
    ScopedCpuTimer timer(cpu_s_, "frontier_cover");
    cells = frontierCells(goal.r_search_W, surface_region_);
    frontiers = dropCoveredFrontiers(frontierPoints(cells), surface_views, sensor, map);
    if (!frontiers.empty()) {
      frontier_views = primalSampleCover(frontiers, surface_path, options_.primal, map, checker,
                                         sensor, goal.r_search_W, rng_);
    }
  }
  counts_["frontier_views"] += static_cast<double>(frontier_views.size());
  std::vector<Pose4> views = surface_views;
  views.insert(views.end(), frontier_views.begin(), frontier_views.end());
  InspectionTour ordered;
  {
    ScopedCpuTimer timer(cpu_s_, "tsp");
    ordered = orderViews(q_curr, goal.q, views, *tsp_, cost, options_.tour_budget_s);
  }
  if (ordered.status == TourStatus::kInvalid || ordered.waypoints.empty()) {
    // The frontier views cannot all be toured: fly the surface part alone.
    ++counts_["frontier_tours_failed"];
    frontiers.clear();
    ordered.waypoints = surface_path;
  }

  {
    ScopedCpuTimer timer(cpu_s_, "shortening");
    // Which targets each waypoint of the ordered path covers; shortening only
    // drops waypoints, so a shorter path's coverage is the union of its rows.
    const std::vector<Pose4>& wps = ordered.waypoints;
    const std::size_t targets = clusters.size() + frontiers.size();
    std::vector<std::vector<bool>> rows(wps.size(), std::vector<bool>(targets, false));
    std::vector<bool> required(targets, false);
    for (std::size_t w = 0; w < wps.size(); ++w) {
      for (std::size_t c = 0; c < clusters.size(); ++c) rows[w][c] = sees(wps[w], clusters[c]);
      for (std::size_t f = 0; f < frontiers.size(); ++f)
        rows[w][clusters.size() + f] = seesPoint(wps[w], frontiers[f], sensor, map);
      for (std::size_t t = 0; t < targets; ++t) required[t] = required[t] || rows[w][t];
    }
    const auto keeps_coverage = [&](const std::vector<Pose4>& path) {
      std::vector<bool> seen(targets, false);
      std::size_t w = 0;
      for (const Pose4& q : path) {
        // The path is a subsequence of wps: find each pose in order.
        while (w < wps.size() && !(wps[w].p_W == q.p_W && wps[w].yaw_rad == q.yaw_rad)) ++w;
        if (w == wps.size()) return false;
        for (std::size_t t = 0; t < targets; ++t) seen[t] = seen[t] || rows[w][t];
      }
      for (std::size_t t = 0; t < targets; ++t) {
        if (required[t] && !seen[t]) return false;
      }
      return true;
    };
    path_ = shortenPath(wps, keeps_coverage, checker);
  }
  path_.erase(path_.begin());  // q_curr itself
  known_frontier_.clear();
  for (const Vec3& c : cells) known_frontier_.insert(keyOf(c));
  ++counts_["replans"];
  replan_latency_.addSince(start);
  return !path_.empty();
}

}  // namespace surfscout
