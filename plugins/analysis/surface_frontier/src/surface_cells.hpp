#pragma once
// The surface points of a region on a coarse grid, one cell per side of the
// surface, and the surface's frontier: the cells whose neighbours along the
// surface leave a wide gap, from which the tentative surface is continued
// across that gap into the cells no point reached (surface_frontier_analyzer.cpp
// is the plugin; docs/surface-analysis.md explains the choices).

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "surfscout/sdk/interfaces/surface_model.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout::surface_frontier {

struct CellOptions {
  double cell_m = 0.25;           // the grid's edge
  double min_gap_rad = 1.745;     // a wider gap between neighbours along the surface: frontier
  double fill_distance_m = 1.5;   // how far the surface is continued beyond its frontier
  double conf_radius_m = 0.25;    // Conf(p) averages the cells whose mean lies this close
  double same_surface_cos = 0.5;  // neighbours' normals within 60 degrees: one surface
};

/// A cell's sample: the mean of its points (observed) or a continuation
/// (filled, no points), with the unit normal of the side it belongs to.
struct CellSample {
  Vec3 p_W;
  Vec3 normal_W;
  double confidence = 0;  // Conf(p_W), set by SurfaceCells::score
};

class SurfaceCells {
 public:
  /// Bins the points inside `extent_W` (the region grown by a margin, so that
  /// the region's own sides are no frontier) on a grid anchored at its min
  /// corner; cells whose points' normals cancel (both sides of a surface
  /// thinner than a cell, on one side's bin) hold no sample.
  SurfaceCells(const std::vector<SurfacePoint>& points_W, const Aabb& extent_W,
               const CellOptions& options);

  /// Continues the surface from every frontier cell that no other surface
  /// meets (an edge is not a gap), in key order (so the result is the same
  /// every run), along the middle of its widest gap, one cell at a time, until
  /// fill_distance_m, a cell this surface holds already, another surface or
  /// the edge of `region_W`.
  void fill(const Aabb& region_W);

  /// Conf of every sample: the mean confidence of the points of the cells
  /// (any side) whose mean lies within conf_radius_m; 0 where there is none.
  void score();

  /// The samples inside `region_W`, observed and filled, in key order.
  std::vector<SurfacePoint> samples(const Aabb& region_W) const;

  std::size_t observedCount() const { return observed_; }
  std::size_t filledCount() const { return samples_.size() - observed_; }

 private:
  using Cell = std::array<int, 6>;  // the sample index of each side bin, -1: none

  std::uint64_t cellKey(const Vec3& p_W) const;
  /// The side bin of a normal: its dominant axis and sign, 0..5.
  static int sideOf(const Vec3& normal_W);
  /// Calls visit(sample index) for every sample in the 27 cells around p_W.
  template <class Visit>
  void forNeighbours(const Vec3& p_W, Visit visit) const;
  /// The direction (in the tangent plane) of the widest gap between the
  /// sample's same-surface neighbours, when wider than min_gap_rad.
  bool frontierDirection(int sample, Vec3& direction_W) const;
  /// Whether an observed sample of another surface lies within a cell of p_W.
  bool nearOtherSurface(const Vec3& p_W, const Vec3& normal_W) const;
  /// Adds a sample to its cell; false when that side bin is taken.
  bool add(const CellSample& sample);

  CellOptions options_;
  Vec3 origin_W_;
  std::vector<CellSample> samples_;     // observed in key order, then filled in fill order
  std::vector<double> sum_confidence_;  // per observed sample: its points' confidences
  std::vector<std::size_t> count_;      // per observed sample: its points
  std::unordered_map<std::uint64_t, Cell> cells_;
  std::size_t observed_ = 0;
};

}  // namespace surfscout::surface_frontier
