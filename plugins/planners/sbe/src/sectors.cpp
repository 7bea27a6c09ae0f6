#include "sectors.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

namespace surfscout {
namespace {

// Cell counts are ceil(extent / size); the slack keeps 20 m / 10 m at 2.
constexpr double kCountSlack = 1e-9;

/// A sector's layer: the sectors of one height band share their min corner z.
double layerOf(const Sector& sector) { return sector.box_W.min.z(); }

using Index = Eigen::Vector3i;

int cellsAlong(double extent_m, double size_m) {
  return std::max(1, static_cast<int>(std::ceil(extent_m / size_m - kCountSlack)));
}

Aabb boundsOf(const std::vector<Sector>& sectors) {
  Aabb bounds{sectors.front().box_W.min, sectors.front().box_W.max};
  for (const Sector& sector : sectors) {
    bounds.min = bounds.min.cwiseMin(sector.box_W.min);
    bounds.max = bounds.max.cwiseMax(sector.box_W.max);
  }
  return bounds;
}

/// sectorContaining with the sectors' outer max corner precomputed.
int findSector(const std::vector<Sector>& sectors, const Vec3& outer_max_W, const Vec3& p_W) {
  for (const Sector& sector : sectors) {
    bool inside = true;
    for (int a = 0; a < 3 && inside; ++a) {
      const double hi = sector.box_W.max[a];
      inside =
          p_W[a] >= sector.box_W.min[a] && (p_W[a] < hi || (hi == outer_max_W[a] && p_W[a] <= hi));
    }
    if (inside) return sector.id;
  }
  return -1;
}

/// Dense coarse grid over the sectors' bounding box, x fastest.
class CoarseGrid {
 public:
  CoarseGrid(const Aabb& bounds_W, double cell_m) : bounds_W_(bounds_W), cell_m_(cell_m) {
    for (int a = 0; a < 3; ++a) dims_[a] = cellsAlong(bounds_W.size()[a], cell_m);
  }

  const Index& dims() const { return dims_; }
  int size() const { return dims_.prod(); }
  int flat(const Index& i) const { return (i.z() * dims_.y() + i.y()) * dims_.x() + i.x(); }
  Index unflat(int f) const {
    return Index(f % dims_.x(), (f / dims_.x()) % dims_.y(), f / (dims_.x() * dims_.y()));
  }
  bool inside(const Index& i) const {
    return (i.array() >= 0).all() && (i.array() < dims_.array()).all();
  }
  /// The cell holding p_W, points on the max faces going to the last cell.
  Index indexOf(const Vec3& p_W) const {
    const Index raw = ((p_W - bounds_W_.min) / cell_m_).array().floor().cast<int>();
    return raw.cwiseMax(0).cwiseMin(dims_ - Index::Ones());
  }
  /// The cell's box clipped to the bounds (the last cells may stick out).
  Aabb box(const Index& i) const {
    const Vec3 lo = bounds_W_.min + i.cast<double>() * cell_m_;
    return Aabb{lo, (lo + Vec3::Constant(cell_m_)).cwiseMin(bounds_W_.max)};
  }

