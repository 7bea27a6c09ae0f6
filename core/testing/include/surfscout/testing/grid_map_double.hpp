#pragma once
// GridMap: a VolumetricMap test double for conformance suites whose plugins need
// a map (collision checkers, samplers, planners), so those suites do not depend
// on any map plugin. A dense grid with cell states the test sets directly;
// every interface method is implemented for real, simply and slowly.

#include <filesystem>
#include <vector>

#include "surfscout/sdk/interfaces/volumetric_map.hpp"
#include "surfscout/sdk/lifecycle.hpp"

namespace surfscout::conformance {

/// Cells are cubes of resolution() metres tiling the box from its min corner;
/// a remainder thinner than one cell at the max side is not mapped (unknown,
/// like everything outside the box). integrate() marks ray cells free and
/// return cells occupied; occupied cells stay occupied. Thread safety as the
/// interface: const queries may run concurrently, never with writes.
class GridMap : public VolumetricMap {
 public:
  explicit GridMap(double resolution_m = 0.3);

  void setup(const Aabb& box_W) override;
  double resolution() const override { return resolution_m_; }
  void integrate(const DepthImage& frame) override;
  void markFree(const Aabb& region_W) override { fill(region_W, CellState::kFree); }
  CellState state(const Vec3& p_W) const override;
  std::vector<MapCell> cells(const Aabb& region_W) const override;
  /// Frontier cells: free cells with an unknown face neighbour inside the box
  /// (outside the box is unknown forever and never makes a frontier). Clusters
  /// are their 26-connected components within region_W.
  std::vector<FrontierCluster> frontierClusters(const Aabb& region_W) const override;
  /// Unknown cells of region_W whose centre is in the frustum and whose line of
  /// sight from the camera, marched at half a cell, crosses no occupied cell.
  double visibleUnknownVolume(const Pose4& q, const SensorModel& sensor,
                              const Aabb& region_W) const override;
  /// A text file: resolution, box, grid size, state counts, then one
  /// "i j k state" line per known cell.
  void save(const std::filesystem::path& file) const override;
  void reset() override;

  /// Sets the cell containing p_W. Throws std::out_of_range outside the mapped cells.
  void setState(const Vec3& p_W, CellState state);
  /// Sets every cell whose centre lies in region_W (clipped to the box).
  void fill(const Aabb& region_W, CellState state);

 private:
  using Index = Eigen::Vector3i;

  bool inside(const Index& index) const;
  Index indexOf(const Vec3& p_W) const;
  Vec3 centerOf(const Index& index) const;
  std::size_t flat(const Index& index) const;
  CellState at(const Index& index) const;
  /// Index range [lo, hi] of the cells whose centre lies in region_W; empty when any lo > hi.
  std::pair<Index, Index> range(const Aabb& region_W) const;
  /// Marks the cells along p0_W -> p1_W free (occupied ones stay occupied).
  void clearRay(const Vec3& p0_W, const Vec3& p1_W);

  double resolution_m_;
  Lifecycle lifecycle_{"GridMap"};
  Aabb box_W_;
  Index dims_ = Index::Zero();
  std::vector<CellState> states_;
};

}  // namespace surfscout::conformance
