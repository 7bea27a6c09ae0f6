#include "clustering.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>

#include "sbe_internal.hpp"
#include "surfscout/sdk/grid_key.hpp"

namespace surfscout {

using sbe_internal::require;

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

}  // namespace surfscout
