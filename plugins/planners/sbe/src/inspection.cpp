#include "inspection.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "surfscout/sdk/grid_key.hpp"
#include "surfscout/sdk/tour.hpp"

namespace surfscout {
namespace {

double degToRad(double deg) { return deg * std::numbers::pi / 180.0; }

void require(bool ok, const std::string& key, double value, const std::string& rule) {
  if (ok) return;
  std::ostringstream message;
  message << key << " = " << value << ": " << rule;
  throw std::invalid_argument(message.str());
}

std::uint64_t edgeKey(int from, int to) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)) << 32) |
         static_cast<std::uint32_t>(to);
}

/// Two unit vectors completing `n` (unit) to an orthonormal basis.
std::pair<Vec3, Vec3> basisAround(const Vec3& n) {
  const Vec3 helper = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = n.cross(helper).normalized();
  return {e1, n.cross(e1)};
}

double distanceToSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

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

/// Shared by planSurfaceTour (one set per cluster, GTSP) and orderViews (one
/// set per view, plain TSP so TSP-only solvers work too); lazy evaluation as
/// planSurfaceTour documents.
InspectionTour solveTour(const Pose4& q_curr, const Pose4& q_goal,
                         const std::vector<std::vector<Pose4>>& sets, bool clustered,
                         const CoverConstraints* constraints, TourSolver& solver,
                         PathCost& path_cost, double budget_s) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(std::max(0.0, budget_s)));
  const auto remainingS = [&] {
    return std::max(0.0, std::chrono::duration<double>(deadline - Clock::now()).count());
  };
  // Candidates: [0] = q_curr, [1] = q_goal, then every configuration.
  std::vector<int> ids{path_cost.addNode(q_curr), path_cost.addNode(q_goal)};
  std::vector<int> set_of{-1, -1};
  for (std::size_t k = 0; k < sets.size(); ++k) {
    for (const Pose4& q : sets[k]) {
      ids.push_back(path_cost.addNode(q));
      set_of.push_back(static_cast<int>(k));
    }
  }
  std::vector<bool> removed(ids.size(), false);
  const auto estimate = [&path_cost](int u, int v) {
    if (const auto known = path_cost.cachedCost(u, v)) return *known;
    return (path_cost.node(v).p_W - path_cost.node(u).p_W).norm();
  };

  InspectionTour tour;
  for (int round = 1;; ++round) {
    // The problem over the candidates still in: node n is candidate active[n].
    std::vector<int> active{0, 1};
    std::vector<std::vector<int>> clusters{{0}, {1}};
    std::vector<int> cluster_of_set(sets.size(), -1);
    for (std::size_t c = 2; c < ids.size(); ++c) {
      if (removed[c]) continue;
      const int node = static_cast<int>(active.size());
      active.push_back(static_cast<int>(c));
      int& cluster = cluster_of_set[set_of[c]];
      if (cluster < 0) {
        cluster = static_cast<int>(clusters.size());
        clusters.emplace_back();
      }
      clusters[cluster].push_back(node);
    }
    TourProblem problem;
    problem.num_nodes = static_cast<int>(active.size());
    problem.cost = [&](int a, int b) {
      const double c = estimate(ids[active[a]], ids[active[b]]);
      return std::isfinite(c) ? c : kUnreachableEdgeCostM;
    };
    if (clustered) problem.clusters = clusters;
    problem.start = 0;
    problem.end = 1;
    const TourResult result = solver.solve(problem, remainingS());
    if (result.status == TourStatus::kInvalid) {
      tour.message = "tour solver: " + result.message;
      return tour;
    }

    // Evaluate the legs exactly; a leg that was only estimated may be longer.
    bool learned = false;
    std::vector<int> stranded;  // candidates on legs with no path
    for (std::size_t k = 1; k < result.order.size(); ++k) {
      const int u = active[result.order[k - 1]];
      const int v = active[result.order[k]];
      const bool known = path_cost.cachedCost(ids[u], ids[v]).has_value();
      const double exact = path_cost.cost(ids[u], ids[v]);
      if (!known && exact > (path_cost.node(ids[v]).p_W - path_cost.node(ids[u]).p_W).norm()) {
        learned = true;
      }
      if (!std::isfinite(exact)) {
        stranded.push_back(u);
        stranded.push_back(v);
      }
    }
    const bool time_left = remainingS() > 0 && round < kMaxLazyTourRounds;
    if (learned && time_left) continue;
    if (!stranded.empty()) {
      // Configurations on pathless legs that are cut off from q_curr or q_goal
      // leave the problem; if none is, q_goal itself is out of reach.
      bool pruned = false;
      for (int c : stranded) {
        if (c < 2 || removed[c]) continue;
        if (!std::isfinite(path_cost.cost(ids[0], ids[c])) ||
            !std::isfinite(path_cost.cost(ids[c], ids[1]))) {
          removed[c] = true;
          pruned = true;
        }
      }
      if (pruned && time_left) continue;
      tour.message = pruned
                         ? "ran out of time while removing unreachable configurations"
                         : "every tour needs a leg with no path (is q_goal reachable from q_curr?)";
      return tour;
    }

    tour.status = learned ? TourStatus::kTimeout : result.status;
    tour.message = result.message;
    // The tour as PathCost nodes and the set each visited node belongs to.
    std::vector<int> route;
    std::vector<int> sources;
    for (int n : result.order) {
      route.push_back(ids[active[n]]);
      sources.push_back(set_of[active[n]]);
    }
    if (constraints && !learned && remainingS() > 0) {
      std::vector<int> node_ids;
      std::vector<int> node_sets;
      for (int c : active) {
        node_ids.push_back(ids[c]);
        node_sets.push_back(set_of[c]);
      }
      problem.refinement =
          coverRefinement(*constraints, q_curr, q_goal, path_cost, node_ids, std::move(node_sets));
      const TourResult refined = solver.solve(problem, remainingS());
      if (!refined.refined.empty()) {
        double unrefined_m = 0;
        for (std::size_t k = 1; k < route.size(); ++k) {
          unrefined_m += path_cost.cost(route[k - 1], route[k]);
        }
        std::vector<int> refined_route = refinedRoute(problem, refined, path_cost, node_ids);
        double refined_m = refined_route.empty() ? kInf : 0;
        for (std::size_t k = 1; k < refined_route.size(); ++k) {
          refined_m += path_cost.cost(refined_route[k - 1], refined_route[k]);
        }
        std::ostringstream note;
        if (refined_m <= unrefined_m) {
          route = std::move(refined_route);
          sources.clear();
          for (int n : refined.order) sources.push_back(set_of[active[n]]);
          tour.status = refined.status;
          note << refined.message;
        } else {
          note << "refined tour rejected (" << refined_m << " m with paths, unrefined "
               << unrefined_m << " m): " << refined.message;
        }
        tour.message = note.str();
      }
    }
    tour.waypoints.push_back(q_curr);
    for (std::size_t k = 1; k < route.size(); ++k) {
      const std::vector<Pose4> leg = path_cost.path(route[k - 1], route[k]);
      tour.waypoints.insert(tour.waypoints.end(), leg.begin() + 1, leg.end());
      tour.cost_m += path_cost.cost(route[k - 1], route[k]);
      if (k + 1 < route.size()) {
        tour.views.push_back(path_cost.node(route[k]));
        tour.view_sources.push_back(sources[k]);
      }
    }
    for (std::size_t k = 0; k < sets.size(); ++k) {
      if (cluster_of_set[k] < 0) tour.dropped.push_back(static_cast<int>(k));
    }
    return tour;
  }
}

}  // namespace

