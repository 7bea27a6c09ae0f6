// InspectionExplorer, the local inspection path towards the goal (Song & Jo
// 2018, Algorithm 2): the surface part tours views of the low-confidence
// clusters, the frontier part adds views of the frontier points they miss,
// one tour orders them all and shortening drops the waypoints coverage does
// not need.
#include "inspection_explorer.hpp"

#include <algorithm>
#include <utility>

#include "dual_sampling.hpp"
#include "frontier_cover.hpp"
#include "lazy_tour.hpp"
#include "path_shortening.hpp"
#include "visibility.hpp"

namespace surfscout {

bool InspectionExplorer::replan(const Pose4& q_curr) {
  const auto start = LatencyRecorder::Clock::now();
  const Goal& goal = *goal_;
  surface_region_ = surfaceRegion(goal.r_search_W);
  PathCost cost(*context_.map, *context_.checker, options_.path_cost);

  // Surface part (Algorithm 2, lines 1-4).
  SurfacePart surface;
  if (analyzer_) surface = surfacePart(q_curr, cost);
  if (surface.path.empty()) {
    const int a = cost.addNode(q_curr);
    const int b = cost.addNode(goal.q);
    surface.path = cost.path(a, b);
    if (surface.path.empty()) return false;
  }

  // Frontier part (Algorithm 2, lines 5-6).
  FrontierPart frontier = frontierPart(surface);
  counts_["frontier_views"] += static_cast<double>(frontier.views.size());
  std::vector<Pose4> views = surface.views;
  views.insert(views.end(), frontier.views.begin(), frontier.views.end());
  InspectionTour ordered;
  {
    ScopedCpuTimer timer(cpu_s_, "tsp");
    ordered = orderViews(q_curr, goal.q, views, *tsp_, cost, options_.tour_budget_s);
  }
  if (ordered.status == TourStatus::kInvalid || ordered.waypoints.empty()) {
    // The frontier views cannot all be toured: fly the surface part alone.
    ++counts_["frontier_tours_failed"];
    frontier.frontiers.clear();
    ordered.waypoints = surface.path;
  }

  std::vector<Waypoint> path;
  {
    ScopedCpuTimer timer(cpu_s_, "shortening");
    path = labelled(shortened(ordered.waypoints, surface.clusters, frontier.frontiers), surface,
                    frontier);
  }
  {
    ScopedCpuTimer timer(cpu_s_, "headings");
    path = withHeadings(q_curr, std::move(path));
  }
  if (!path_.empty() && !path.empty()) {
    // Churn: the new path sets off backwards from where the old one led.
    const Vec3 old_heading = path_.front().q.p_W - q_curr.p_W;
    const Vec3 new_heading = path.front().q.p_W - q_curr.p_W;
    if (old_heading.dot(new_heading) < 0) ++counts_["churn_replans"];
  }
  path_ = std::move(path);
  known_frontier_.clear();
  for (const std::uint64_t key : frontierKeys(frontier.cells)) known_frontier_.insert(key);
  ++counts_["replans"];
  replan_latency_.addSince(start);
  return !path_.empty();
}

std::vector<InspectionExplorer::Waypoint> InspectionExplorer::labelled(
    const std::vector<Pose4>& waypoints, const SurfacePart& surface,
    const FrontierPart& frontier) const {
  const auto is_one_of = [](const Pose4& q, const std::vector<Pose4>& views) {
    return std::any_of(views.begin(), views.end(),
                       [&](const Pose4& v) { return v.p_W == q.p_W && v.yaw_rad == q.yaw_rad; });
  };
  std::vector<Waypoint> path;
  const char* next_mode = goal_->mode;  // of the goal, the path's last waypoint
  for (std::size_t i = waypoints.size(); i-- > 1;) {
    bool view = true;
    if (is_one_of(waypoints[i], surface.views)) {
      next_mode = kSurfaceTour;
    } else if (is_one_of(waypoints[i], frontier.views)) {
      next_mode = kFrontierViews;
    } else {
      view = false;
    }
    path.push_back(Waypoint{waypoints[i], next_mode, view});
  }
  std::reverse(path.begin(), path.end());
  return path;
}

InspectionExplorer::SurfacePart InspectionExplorer::surfacePart(const Pose4& q_curr,
                                                                PathCost& cost) {
  const Goal& goal = *goal_;
  SurfacePart part;
  std::vector<SurfaceCluster> candidates = surfaceClusters(q_curr, goal.r_search_W);
  std::vector<std::vector<Pose4>> samples;
  {
    ScopedCpuTimer timer(cpu_s_, "clustering_sampling");
    for (SurfaceCluster& cluster : candidates) {
      std::vector<Pose4> s =
          sampleCoverRegion(cluster, options_.dual, *context_.map, *context_.checker,
                            context_.sensor, q_curr, goal.q, goal.r_search_W, rng_);
      if (s.empty()) continue;
      samples.push_back(std::move(s));
      part.clusters.push_back(std::move(cluster));
    }
  }
  counts_["surface_clusters"] += static_cast<double>(part.clusters.size());
  if (part.clusters.empty()) return part;
  ScopedCpuTimer timer(cpu_s_, "gtsp");
  const InspectionTour tour = planSurfaceTour(
      q_curr, goal.q, samples,
      CoverConstraints{part.clusters, options_.dual, context_.sensor, goal.r_search_W}, *gtsp_,
      cost, options_.tour_budget_s);
  counts_["surface_tour_rounds"] += tour.rounds;
  counts_["surface_tour_nodes"] += static_cast<double>(cost.numNodes());
  if (tour.status == TourStatus::kInvalid) {
    // No tour through the views (e.g. q_goal is only reachable by a
    // passage the tour's legs miss): the direct path still may be.
    ++counts_["surface_tours_failed"];
    part.clusters.clear();
    return part;
  }
  part.views = tour.views;
  part.path = tour.waypoints;
  std::vector<SurfaceCluster> kept;
  for (const int source : tour.view_sources) kept.push_back(part.clusters[source]);
  part.clusters = std::move(kept);
  return part;
}

InspectionExplorer::FrontierPart InspectionExplorer::frontierPart(const SurfacePart& surface) {
  const Goal& goal = *goal_;
  FrontierPart part;
  ScopedCpuTimer timer(cpu_s_, "frontier_cover");
  part.cells = frontierCells(goal.r_search_W, surface_region_);
  part.frontiers = dropCoveredFrontiers(frontierPoints(part.cells), surface.views, context_.sensor,
                                        *context_.map);
  if (!part.frontiers.empty()) {
    part.views = primalSampleCover(part.frontiers, surface.path, options_.primal, *context_.map,
                                   *context_.checker, context_.sensor, goal.r_search_W, rng_);
  }
  return part;
}

std::vector<Pose4> InspectionExplorer::shortened(const std::vector<Pose4>& waypoints,
                                                 const std::vector<SurfaceCluster>& clusters,
                                                 const std::vector<Vec3>& frontiers) const {
  // Which targets each waypoint of the ordered path covers; shortening only
  // drops waypoints, so a shorter path's coverage is the union of its rows.
  const std::size_t targets = clusters.size() + frontiers.size();
  std::vector<std::vector<bool>> rows(waypoints.size(), std::vector<bool>(targets, false));
  std::vector<bool> required(targets, false);
  for (std::size_t w = 0; w < waypoints.size(); ++w) {
    for (std::size_t c = 0; c < clusters.size(); ++c) rows[w][c] = sees(waypoints[w], clusters[c]);
    for (std::size_t f = 0; f < frontiers.size(); ++f)
      rows[w][clusters.size() + f] =
          seesPoint(waypoints[w], frontiers[f], context_.sensor, *context_.map);
    for (std::size_t t = 0; t < targets; ++t) required[t] = required[t] || rows[w][t];
  }
  const auto keeps_coverage = [&](const std::vector<Pose4>& path) {
    std::vector<bool> seen(targets, false);
    std::size_t w = 0;
    for (const Pose4& q : path) {
      // The path is a subsequence of the waypoints: find each pose in order.
      while (w < waypoints.size() &&
             !(waypoints[w].p_W == q.p_W && waypoints[w].yaw_rad == q.yaw_rad))
        ++w;
      if (w == waypoints.size()) return false;
      for (std::size_t t = 0; t < targets; ++t) seen[t] = seen[t] || rows[w][t];
    }
    for (std::size_t t = 0; t < targets; ++t) {
      if (required[t] && !seen[t]) return false;
    }
    return true;
  };
  return shortenPath(waypoints, keeps_coverage, *context_.checker);
}

}  // namespace surfscout
