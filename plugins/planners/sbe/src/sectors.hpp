#pragma once
// Sector visitation order (Song & Jo 2018, IV.A): the box is cut into equal
// sectors; a sparse adjacency graph of coarse free cells, with unknown space
// treated as free, gives shortest-path distances between sector vertices (the
// metric closure), and an open Hamiltonian path from the current sector orders
// the rest.
//
// The paper's graph has free octree nodes of at least θ_adj-res as vertices,
// linked by face adjacency across octree levels. Through the VolumetricMap
// interface (finest cells only) this builds one coarse level instead: cubes of
// adjacencyCellSize() tiling the sectors' bounding box from its min corner,
// a vertex where no finest cell inside is occupied, edges between face
// neighbours. It is the octree graph with every free node split to the
// threshold size: the same connectivity, more vertices (docs/inspection.md).
//
// Frames: W, metres. Pure functions; thread safe as long as the map is not
// written meanwhile.

#include <limits>
#include <vector>

#include "surfscout/sdk/interfaces/tour_solver.hpp"
#include "surfscout/sdk/interfaces/volumetric_map.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

struct Sector {
  int id = 0;            // index in the makeSectors() result
  Aabb box_W;            // part of the explored box this sector covers
  Vec3 vertex_W;         // centre of its free space (buildSectorGraph), else box centre
  bool has_free = true;  // false when buildSectorGraph found no free coarse cell in it
  /// buildSectorGraph: the centre of an occupied map cell lies in its box.
  bool has_structure = false;
};

/// Tiles box_W with sectors of sector_size_m (the paper's Table I: 10 x 10 x 5 m), from the
/// min corner, x fastest, then y, then z; the last sector along an axis is
/// clipped to the box when the size does not divide it. vertex_W is the box
/// centre and has_free true until buildSectorGraph fills them. Throws
/// std::invalid_argument for an empty box or a non-positive size.
std::vector<Sector> makeSectors(const Aabb& box_W, const Vec3& sector_size_m);

/// Index of the sector containing p_W (half-open boxes, the box's max faces
/// included), or -1 when p_W is in none.
int sectorContaining(const std::vector<Sector>& sectors, const Vec3& p_W);

struct SectorGraphOptions {
  double adjacency_resolution_m = 2.4;  // θ_adj-res: smallest vertex cell
};

/// Edge of the coarse cells: map_resolution_m * 2^k for the smallest k >= 0
/// reaching min_cell_size_m, as octree levels are (0.3 m -> 2.4 m).
double adjacencyCellSize(double map_resolution_m, double min_cell_size_m);

struct SectorGraph {
  double cell_size_m = 0;
  /// Centres of the free coarse cells (clipped to the sectors' bounding box).
  std::vector<Vec3> vertices_W;
  /// neighbours[v]: the face-adjacent free cells of vertex v.
  std::vector<std::vector<int>> neighbours;
  /// The input sectors with vertex_W, has_free and has_structure filled in.
  std::vector<Sector> sectors;
  /// Graph vertex of each sector, -1 when it has no free coarse cell.
  std::vector<int> sector_vertex;
};

/// The coarse adjacency graph over the sectors' bounding box (unknown = free,
/// any occupied finest cell makes a coarse cell non-free). A coarse cell
/// belongs to the sector containing its centre; a sector's vertex is the
/// centre of its free cells nearest to their mean (ties: the lower cell index).
/// Reads the map with VolumetricMap::cells(), one coarse layer at a time.
SectorGraph buildSectorGraph(const VolumetricMap& map, const std::vector<Sector>& sectors,
                             const SectorGraphOptions& options);

/// All-pairs shortest path lengths (m) between sector vertices over the graph
/// (Dijkstra from every sector vertex; edges weigh the distance between cell
/// centres). d[i][i] = 0; +infinity when either sector has no free space or no
/// path joins them.
std::vector<std::vector<double>> sectorDistances(const SectorGraph& graph);

/// Tour costs that finish a layer of sectors before the next: `distances` plus
/// a layer-change cost between sectors of different layers (a layer is the
/// sectors of one min corner z). The cost is per change, not per layer
/// crossed, and exceeds any open path through the finite distances (the sum
/// over sectors of their longest finite distance), so that an open
/// Hamiltonian path over them changes layers as rarely as it can and visits
/// each layer in one run, the start's first: a façade survey's passes, low
/// walls with the robot low, rather than a tour that climbs to wherever the
/// next sector is nearest (5 m up against 10 m across for the paper's
/// sectors). Infinite distances stay infinite. Throws std::invalid_argument
/// when the matrix does not match `sectors`.
std::vector<std::vector<double>> layerMajorDistances(
    const std::vector<std::vector<double>>& distances, const std::vector<Sector>& sectors);

/// The order with each run of consecutive sectors of one layer (min corner z)
/// stably partitioned into those holding structure first, so that structure
/// leads within a layer without splitting the layer's run.
void structureFirstWithinLayers(std::vector<int>& order, const std::vector<Sector>& sectors);

/// Cost of an unreachable pair in the sector tour (the solvers need finite
/// costs): such sectors are visited last.
inline constexpr double kUnreachableSectorCostM = 1e6;

/// The unvisited sectors (ids; the current one, if listed, is skipped) in the
/// order of an open Hamiltonian path from current_sector over `distances`
/// (start fixed, no end, not closed), solved by `solver` within budget_s.
/// Empty when nothing is left. Throws std::invalid_argument for ids outside
/// `distances` and std::runtime_error when the solver returns kInvalid.
std::vector<int> sectorOrder(int current_sector, const std::vector<int>& unvisited,
                             const std::vector<std::vector<double>>& distances, TourSolver& solver,
                             double budget_s);

}  // namespace surfscout