// ---------------------------------------------------------------- visibility

bool lineOfSightFree(const VolumetricMap& map, const Vec3& from_W, const Vec3& to_W) {
  const Vec3 delta = to_W - from_W;
  const double length = delta.norm();
  const double resolution = map.resolution();
  const double stop = length - resolution;
  if (stop <= 0) return true;
  const int steps = static_cast<int>(std::ceil(stop / (0.5 * resolution)));
  for (int i = 0; i <= steps; ++i) {
    const double t = stop * i / steps;
    if (map.state(from_W + delta * (t / length)) == CellState::kOccupied) return false;
  }
  return true;
}

bool seesPoint(const Pose4& q, const Vec3& target_W, const SensorModel& sensor,
               const VolumetricMap& map) {
  const Transform T_W_C = q.transform() * sensor.T_B_C;
  return sensor.inFrustum(T_W_C.inverse() * target_W) &&
         lineOfSightFree(map, T_W_C.translation(), target_W);
}

bool seesSurfacePoint(const Pose4& q, const Vec3& p_W, const Vec3& normal_W,
                      double min_incidence_deg, const SensorModel& sensor,
                      const VolumetricMap& map) {
  const Transform T_W_C = q.transform() * sensor.T_B_C;
  const Vec3 camera_W = T_W_C.translation();
  return sensor.inFrustum(T_W_C.inverse() * p_W) &&
         (camera_W - p_W).normalized().dot(normal_W.normalized()) >
             std::cos(degToRad(min_incidence_deg)) &&
         lineOfSightFree(map, camera_W, p_W);
}

