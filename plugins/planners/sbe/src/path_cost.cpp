#include "path_cost.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

#include "sbe_internal.hpp"
#include "surfscout/sdk/grid_key.hpp"

namespace surfscout {
namespace {

std::uint64_t edgeKey(int from, int to) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)) << 32) |
         static_cast<std::uint32_t>(to);
}

/// Octile distance from k to goal: the exact 26-connected length without
/// obstacles, so consistent and tighter than the straight line.
double octileDistance(const Eigen::Vector3i& k, const Eigen::Vector3i& goal, double resolution) {
  std::array<int, 3> d{std::abs(k.x() - goal.x()), std::abs(k.y() - goal.y()),
                       std::abs(k.z() - goal.z())};
  std::sort(d.begin(), d.end());
  return resolution * (std::sqrt(3.0) * d[0] + std::sqrt(2.0) * (d[1] - d[0]) + (d[2] - d[1]));
}

}  // namespace

using sbe_internal::require;

struct PathCost::SearchGrid {
  Vec3 origin_W;  // the lattice origin
  double resolution_m = 0;
  Key lo;  // the cells' key range, both included
  Key hi;
  Key dims;
  /// Per cell: 0: blocked, 1: known free but the robot not tested yet, 2: passable.
  std::vector<std::uint8_t> status;

  std::size_t index(const Key& k) const {
    const Key i = k - lo;
    return (static_cast<std::size_t>(i.z()) * dims.y() + i.y()) * dims.x() + i.x();
  }
  bool contains(const Key& k) const {
    return (k.array() >= lo.array()).all() && (k.array() <= hi.array()).all();
  }
  Key keyAt(std::size_t index) const {
    const auto i = static_cast<int>(index);
    return Key(i % dims.x(), (i / dims.x()) % dims.y(), i / (dims.x() * dims.y())) + lo;
  }
  Vec3 centerOf(const Key& k) const { return origin_W + k.cast<double>() * resolution_m; }
};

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
  const Vec3 margin = Vec3::Constant(margin_m);
  const std::vector<MapCell> cells =
      map_.cells(Aabb{a.p_W.cwiseMin(b.p_W) - margin, a.p_W.cwiseMax(b.p_W) + margin});
  region_cells = cells.size();
  if (cells.empty()) return std::nullopt;
  if (!lattice_origin_W_) lattice_origin_W_ = cells.front().center_W;

  SearchGrid grid = searchGrid(cells);
  const Key start = keyOf(a.p_W);
  const Key goal = keyOf(b.p_W);
  if (!grid.contains(start) || !grid.contains(goal)) return std::nullopt;
  // The endpoints are where the robot is or will be; the segment checks of
  // search() decide whether leaving and reaching them is possible.
  grid.status[grid.index(start)] = 2;
  grid.status[grid.index(goal)] = 2;
  return aStar(grid, start, goal, exhausted);
}

PathCost::SearchGrid PathCost::searchGrid(const std::vector<MapCell>& cells) const {
  SearchGrid grid;
  grid.origin_W = *lattice_origin_W_;
  grid.resolution_m = map_.resolution();
  grid.lo = keyOf(cells.front().center_W);
  grid.hi = grid.lo;
  for (const MapCell& cell : cells) {
    const Key k = keyOf(cell.center_W);
    grid.lo = grid.lo.cwiseMin(k);
    grid.hi = grid.hi.cwiseMax(k);
  }
  grid.dims = grid.hi - grid.lo + Key::Ones();
  grid.status.assign(static_cast<std::size_t>(grid.dims.x()) * grid.dims.y() * grid.dims.z(), 0);
  for (const MapCell& cell : cells) {
    if (cell.state == CellState::kFree) grid.status[grid.index(keyOf(cell.center_W))] = 1;
  }
  return grid;
}

std::optional<std::vector<Vec3>> PathCost::aStar(SearchGrid& grid, const Key& start,
                                                 const Key& goal, bool& exhausted) {
  const double resolution = grid.resolution_m;
  const std::size_t size = grid.status.size();
  std::vector<double> g(size, kInf);
  std::vector<std::int64_t> parent(size, -1);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  g[grid.index(start)] = 0;
  open.emplace(octileDistance(start, goal, resolution), grid.index(start));
  std::size_t expansions = 0;
  bool found = false;
  while (!open.empty()) {
    if (expansions >= options_.max_expansions) {
      exhausted = true;
      break;
    }
    const auto [f, index] = open.top();
    open.pop();
    const Key k = grid.keyAt(index);
    if (f > g[index] + octileDistance(k, goal, resolution) + 1e-9) continue;  // stale entry
    if (k == goal) {
      found = true;
      break;
    }
    ++expansions;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Key step(dx, dy, dz);
          if (step == Key::Zero() || !movePassable(grid, k, step)) continue;
          const Key next = k + step;
          const std::size_t n = grid.index(next);
          const double through = g[index] + resolution * std::sqrt(step.squaredNorm());
          if (through < g[n]) {
            g[n] = through;
            parent[n] = static_cast<std::int64_t>(index);
            open.emplace(through + octileDistance(next, goal, resolution), n);
          }
        }
      }
    }
  }
  if (!found) return std::nullopt;

  // Cell centres strictly between the endpoint cells, in flying order.
  std::vector<Vec3> centers;
  for (std::int64_t at = parent[grid.index(goal)];
       at >= 0 && static_cast<std::size_t>(at) != grid.index(start); at = parent[at]) {
    centers.push_back(grid.centerOf(grid.keyAt(static_cast<std::size_t>(at))));
  }
  std::reverse(centers.begin(), centers.end());
  return centers;
}

bool PathCost::passable(SearchGrid& grid, const Key& key) {
  if (!grid.contains(key)) return false;
  std::uint8_t& s = grid.status[grid.index(key)];
  if (s == 1) s = cellFree(key, grid.centerOf(key)) ? 2 : 0;
  return s == 2;
}

bool PathCost::movePassable(SearchGrid& grid, const Key& from, const Key& step) {
  for (int mask = 1; mask < 8; ++mask) {
    Key partial = Key::Zero();
    bool valid = true;
    for (int axis = 0; axis < 3; ++axis) {
      if (mask & (1 << axis)) {
        if (step[axis] == 0) valid = false;
        partial[axis] = step[axis];
      }
    }
    if (valid && !passable(grid, from + partial)) return false;
  }
  return true;
}

}  // namespace surfscout
