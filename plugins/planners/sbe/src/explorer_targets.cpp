// InspectionExplorer, the inspection targets of a local path: the
// low-confidence surface points P_surf of the surface analysis (IV.C) with
// their clusters, and the frontier points X_front, each kept to its side of
// the surface-containing region (Algorithm 1, DivideParts).
#include "inspection_explorer.hpp"

#include <algorithm>
#include <map>

#include "sbe_internal.hpp"
#include "surfscout/sdk/grid_key.hpp"
#include "visibility.hpp"

namespace surfscout {

bool InspectionExplorer::sees(const Pose4& q, const SurfaceCluster& cluster) const {
  return seesSurfacePoint(q, cluster.p_W, cluster.normal_W, options_.dual.min_incidence_deg,
                          context_.sensor, *context_.map);
}

std::vector<std::uint64_t> InspectionExplorer::frontierKeys(
    const std::vector<Vec3>& cells_W) const {
  // θ_front counts frontier points; X_front holds one per bin of
  // frontier_point_spacing_m, so a new bin is a new point.
  const double spacing_m = options_.front_threshold_counts_cells
                               ? context_.map->resolution()
                               : options_.frontier_point_spacing_m;
  std::vector<std::uint64_t> keys;
  keys.reserve(cells_W.size());
  for (const Vec3& c : cells_W) keys.push_back(packCellKey(cellIndex(c, spacing_m)));
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}

SurfaceRegion InspectionExplorer::surfaceRegion(const Aabb& region_W) const {
  std::vector<Vec3> occupied;
  const Aabb around =
      region_W.grown(options_.surface_region_distance_m).intersection(context_.box_W);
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

}  // namespace surfscout