std::optional<double> yawCentering(const Vec3& p_W, const Vec3& target_W,
                                   const SensorModel& sensor) {
  // With d = target - p and R = Rz(yaw), the camera-frame x of the target is
  // u_B . (R^T d - t_B) = (R u_B) . d - u_B . t_B, where u_B is the camera's x
  // axis in the body. Only the horizontal part of R u_B turns with the yaw:
  // |u_h| |d_h| cos(yaw + angle(u_h) - angle(d_h)) = u_B . t_B - u_z d_z.
  const Eigen::Matrix3d R_B_C = sensor.T_B_C.linear();
  const Vec3 u_B = R_B_C.col(0);
  const Vec3 w_B = R_B_C.col(2);
  const Vec3 t_B = sensor.T_B_C.translation();
  const Vec3 d = target_W - p_W;
  const double scale = std::hypot(u_B.x(), u_B.y()) * std::hypot(d.x(), d.y());
  if (scale < 1e-12) return std::nullopt;
  const double c = (u_B.dot(t_B) - u_B.z() * d.z()) / scale;
  if (std::abs(c) > 1) return std::nullopt;
  const double base = std::atan2(d.y(), d.x()) - std::atan2(u_B.y(), u_B.x());
  std::optional<double> best;
  double best_depth = 0;
  for (double sign : {1.0, -1.0}) {
    const double yaw = wrapAngle(base + sign * std::acos(c));
    const Vec3 d_B = Eigen::AngleAxisd(-yaw, Vec3::UnitZ()) * d;
    const double depth = w_B.dot(d_B - t_B);
    if (depth > best_depth) {
      best_depth = depth;
      best = yaw;
    }
  }
  return best;
}

// ------------------------------------------------------- 1. greedy clusters

bool inKnownFreeSpace(const SurfacePoint& point, const VolumetricMap& map) {
  const double behind_m = 0.5 * map.resolution();
  return map.state(point.p_W) == CellState::kFree &&
         map.state(point.p_W - behind_m * point.normal_W) == CellState::kFree;
}

std::vector<SurfaceCluster> clusterSurfacePoints(const std::vector<SurfacePoint>& points,
                                                 const ClusteringOptions& options, Rng& rng) {
  require(options.cluster_distance_m > 0 && std::isfinite(options.cluster_distance_m),
          "ClusteringOptions::cluster_distance_m", options.cluster_distance_m,
          "must be a positive finite length");
  require(options.cluster_angle_deg > 0 && options.cluster_angle_deg <= 180,
          "ClusteringOptions::cluster_angle_deg", options.cluster_angle_deg,
          "must lie in (0, 180]");
  require(options.min_cluster_size >= 1, "ClusteringOptions::min_cluster_size",
          options.min_cluster_size, "must be at least 1");
  const double radius = options.cluster_distance_m;
  const double min_cos = std::cos(degToRad(options.cluster_angle_deg));
  std::unordered_map<std::uint64_t, std::vector<int>> grid;
  for (std::size_t i = 0; i < points.size(); ++i) {
    grid[packCellKey(cellIndex(points[i].p_W, radius))].push_back(static_cast<int>(i));
  }

  std::vector<int> order(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.index(i)]);

  std::vector<bool> assigned(points.size(), false);
  std::vector<SurfaceCluster> clusters;
  for (int seed : order) {
    if (assigned[seed]) continue;
    const SurfacePoint& s = points[seed];
    const Eigen::Vector3i c = cellIndex(s.p_W, radius);
    std::vector<int> members;
    for (std::int64_t dz = -1; dz <= 1; ++dz) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const auto it = grid.find(packCellKey(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == grid.end()) continue;
          for (int i : it->second) {
            if (assigned[i] || (points[i].p_W - s.p_W).norm() > radius ||
                points[i].normal_W.dot(s.normal_W) <= min_cos) {
              continue;
            }
            assigned[i] = true;
            members.push_back(i);
          }
        }
      }
    }
    if (static_cast<int>(members.size()) < options.min_cluster_size) continue;
    std::sort(members.begin(), members.end());
    SurfaceCluster cluster;
    cluster.p_W = Vec3::Zero();
    cluster.normal_W = Vec3::Zero();
    for (int i : members) {
      cluster.p_W += points[i].p_W;
      cluster.normal_W += points[i].normal_W;
    }
    cluster.p_W /= static_cast<double>(members.size());
    // The sum only vanishes when the angle admits opposite normals; the seed's
    // normal stands in then.
    cluster.normal_W = cluster.normal_W.norm() > 0 ? cluster.normal_W.normalized() : s.normal_W;
    cluster.members = std::move(members);
    clusters.push_back(std::move(cluster));
  }
  return clusters;
}

