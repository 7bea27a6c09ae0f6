#pragma once
// Travel costs for the inspection tours (Song & Jo 2018, IV.D steps 3 and 5):
// the tours need the length a robot really flies between two views, which
// around a wall is far more than the straight distance. PathCost answers it
// with a bounded A* over the map's finest cells, cached, so that the lazy
// tours (lazy_tour.hpp) pay for a search only on the legs they use.
//
// Frames: W, metres. Ownership: PathCost borrows its map and checker for its
// lifetime. Not thread safe.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "surfscout/sdk/interfaces/collision_checker.hpp"
#include "surfscout/sdk/interfaces/volumetric_map.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

struct PathCostOptions {
  /// The A* search is confined to the box around the two endpoints grown by
  /// this much on every side; when it finds nothing the margin doubles, up to
  /// max_search_margin_m (or until the box holds the whole map).
  double search_margin_m = 2.0;
  double max_search_margin_m = 16.0;
  /// Cells one A* search may expand before giving up (unreachable).
  std::size_t max_expansions = 300000;
};

/// Travel cost between configurations registered with addNode(): the straight
/// length when the segment is free (UnknownPolicy::kBlocked), otherwise the
/// length of a 26-connected A* path through known-free finest map cells
/// (free state and the checker's isFree with the robot's centre at the cell
/// centre, yaw 0), shortened by string pulling; every segment of a returned
/// path is verified with isSegmentFree. +infinity when no verified path is
/// found in the bounded search. Yaw does not add to the cost. Results are
/// cached per ordered pair (cost(i, j) and cost(j, i) are searched separately,
/// as the yaws along them differ) and cell tests across pairs.
///
/// Ownership: map and checker are borrowed and must outlive this object. The
/// caches assume the map does not change: build a new PathCost per planning
/// round. Not thread safe.
class PathCost {
 public:
  PathCost(const VolumetricMap& map, const CollisionChecker& checker,
           const PathCostOptions& options = {});

  const VolumetricMap& map() const { return map_; }
  const CollisionChecker& checker() const { return checker_; }

  /// Registers a configuration; returns its id (0, 1, 2, ... in call order).
  int addNode(const Pose4& q);
  int numNodes() const { return static_cast<int>(nodes_.size()); }
  const Pose4& node(int id) const;
  /// Metres from node `from` to node `to`; +infinity when unreachable.
  double cost(int from, int to);
  /// cost(from, to) if it has been computed already, else nullopt (no work).
  std::optional<double> cachedCost(int from, int to) const;
  /// The waypoints to fly from `from` to `to`, both included: {q_from, q_to}
  /// for a straight segment, with the A* corners between otherwise (they keep
  /// q_from's yaw; the last segment turns to q_to's). Consecutive waypoints are
  /// free straight segments. Empty when unreachable.
  std::vector<Pose4> path(int from, int to);

 private:
  struct Edge {
    double cost_m = 0;
    std::vector<Pose4> corners;  // A* corners between the endpoints; none when straight
  };
  using Key = Eigen::Vector3i;
  /// The dense grid of one A* search over the map cells of its box, with the
  /// state of each cell (defined in path_cost.cpp).
  struct SearchGrid;

  const Edge& edge(int from, int to);
  Edge search(const Pose4& a, const Pose4& b);
  /// One A* within the endpoints' box grown by margin_m; nullopt when it finds
  /// no cell path. `region_cells` gets the number of map cells searched over.
  std::optional<std::vector<Vec3>> searchCells(const Pose4& a, const Pose4& b, double margin_m,
                                               std::size_t& region_cells, bool& exhausted);
  /// The grid over `cells` (not empty; the lattice origin is set): cells the
  /// map left out (outside its box) are blocked.
  SearchGrid searchGrid(const std::vector<MapCell>& cells) const;
  /// A* through the passable cells of `grid` from start to goal: the cell
  /// centres strictly between the endpoint cells, in flying order; nullopt
  /// when there is no path or `exhausted` (max_expansions reached).
  std::optional<std::vector<Vec3>> aStar(SearchGrid& grid, const Key& start, const Key& goal,
                                         bool& exhausted);
  /// Whether the robot fits in the known-free cell `key` of `grid` (tested
  /// with the checker on first use).
  bool passable(SearchGrid& grid, const Key& key);
  /// Whether the move by `step` from cell `from` is passable: a diagonal move
  /// needs every cell of the cube it crosses, so it never cuts an obstacle's
  /// corner.
  bool movePassable(SearchGrid& grid, const Key& from, const Key& step);
  bool cellFree(const Key& key, const Vec3& center_W);
  Key keyOf(const Vec3& p_W) const;

  const VolumetricMap& map_;
  const CollisionChecker& checker_;
  PathCostOptions options_;
  std::vector<Pose4> nodes_;
  std::unordered_map<std::uint64_t, Edge> edges_;
  std::unordered_map<std::uint64_t, bool> free_cells_;
  std::optional<Vec3> lattice_origin_W_;  // a cell centre: fixes the map's lattice
};

}  // namespace surfscout
