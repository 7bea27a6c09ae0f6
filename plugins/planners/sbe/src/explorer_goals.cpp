// InspectionExplorer, the goal search (Song & Jo 2018, IV.B with the sector
// order of IV.A): the goal of the next local path is the tree node or cluster
// view of best gain towards the next unvisited sector, in the whole box once
// the order is done, and a reachable frontier when nothing is worth flying to.
#include "inspection_explorer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "dual_sampling.hpp"
#include "sbe_internal.hpp"
#include "surfscout/sdk/interfaces/collision_checker.hpp"
#include "surfscout/sdk/interfaces/volumetric_map.hpp"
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

}  // namespace

using sbe_internal::fmt1;

InspectionExplorer::GoalOutcome InspectionExplorer::chooseGoal(const Pose4& q_curr,
                                                               std::string& message) {
  const auto start = LatencyRecorder::Clock::now();
  goal_.reset();
  updateGoalClusters(q_curr);
  std::string stuck_message;
  if (options_.use_sectors && !sectorGoal(q_curr, stuck_message)) {
    goal_latency_.addSince(start);
    message = "goal search: " + stuck_message;
    return GoalOutcome::kRetry;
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

bool InspectionExplorer::sectorGoal(const Pose4& q_curr, std::string& stuck_message) {
  const SectorPlan plan = planSectors(q_curr);
  const int current = plan.current;
  for (const int next : plan.order) {
    if (!std::isfinite(plan.distances[current][next])) {
      visited_[next] = true;  // no way there even through unknown space
      continue;
    }
    const Aabb region = boundingBox(sectors_[current].box_W, sectors_[next].box_W);
    GoalSearch search = goalInRegion(q_curr, region, sectors_[next].vertex_W, options_.min_gain_m3);
    if (search.stuck) {
      // The tree cannot leave q_curr at all: that says nothing about the
      // sectors, so none is given up; the run loop looks around first.
      stuck_message = search.message;
      return false;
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
  return true;
}

InspectionExplorer::SectorPlan InspectionExplorer::planSectors(const Pose4& q_curr) {
  SectorPlan plan;
  ScopedCpuTimer timer(cpu_s_, "sector_order");
  plan.current = sectorContaining(sectors_, q_curr.p_W);
  if (plan.current >= 0) visited_[plan.current] = true;
  const SectorGraph graph = buildSectorGraph(*context_.map, sectors_, options_.sector_graph);
  sectors_ = graph.sectors;
  std::vector<int> unvisited;
  for (const Sector& s : sectors_) {
    if (!s.has_free) visited_[s.id] = true;
    if (!visited_[s.id]) unvisited.push_back(s.id);
  }
  if (plan.current >= 0 && !unvisited.empty()) {
    plan.distances = sectorDistances(graph);
    plan.order = sectorOrder(
        plan.current, unvisited,
        options_.layer_by_layer ? layerMajorDistances(plan.distances, sectors_) : plan.distances,
        *tsp_, options_.tour_budget_s);
    // Empty sectors (open sky above the structures) add volume, not surface:
    // visited early they make the 90 % rule stop the run before the
    // structures are seen.
    if (options_.structure_first && options_.layer_by_layer) {
      structureFirstWithinLayers(plan.order, sectors_);
    } else if (options_.structure_first) {
      std::stable_partition(plan.order.begin(), plan.order.end(),
                            [&](int s) { return sectors_[s].has_structure; });
    }
  }
  return plan;
}

InspectionExplorer::GoalSearch InspectionExplorer::goalInRegion(const Pose4& q_curr,
                                                                const Aabb& gain_region_W,
                                                                const std::optional<Vec3>& toward_W,
                                                                double min_gain_m3) {
  ScopedCpuTimer timer(cpu_s_, "goal");
  GainQuery query{gain_region_W, toward_W, min_gain_m3, {}};
  for (std::size_t c = 0; c < goal_clusters_.size(); ++c) {
    if (gain_region_W.contains(goal_clusters_[c].p_W)) query.targets.push_back(c);
  }
  std::vector<GoalCandidate> candidates = surfaceGoalCandidates(q_curr, query);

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
    std::vector<GoalCandidate> all = candidates;
    for (std::size_t i = 1; i < tree.nodes.size(); ++i) {
      const std::size_t before = all.size();
      scoreCandidate(tree.nodes[i].q, tree.nodes[i].path_length_m, true, query, all);
      if (all.size() > before) all.back().node = i;
    }
    std::stable_sort(all.begin(), all.end(), [](const GoalCandidate& a, const GoalCandidate& b) {
      return a.score > b.score;
    });
    for (const GoalCandidate& c : all) {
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
      found.goal = goalOf(c, tree, q_curr);
      return found;
    }
    if (nodes >= options_.max_goal_tree_nodes) return {};
    nodes = std::min(options_.max_goal_tree_nodes, 2 * nodes);
    candidates.clear();  // already found unreachable or below the threshold
  }
}

void InspectionExplorer::scoreCandidate(const Pose4& q, double distance_m, bool in_tree,
                                        const GainQuery& query,
                                        std::vector<GoalCandidate>& out) const {
  // Gain (Eq. 1), with the visible low-confidence surface counted as volume
  // (surface_gain_m3_per_point).
  GoalCandidate c{q, 0, in_tree, {}};
  double surface_points = 0;
  for (const std::size_t t : query.targets) {
    if (!sees(q, goal_clusters_[t])) continue;
    c.seen.push_back(t);
    surface_points += static_cast<double>(goal_clusters_[t].members.size());
  }
  const double gain = context_.map->visibleUnknownVolume(q, context_.sensor, query.region_W) +
                      options_.surface_gain_m3_per_point * surface_points;
  if (gain < query.min_gain_m3) return;
  const double d_e = query.toward_W ? (q.p_W - *query.toward_W).norm() : 0.0;
  c.score = gain * std::exp(-options_.lambda * (distance_m + d_e));
  out.push_back(std::move(c));
}

std::vector<InspectionExplorer::GoalCandidate> InspectionExplorer::surfaceGoalCandidates(
    const Pose4& q_curr, const GainQuery& query) {
  // Views of the nearest low-confidence clusters join the tree's nodes: the
  // tree rarely grows round a structure to the faces nobody has seen closely,
  // and the straight distance stands in for D_T (the winner's path is checked).
  std::vector<GoalCandidate> candidates;
  std::vector<std::size_t> nearest = query.targets;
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
                           context_.sensor, q_curr, target, query.region_W, rng_))
      scoreCandidate(q, (q.p_W - q_curr.p_W).norm(), false, query, candidates);
  }
  return candidates;
}