// ---------------------------------------------------------- 2. dual sampling

std::optional<Pose4> coverView(const Vec3& p_W, const SurfaceCluster& cluster,
                               const DualSamplingOptions& options, const VolumetricMap& map,
                               const CollisionChecker& checker, const SensorModel& sensor,
                               const Pose4& q_curr, const Pose4& q_goal, const Aabb& r_search_W) {
  if (!r_search_W.contains(p_W)) return std::nullopt;
  const double direct_m = (q_goal.p_W - q_curr.p_W).norm();
  const double detour_budget_m =
      std::max(options.max_detour_ratio * direct_m, direct_m + options.min_detour_allowance_m);
  if ((p_W - q_curr.p_W).norm() + (q_goal.p_W - p_W).norm() > detour_budget_m) {
    return std::nullopt;
  }
  const std::optional<double> yaw = yawCentering(p_W, cluster.p_W, sensor);
  if (!yaw) return std::nullopt;
  const Pose4 q{p_W, *yaw};
  if (!checker.isFree(q, UnknownPolicy::kBlocked) ||
      !seesSurfacePoint(q, cluster.p_W, cluster.normal_W, options.min_incidence_deg, sensor, map)) {
    return std::nullopt;
  }
  return q;
}

std::vector<Pose4> sampleCoverRegion(const SurfaceCluster& cluster,
                                     const DualSamplingOptions& options, const VolumetricMap& map,
                                     const CollisionChecker& checker, const SensorModel& sensor,
                                     const Pose4& q_curr, const Pose4& q_goal,
                                     const Aabb& r_search_W, Rng& rng) {
  require(options.min_incidence_deg > 0 && options.min_incidence_deg <= 90,
          "DualSamplingOptions::min_incidence_deg", options.min_incidence_deg,
          "must lie in (0, 90]");
  require(options.samples_per_cluster >= 1, "DualSamplingOptions::samples_per_cluster",
          options.samples_per_cluster, "must be at least 1");
  require(options.max_attempts >= 0, "DualSamplingOptions::max_attempts", options.max_attempts,
          "must be non-negative");
  require(options.max_detour_ratio >= 1, "DualSamplingOptions::max_detour_ratio",
          options.max_detour_ratio, "must be at least 1");
  require(options.min_detour_allowance_m >= 0, "DualSamplingOptions::min_detour_allowance_m",
          options.min_detour_allowance_m, "must not be negative");
  const double cos_incidence = std::cos(degToRad(options.min_incidence_deg));
  const Vec3 n = cluster.normal_W.normalized();
  const auto [e1, e2] = basisAround(n);
  const double r0_3 = std::pow(sensor.min_range_m, 3);
  const double r1_3 = std::pow(sensor.max_range_m, 3);

  std::vector<Pose4> samples;
  for (int attempt = 0; attempt < options.max_attempts &&
                        static_cast<int>(samples.size()) < options.samples_per_cluster;
       ++attempt) {
    // Uniform in volume over the cone shell: cos(angle) uniform on the cap,
    // radius with density r^2.
    const double cos_a = rng.uniform(cos_incidence, 1.0);
    const double sin_a = std::sqrt(std::max(0.0, 1 - cos_a * cos_a));
    const double phi = rng.uniform(0.0, 2 * std::numbers::pi);
    const double r = std::cbrt(rng.uniform(r0_3, r1_3));
    const Vec3 dir = cos_a * n + sin_a * (std::cos(phi) * e1 + std::sin(phi) * e2);
    if (auto q = coverView(cluster.p_W + r * dir, cluster, options, map, checker, sensor, q_curr,
                           q_goal, r_search_W)) {
      samples.push_back(*q);
    }
  }
  return samples;
}

// ------------------------------------------------------------- path costs

PathCost::PathCost(const VolumetricMap& map, const CollisionChecker& checker,
                   const PathCostOptions& options)
    : map_(map), checker_(checker), options_(options) {
  require(options.search_margin_m >= 0 && std::isfinite(options.search_margin_m),
          "PathCostOptions::search_margin_m", options.search_margin_m,
          "must be a non-negative finite length");
  require(options.max_search_margin_m >= options.search_margin_m &&
              std::isfinite(options.max_search_margin_m),
          "PathCostOptions::max_search_margin_m", options.max_search_margin_m,
          "must be finite and at least search_margin_m");
  require(options.max_expansions > 0, "PathCostOptions::max_expansions",
          static_cast<double>(options.max_expansions), "must be positive");
}