 private:
  Aabb bounds_W_;
  double cell_m_;
  Index dims_ = Index::Zero();
};

/// The coarse cells holding an occupied map cell; the sectors of graph that
/// hold one get has_structure. One map query per coarse layer bounds the
/// memory of cells() on big boxes.
std::vector<bool> blockedCells(const VolumetricMap& map, const Aabb& bounds, const CoarseGrid& grid,
                               SectorGraph& graph) {
  std::vector<bool> blocked(static_cast<std::size_t>(grid.size()), false);
  for (int z = 0; z < grid.dims().z(); ++z) {
    Aabb layer = bounds;
    layer.min.z() = bounds.min.z() + z * graph.cell_size_m;
    layer.max.z() = std::min(bounds.max.z(), layer.min.z() + graph.cell_size_m);
    for (const MapCell& cell : map.cells(layer)) {
      if (cell.state != CellState::kOccupied) continue;
      blocked[grid.flat(grid.indexOf(cell.center_W))] = true;
      // By the fine cell, not its coarse cell: a coarse cell can straddle two
      // layers of sectors, and structure just below a layer's floor would
      // count in the empty layer above it.
      const int s = findSector(graph.sectors, bounds.max, cell.center_W);
      if (s >= 0) graph.sectors[s].has_structure = true;
    }
  }
  return blocked;
}

/// Adds the free coarse cells to graph as vertices with their face
/// neighbours; returns the vertex of each cell, -1 for blocked ones.
std::vector<int> addVertices(const CoarseGrid& grid, const std::vector<bool>& blocked,
                             SectorGraph& graph) {
  std::vector<int> vertex_of(static_cast<std::size_t>(grid.size()), -1);
  std::vector<int> cell_of_vertex;
  for (int f = 0; f < grid.size(); ++f) {
    if (blocked[f]) continue;
    vertex_of[f] = static_cast<int>(graph.vertices_W.size());
    graph.vertices_W.push_back(grid.box(grid.unflat(f)).center());
    cell_of_vertex.push_back(f);
  }
  graph.neighbours.resize(graph.vertices_W.size());
  for (std::size_t v = 0; v < graph.vertices_W.size(); ++v) {
    const Index i = grid.unflat(cell_of_vertex[v]);
    for (int a = 0; a < 3; ++a) {
      for (int sign : {-1, 1}) {
        Index j = i;
        j[a] += sign;
        if (grid.inside(j) && vertex_of[grid.flat(j)] >= 0) {
          graph.neighbours[v].push_back(vertex_of[grid.flat(j)]);
        }
      }
    }
  }
  return vertex_of;
}

/// Fills vertex_W, has_free and sector_vertex of the sectors of graph from
/// their member cells.
void placeSectorVertices(const Aabb& bounds, const CoarseGrid& grid,
                         const std::vector<int>& vertex_of, SectorGraph& graph) {
  // Members of a sector: the coarse cells whose centre it contains; a sector
  // thinner than a cell that contains no centre takes the cell of its own centre.
  std::vector<std::vector<int>> members(graph.sectors.size());
  for (int f = 0; f < grid.size(); ++f) {
    const int s = findSector(graph.sectors, bounds.max, grid.box(grid.unflat(f)).center());
    if (s >= 0) members[s].push_back(f);
  }
  for (std::size_t s = 0; s < graph.sectors.size(); ++s) {
    if (members[s].empty())
      members[s].push_back(grid.flat(grid.indexOf(graph.sectors[s].box_W.center())));
    Vec3 mean = Vec3::Zero();
    int free_cells = 0;
    for (int f : members[s]) {
      if (vertex_of[f] < 0) continue;
      mean += graph.vertices_W[vertex_of[f]];
      ++free_cells;
    }
    Sector& sector = graph.sectors[s];
    sector.has_free = free_cells > 0;
    sector.vertex_W = sector.box_W.center();
    if (!sector.has_free) continue;
    mean /= free_cells;
    double best = kInf;
    for (int f : members[s]) {
      if (vertex_of[f] < 0) continue;
      const double d = (graph.vertices_W[vertex_of[f]] - mean).squaredNorm();
      if (d < best) {
        best = d;
        graph.sector_vertex[s] = vertex_of[f];
      }
    }
    sector.vertex_W = graph.vertices_W[graph.sector_vertex[s]];
  }
}

}  // namespace

std::vector<Sector> makeSectors(const Aabb& box_W, const Vec3& sector_size_m) {
  if (box_W.empty() || !(box_W.volume() > 0)) {
    throw std::invalid_argument("makeSectors: the box must have a positive volume");
  }
  for (int a = 0; a < 3; ++a) {
    if (!(sector_size_m[a] > 0) || !std::isfinite(sector_size_m[a])) {
      throw std::invalid_argument("makeSectors: sector_size_m[" + std::to_string(a) +
                                  "] = " + std::to_string(sector_size_m[a]) +
                                  ": must be a positive finite length");
    }
  }
  Index counts;
  for (int a = 0; a < 3; ++a) counts[a] = cellsAlong(box_W.size()[a], sector_size_m[a]);
  std::vector<Sector> sectors;
  sectors.reserve(static_cast<std::size_t>(counts.prod()));
  for (int z = 0; z < counts.z(); ++z) {
    for (int y = 0; y < counts.y(); ++y) {
      for (int x = 0; x < counts.x(); ++x) {
        const Vec3 lo = box_W.min + Index(x, y, z).cast<double>().cwiseProduct(sector_size_m);
        Sector sector;
        sector.id = static_cast<int>(sectors.size());
        sector.box_W = Aabb{lo, (lo + sector_size_m).cwiseMin(box_W.max)};
        sector.vertex_W = sector.box_W.center();
        sector.has_free = true;
        sectors.push_back(sector);
      }
    }
  }
  return sectors;
}

int sectorContaining(const std::vector<Sector>& sectors, const Vec3& p_W) {
  if (sectors.empty()) return -1;
  return findSector(sectors, boundsOf(sectors).max, p_W);
}

double adjacencyCellSize(double map_resolution_m, double min_cell_size_m) {
  if (!(map_resolution_m > 0) || !std::isfinite(map_resolution_m)) {
    throw std::invalid_argument(
        "adjacencyCellSize: map_resolution_m = " + std::to_string(map_resolution_m) +
        ": must be a positive finite length");
  }
  if (!(min_cell_size_m >= 0) || !std::isfinite(min_cell_size_m)) {
    throw std::invalid_argument(
        "adjacencyCellSize: adjacency_resolution_m = " + std::to_string(min_cell_size_m) +
        ": must be a non-negative finite length");
  }
  double size_m = map_resolution_m;
  // Relative slack: 0.3 * 8 must count as reaching 2.4.
  while (size_m < min_cell_size_m * (1 - 1e-9)) size_m *= 2;
  return size_m;
}

SectorGraph buildSectorGraph(const VolumetricMap& map, const std::vector<Sector>& sectors,
                             const SectorGraphOptions& options) {
  SectorGraph graph;
  graph.sectors = sectors;
  graph.sector_vertex.assign(sectors.size(), -1);
  if (sectors.empty()) return graph;
  for (std::size_t s = 0; s < sectors.size(); ++s) {
    if (sectors[s].id != static_cast<int>(s)) {
      throw std::invalid_argument("buildSectorGraph: sectors[" + std::to_string(s) +
                                  "].id = " + std::to_string(sectors[s].id) +
                                  ": ids must be the indices (as makeSectors numbers them)");
    }
  }
  graph.cell_size_m = adjacencyCellSize(map.resolution(), options.adjacency_resolution_m);
  const Aabb bounds = boundsOf(sectors);
  const CoarseGrid grid(bounds, graph.cell_size_m);
  const std::vector<bool> blocked = blockedCells(map, bounds, grid, graph);
  const std::vector<int> vertex_of = addVertices(grid, blocked, graph);
  placeSectorVertices(bounds, grid, vertex_of, graph);
  return graph;
}

std::vector<std::vector<double>> sectorDistances(const SectorGraph& graph) {
  const std::size_t n = graph.sectors.size();
  std::vector<std::vector<double>> distances(n, std::vector<double>(n, kInf));
  using Entry = std::pair<double, int>;
  std::vector<double> dist(graph.vertices_W.size());
  for (std::size_t s = 0; s < n; ++s) {
    distances[s][s] = 0;
    const int source = graph.sector_vertex[s];
    if (source < 0) continue;
    std::fill(dist.begin(), dist.end(), kInf);
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    dist[source] = 0;
    open.emplace(0.0, source);
    while (!open.empty()) {
      const auto [d, v] = open.top();
      open.pop();
      if (d > dist[v]) continue;
      for (int w : graph.neighbours[v]) {
        const double through = d + (graph.vertices_W[w] - graph.vertices_W[v]).norm();
        if (through < dist[w]) {
          dist[w] = through;
          open.emplace(through, w);
        }
      }
    }
    for (std::size_t t = 0; t < n; ++t) {
      if (t != s && graph.sector_vertex[t] >= 0) distances[s][t] = dist[graph.sector_vertex[t]];
    }
  }
  return distances;
}

std::vector<std::vector<double>> layerMajorDistances(
    const std::vector<std::vector<double>>& distances, const std::vector<Sector>& sectors) {
  if (distances.size() != sectors.size()) {
    throw std::invalid_argument("layerMajorDistances: " + std::to_string(distances.size()) +
                                " rows of distances for " + std::to_string(sectors.size()) +
                                " sectors");
  }
  double change_cost_m = 1;
  for (const auto& row : distances) {
    if (row.size() != sectors.size()) {
      throw std::invalid_argument("layerMajorDistances: the distance matrix is not square");
    }
    double longest = 0;
    for (const double d : row) {
      if (std::isfinite(d)) longest = std::max(longest, d);
    }
    change_cost_m += longest;
  }
  std::vector<std::vector<double>> out = distances;
  for (std::size_t i = 0; i < sectors.size(); ++i) {
    for (std::size_t j = 0; j < sectors.size(); ++j) {
      if (layerOf(sectors[i]) != layerOf(sectors[j])) out[i][j] += change_cost_m;
    }
  }
  return out;
}

void structureFirstWithinLayers(std::vector<int>& order, const std::vector<Sector>& sectors) {
  const auto sector = [&](int id) -> const Sector& {
    return sectors.at(static_cast<std::size_t>(id));
  };
  for (auto run = order.begin(); run != order.end();) {
    const double layer = layerOf(sector(*run));
    const auto end =
        std::find_if(run, order.end(), [&](int id) { return layerOf(sector(id)) != layer; });
    std::stable_partition(run, end, [&](int id) { return sector(id).has_structure; });
    run = end;
  }
}

std::vector<int> sectorOrder(int current_sector, const std::vector<int>& unvisited,
                             const std::vector<std::vector<double>>& distances, TourSolver& solver,
                             double budget_s) {
  const int n = static_cast<int>(distances.size());
  for (const auto& row : distances) {
    if (static_cast<int>(row.size()) != n) {
      throw std::invalid_argument("sectorOrder: the distance matrix is not square");
    }
  }
  const auto check = [n](int id, const std::string& what) {
    if (id < 0 || id >= n) {
      throw std::invalid_argument("sectorOrder: " + what + " = " + std::to_string(id) +
                                  " is not a sector id in [0, " + std::to_string(n) + ")");
    }
  };
  check(current_sector, "current_sector");
  std::vector<int> ids{current_sector};
  std::vector<bool> listed(static_cast<std::size_t>(n), false);
  listed[current_sector] = true;
  for (int id : unvisited) {
    check(id, "unvisited sector");
    if (listed[id]) continue;
    listed[id] = true;
    ids.push_back(id);
  }
  if (ids.size() == 1) return {};

  TourProblem problem;
  problem.num_nodes = static_cast<int>(ids.size());
  problem.cost = [&ids, &distances](int a, int b) {
    const double d = distances[ids[a]][ids[b]];
    return std::isfinite(d) ? d : kUnreachableSectorCostM;
  };
  problem.start = 0;
  const TourResult result = solver.solve(problem, budget_s);
  if (result.status == TourStatus::kInvalid) {
    throw std::runtime_error("sectorOrder: the tour solver rejected the sector tour: " +
                             result.message);
  }
  std::vector<int> order;
  order.reserve(ids.size() - 1);
  for (std::size_t k = 1; k < result.order.size(); ++k) order.push_back(ids[result.order[k]]);
  return order;
}

}  // namespace surfscout