InspectionExplorer::Goal InspectionExplorer::goalOf(const GoalCandidate& candidate,
                                                    const SampleTree& tree, const Pose4& q_curr) {
  Goal goal;
  goal.q = candidate.q;
  for (const std::size_t t : candidate.seen)
    goal.surface_targets_W.push_back(goal_clusters_[t].p_W);
  if (candidate.in_tree) {
    // The branch is a flyable path (free tree edges), kept for when the
    // A* of the local planner finds none on the lattice it searches.
    for (std::size_t k = candidate.node; k != 0; k = static_cast<std::size_t>(tree.nodes[k].parent))
      goal.branch.push_back(tree.nodes[k].q);
    goal.branch.push_back(q_curr);
    std::reverse(goal.branch.begin(), goal.branch.end());
  } else {
    ++counts_["surface_goals"];
  }
  return goal;
}

std::optional<InspectionExplorer::Goal> InspectionExplorer::relocationGoal(const Pose4& q_curr,
                                                                           double min_gain_m3) {
  if (options_.relocation_candidates == 0) return std::nullopt;
  ScopedCpuTimer timer(cpu_s_, "relocation");
  const VolumetricMap& map = *context_.map;
  const CollisionChecker& checker = *context_.checker;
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
    const std::optional<Vec3> p_W = freePositionNear(anchor);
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
    goal.mode = kRelocation;
    goal.r_search_W = inspectionRegion(q_curr, goal.q);
    goal.reason =
        "relocation to a frontier " + fmt1((target.q.p_W - q_curr.p_W).norm()) + " m away";
    return goal;
  }
  return std::nullopt;
}

std::optional<Vec3> InspectionExplorer::freePositionNear(const Vec3& anchor_W) const {
  const double step = context_.map->resolution();
  std::optional<Vec3> p_W;
  for (int k = 0; k <= 4 && !p_W; ++k) {
    for (int dx = -1; dx <= 1 && !p_W; ++dx) {
      for (int dy = -1; dy <= 1 && !p_W; ++dy) {
        for (int dz = -1; dz <= 1 && !p_W; ++dz) {
          const Vec3 p = anchor_W + k * step * Vec3(dx, dy, dz);
          if (context_.box_W.contains(p) &&
              context_.checker->isFree(Pose4{p, 0.0}, UnknownPolicy::kBlocked))
            p_W = p;
        }
      }
    }
  }
  return p_W;
}

Aabb InspectionExplorer::inspectionRegion(const Pose4& q_curr, const Pose4& q_goal) const {
  const Aabb ends{q_curr.p_W.cwiseMin(q_goal.p_W), q_curr.p_W.cwiseMax(q_goal.p_W)};
  return ends.grown(options_.inspection_margin_m).intersection(context_.box_W);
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

}  // namespace surfscout