int PathCost::addNode(const Pose4& q) {
  nodes_.push_back(q);
  return static_cast<int>(nodes_.size()) - 1;
}

const Pose4& PathCost::node(int id) const {
  if (id < 0 || id >= numNodes()) {
    throw std::out_of_range("PathCost: node id " + std::to_string(id) + " is not in [0, " +
                            std::to_string(numNodes()) + ")");
  }
  return nodes_[id];
}

double PathCost::cost(int from, int to) { return edge(from, to).cost_m; }

std::optional<double> PathCost::cachedCost(int from, int to) const {
  const auto it = edges_.find(edgeKey(from, to));
  if (it == edges_.end()) return std::nullopt;
  return it->second.cost_m;
}

std::vector<Pose4> PathCost::path(int from, int to) {
  const Edge& e = edge(from, to);
  if (!std::isfinite(e.cost_m)) return {};
  std::vector<Pose4> waypoints{node(from)};
  waypoints.insert(waypoints.end(), e.corners.begin(), e.corners.end());
  waypoints.push_back(node(to));
  return waypoints;
}

const PathCost::Edge& PathCost::edge(int from, int to) {
  const Pose4& a = node(from);
  const Pose4& b = node(to);
  const std::uint64_t key = edgeKey(from, to);
  if (auto it = edges_.find(key); it != edges_.end()) return it->second;
  Edge e;
  if (from == to) {
    e.cost_m = 0;
  } else if (checker_.isSegmentFree(a, b, UnknownPolicy::kBlocked)) {
    e.cost_m = (b.p_W - a.p_W).norm();
  } else {
    e = search(a, b);
  }
  return edges_.emplace(key, std::move(e)).first->second;
}

PathCost::Key PathCost::keyOf(const Vec3& p_W) const {
  return ((p_W - *lattice_origin_W_) / map_.resolution()).array().round().cast<int>();
}

bool PathCost::cellFree(const Key& key, const Vec3& center_W) {
  const std::uint64_t packed = packCellKey(key);
  if (auto it = free_cells_.find(packed); it != free_cells_.end()) return it->second;
  const bool free = checker_.isFree(Pose4{center_W, 0.0}, UnknownPolicy::kBlocked);
  free_cells_.emplace(packed, free);
  return free;
}

PathCost::Edge PathCost::search(const Pose4& a, const Pose4& b) {
  Edge unreachable;
  unreachable.cost_m = kInf;
  std::optional<std::vector<Vec3>> centers;
  std::size_t region_cells = 0;
  for (double margin_m = options_.search_margin_m;; margin_m *= 2) {
    std::size_t previous_cells = region_cells;
    bool exhausted = false;
    centers = searchCells(a, b, margin_m, region_cells, exhausted);
    // Widen only while the box still grows inside the map and the search
    // stopped for want of room, not of expansions.
    if (centers || exhausted || region_cells == previous_cells ||
        margin_m >= options_.max_search_margin_m) {
      break;
    }
    margin_m = std::min(margin_m, options_.max_search_margin_m / 2);
  }
  if (!centers) return unreachable;

  // The cell centres keep the start's yaw; the last segment turns to the goal's.
  std::vector<Pose4> raw{a};
  for (const Vec3& c : *centers) raw.push_back(Pose4{c, a.yaw_rad});
  raw.push_back(b);

  // String pulling: from each kept waypoint jump to the farthest next one the
  // checker lets through, which also verifies every flown segment.
  Edge e;
  e.cost_m = 0;
  std::size_t i = 0;
  const std::size_t last = raw.size() - 1;
  while (i < last) {
    std::size_t j = i + 1;
    if (!checker_.isSegmentFree(raw[i], raw[j], UnknownPolicy::kBlocked)) return unreachable;
    while (j < last && checker_.isSegmentFree(raw[i], raw[j + 1], UnknownPolicy::kBlocked)) ++j;
    e.cost_m += (raw[j].p_W - raw[i].p_W).norm();
    if (j != last) e.corners.push_back(raw[j]);
    i = j;
  }
  return e;
}

std::optional<std::vector<Vec3>> PathCost::searchCells(const Pose4& a, const Pose4& b,
                                                       double margin_m, std::size_t& region_cells,
                                                       bool& exhausted) {
  const double resolution = map_.resolution();
  const Vec3 margin = Vec3::Constant(margin_m);
  const std::vector<MapCell> cells =
      map_.cells(Aabb{a.p_W.cwiseMin(b.p_W) - margin, a.p_W.cwiseMax(b.p_W) + margin});
  region_cells = cells.size();
  if (cells.empty()) return std::nullopt;
  if (!lattice_origin_W_) lattice_origin_W_ = cells.front().center_W;

  // A dense local grid over the returned cells; cells the map left out (outside
  // its box) stay blocked.
  Key lo = keyOf(cells.front().center_W);
  Key hi = lo;
  for (const MapCell& cell : cells) {
    const Key k = keyOf(cell.center_W);
    lo = lo.cwiseMin(k);
    hi = hi.cwiseMax(k);
  }
  const Key dims = hi - lo + Key::Ones();
  const auto local = [&](const Key& k) {
    const Key i = k - lo;
    return (static_cast<std::size_t>(i.z()) * dims.y() + i.y()) * dims.x() + i.x();
  };
  const auto insideGrid = [&](const Key& k) {
    return (k.array() >= lo.array()).all() && (k.array() <= hi.array()).all();
  };
  const std::size_t size = static_cast<std::size_t>(dims.x()) * dims.y() * dims.z();
  // 0: blocked, 1: known free but the robot not tested yet, 2: passable.
  std::vector<std::uint8_t> status(size, 0);
  for (const MapCell& cell : cells) {
    if (cell.state == CellState::kFree) status[local(keyOf(cell.center_W))] = 1;
  }
  const Key start = keyOf(a.p_W);
  const Key goal = keyOf(b.p_W);
  if (!insideGrid(start) || !insideGrid(goal)) return std::nullopt;
  // The endpoints are where the robot is or will be; the segment checks of
  // search() decide whether leaving and reaching them is possible.
  status[local(start)] = 2;
  status[local(goal)] = 2;
  const auto centerOf = [&](const Key& k) -> Vec3 {
    return *lattice_origin_W_ + k.cast<double>() * resolution;
  };
  const auto passable = [&](const Key& k) {
    if (!insideGrid(k)) return false;
    std::uint8_t& s = status[local(k)];
    if (s == 1) s = cellFree(k, centerOf(k)) ? 2 : 0;
    return s == 2;
  };
  // A diagonal move needs every cell of the cube it crosses, so it never cuts
  // an obstacle's corner.
  const auto movePassable = [&](const Key& from, const Key& step) {
    for (int mask = 1; mask < 8; ++mask) {
      Key partial = Key::Zero();
      bool valid = true;
      for (int axis = 0; axis < 3; ++axis) {
        if (mask & (1 << axis)) {
          if (step[axis] == 0) valid = false;
          partial[axis] = step[axis];
        }
      }
      if (valid && !passable(from + partial)) return false;
    }
    return true;
  };
  // Octile distance: the exact 26-connected length without obstacles, so
  // consistent and tighter than the straight line.
  const auto heuristic = [&](const Key& k) {
    std::array<int, 3> d{std::abs(k.x() - goal.x()), std::abs(k.y() - goal.y()),
                         std::abs(k.z() - goal.z())};
    std::sort(d.begin(), d.end());
    return resolution * (std::sqrt(3.0) * d[0] + std::sqrt(2.0) * (d[1] - d[0]) + (d[2] - d[1]));
  };
  const auto keyAt = [&](std::size_t index) -> Key {
    const auto i = static_cast<int>(index);
    return Key(i % dims.x(), (i / dims.x()) % dims.y(), i / (dims.x() * dims.y())) + lo;
  };

  std::vector<double> g(size, kInf);
  std::vector<std::int64_t> parent(size, -1);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  g[local(start)] = 0;
  open.emplace(heuristic(start), local(start));
  std::size_t expansions = 0;
  bool found = false;
  while (!open.empty()) {
    if (expansions >= options_.max_expansions) {
      exhausted = true;
      break;
    }
    const auto [f, index] = open.top();
    open.pop();
    const Key k = keyAt(index);
    if (f > g[index] + heuristic(k) + 1e-9) continue;  // stale entry
    if (k == goal) {
      found = true;
      break;
    }
    ++expansions;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Key step(dx, dy, dz);
          if (step == Key::Zero() || !movePassable(k, step)) continue;
          const Key next = k + step;
          const std::size_t n = local(next);
          const double through = g[index] + resolution * std::sqrt(step.squaredNorm());
          if (through < g[n]) {
            g[n] = through;
            parent[n] = static_cast<std::int64_t>(index);
            open.emplace(through + heuristic(next), n);
          }
        }
      }
    }
  }
  if (!found) return std::nullopt;

  // Cell centres strictly between the endpoint cells, in flying order.
  std::vector<Vec3> centers;
  for (std::int64_t at = parent[local(goal)];
       at >= 0 && static_cast<std::size_t>(at) != local(start); at = parent[at]) {
    centers.push_back(centerOf(keyAt(static_cast<std::size_t>(at))));
  }
  std::reverse(centers.begin(), centers.end());
  return centers;
}

// ------------------------------------------------------------------ tours

InspectionTour planSurfaceTour(const Pose4& q_curr, const Pose4& q_goal,
                               const std::vector<std::vector<Pose4>>& samples_per_cluster,
                               TourSolver& solver, PathCost& path_cost, double budget_s) {
  return solveTour(q_curr, q_goal, samples_per_cluster, true, nullptr, solver, path_cost, budget_s);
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
  return solveTour(q_curr, q_goal, samples_per_cluster, true, &constraints, solver, path_cost,
                   budget_s);
}

InspectionTour orderViews(const Pose4& q_curr, const Pose4& q_goal, const std::vector<Pose4>& views,
                          TourSolver& solver, PathCost& path_cost, double budget_s) {
  std::vector<std::vector<Pose4>> sets;
  sets.reserve(views.size());
  for (const Pose4& q : views) sets.push_back({q});
  return solveTour(q_curr, q_goal, sets, false, nullptr, solver, path_cost, budget_s);
}

// ----------------------------------------------------------- frontier part

std::vector<Vec3> dropCoveredFrontiers(const std::vector<Vec3>& frontiers_W,
                                       const std::vector<Pose4>& views, const SensorModel& sensor,
                                       const VolumetricMap& map) {
  std::vector<Vec3> remaining;
  for (const Vec3& x : frontiers_W) {
    const bool seen = std::any_of(views.begin(), views.end(),
                                  [&](const Pose4& q) { return seesPoint(q, x, sensor, map); });
    if (!seen) remaining.push_back(x);
  }
  return remaining;
}

StreamingSetCover::StreamingSetCover(int num_elements) {
  if (num_elements < 0) {
    throw std::invalid_argument(
        "StreamingSetCover: num_elements = " + std::to_string(num_elements) + " is negative");
  }
  owner_.assign(static_cast<std::size_t>(num_elements), -1);
  uncovered_ = num_elements;
}

bool StreamingSetCover::offer(const std::vector<int>& elements) {
  const int id = offers_++;
  int fresh = 0;
  std::map<int, int> hits;  // chosen set -> how many of its elements this one has
  for (int e : elements) {
    const int owner = owner_.at(static_cast<std::size_t>(e));
    if (owner < 0) {
      ++fresh;
    } else {
      ++hits[owner];
    }
  }
  int emptied = 0;
  for (const auto& [set, count] : hits) emptied += count == owned_.at(set) ? 1 : 0;
  if (fresh == 0 && emptied < 2) return false;
  for (int e : elements) {
    int& owner = owner_[static_cast<std::size_t>(e)];
    if (owner >= 0 && --owned_.at(owner) == 0) owned_.erase(owner);
    owner = id;
  }
  owned_[id] = static_cast<int>(elements.size());
  uncovered_ -= fresh;
  return true;
}

std::vector<int> StreamingSetCover::cover() const {
  std::vector<int> sets;
  for (const auto& [set, count] : owned_) sets.push_back(set);
  return sets;
}

std::vector<Pose4> primalSampleCover(const std::vector<Vec3>& frontiers_W,
                                     const std::vector<Pose4>& path,
                                     const PrimalSamplingOptions& options, const VolumetricMap& map,
                                     const CollisionChecker& checker, const SensorModel& sensor,
                                     const Aabb& r_search_W, Rng& rng) {
  require(options.sample_distance_m >= 0 && std::isfinite(options.sample_distance_m),
          "PrimalSamplingOptions::sample_distance_m", options.sample_distance_m,
          "must be a non-negative finite length");
  require(options.max_samples >= 0, "PrimalSamplingOptions::max_samples", options.max_samples,
          "must be non-negative");
  require(options.facing_probability >= 0 && options.facing_probability <= 1,
          "PrimalSamplingOptions::facing_probability", options.facing_probability,
          "must lie in [0, 1]");
  if (path.empty()) throw std::invalid_argument("primalSampleCover: the path is empty");

  // Segments of the path; a one-pose path is one degenerate segment.
  std::vector<std::pair<Vec3, Vec3>> segments;
  for (std::size_t k = 1; k < path.size(); ++k) segments.emplace_back(path[k - 1].p_W, path[k].p_W);
  if (segments.empty()) segments.emplace_back(path.front().p_W, path.front().p_W);
  const double reach_m =
      sensor.max_range_m + options.sample_distance_m + sensor.T_B_C.translation().norm();

  // Candidates: the frontier points some sample could see; near[t] lists the
  // segments within reach of candidate t.
  std::vector<Vec3> targets;
  std::vector<std::vector<int>> near;
  std::vector<int> uncovered_near(segments.size(), 0);
  for (const Vec3& x : frontiers_W) {
    std::vector<int> close;
    for (std::size_t s = 0; s < segments.size(); ++s) {
      if (distanceToSegment(x, segments[s].first, segments[s].second) <= reach_m) {
        close.push_back(static_cast<int>(s));
      }
    }
    if (close.empty()) continue;
    for (int s : close) ++uncovered_near[s];
    targets.push_back(x);
    near.push_back(std::move(close));
  }

  StreamingSetCover cover(static_cast<int>(targets.size()));
  std::vector<Pose4> offered;
  for (int draw = 0; draw < options.max_samples && cover.numUncovered() > 0; ++draw) {
    // The domain: segments still within reach of an uncovered point, by length
    // (uniformly when they are all degenerate).
    std::vector<std::size_t> active;
    std::vector<double> cumulative;
    double total = 0;
    for (std::size_t s = 0; s < segments.size(); ++s) {
      if (uncovered_near[s] == 0) continue;
      total += (segments[s].second - segments[s].first).norm();
      active.push_back(s);
      cumulative.push_back(total);
    }
    std::size_t segment;
    if (total > 0) {
      const auto it =
          std::upper_bound(cumulative.begin(), cumulative.end(), rng.uniform(0.0, total));
      segment = active[std::min<std::size_t>(it - cumulative.begin(), active.size() - 1)];
    } else {
      segment = active[rng.index(active.size())];
    }
    const auto& [a, b] = segments[segment];
    // One draw per statement: argument evaluation order is unspecified, and
    // the same seed must give the same samples with every compiler.
    Vec3 offset;
    for (int axis = 0; axis < 3; ++axis) offset[axis] = rng.normal();
    offset = offset.norm() > 0 ? offset.normalized() : Vec3::UnitX();
    const double along = rng.uniform();
    const double radius = options.sample_distance_m * std::cbrt(rng.uniform());
    const Vec3 p_W = a + along * (b - a) + radius * offset;

    std::optional<double> yaw;
    if (rng.uniform() < options.facing_probability) {
      double best = kInf;
      std::size_t nearest = 0;
      for (std::size_t t = 0; t < targets.size(); ++t) {
        const double d = (targets[t] - p_W).squaredNorm();
        if (!cover.covered(static_cast<int>(t)) && d < best) {
          best = d;
          nearest = t;
        }
      }
      yaw = yawCentering(p_W, targets[nearest], sensor);
    }
    const Pose4 q{p_W, yaw ? *yaw : wrapAngle(rng.uniform(-std::numbers::pi, std::numbers::pi))};
    if (!r_search_W.contains(p_W) || !checker.isFree(q, UnknownPolicy::kBlocked)) continue;

    std::vector<int> sees;
    std::vector<int> fresh;
    for (std::size_t t = 0; t < targets.size(); ++t) {
      if (!seesPoint(q, targets[t], sensor, map)) continue;
      sees.push_back(static_cast<int>(t));
      if (!cover.covered(static_cast<int>(t))) fresh.push_back(static_cast<int>(t));
    }
    if (sees.empty()) continue;
    offered.push_back(q);
    if (!cover.offer(sees)) continue;
    for (int t : fresh) {
      for (int s : near[t]) --uncovered_near[s];
    }
  }
  std::vector<Pose4> views;
  for (int k : cover.cover()) views.push_back(offered[k]);
  return views;
}

std::vector<Pose4> shortenPath(const std::vector<Pose4>& path,
                               const std::function<bool(const std::vector<Pose4>&)>& keeps_coverage,
                               const CollisionChecker& checker) {
  std::vector<Pose4> result = path;
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t i = 0; i + 2 < result.size(); ++i) {
      for (std::size_t j = result.size() - 1; j >= i + 2; --j) {
        if (!checker.isSegmentFree(result[i], result[j], UnknownPolicy::kBlocked)) continue;
        std::vector<Pose4> candidate(result.begin(), result.begin() + static_cast<long>(i) + 1);
        candidate.insert(candidate.end(), result.begin() + static_cast<long>(j), result.end());
        if (!keeps_coverage(candidate)) continue;
        result = std::move(candidate);
        changed = true;
        break;
      }
    }
  }
  return result;
}

}  // namespace surfscout
