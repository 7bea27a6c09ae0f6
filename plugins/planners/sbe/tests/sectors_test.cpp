// Sector visitation order (surfscout/sectors.hpp): the tiling, the coarse
// adjacency graph over a dense GridMap double, its metric closure, and the
// open Hamiltonian path through the tour solver plugins.
#include "sectors.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>

#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/testing/grid_map_double.hpp"

namespace surfscout {
namespace {

using conformance::GridMap;

TEST(MakeSectors, TilesTheBoxXFastest) {
  const Aabb box{Vec3(0, 0, 0), Vec3(20, 20, 10)};
  const auto sectors = makeSectors(box, Vec3(10, 10, 5));
  ASSERT_EQ(sectors.size(), 8u);
  double volume = 0;
  for (std::size_t s = 0; s < sectors.size(); ++s) {
    EXPECT_EQ(sectors[s].id, static_cast<int>(s));
    EXPECT_EQ(sectors[s].box_W.size(), Vec3(10, 10, 5));
    EXPECT_EQ(sectors[s].vertex_W, sectors[s].box_W.center());
    EXPECT_TRUE(sectors[s].has_free);
    volume += sectors[s].box_W.volume();
  }
  EXPECT_DOUBLE_EQ(volume, box.volume());
  EXPECT_EQ(sectors[1].box_W.min, Vec3(10, 0, 0));
  EXPECT_EQ(sectors[2].box_W.min, Vec3(0, 10, 0));
  EXPECT_EQ(sectors[4].box_W.min, Vec3(0, 0, 5));
}

TEST(MakeSectors, ClipsTheLastSectorAndRejectsBadSizes) {
  const Aabb box{Vec3(-5, 0, 0), Vec3(20, 10, 5)};
  const auto sectors = makeSectors(box, Vec3(10, 10, 5));
  ASSERT_EQ(sectors.size(), 3u);
  EXPECT_EQ(sectors[2].box_W.min, Vec3(15, 0, 0));
  EXPECT_EQ(sectors[2].box_W.max, Vec3(20, 10, 5));
  // 0.3 m does not divide exactly in binary; 3 sectors, not 4.
  EXPECT_EQ(makeSectors(Aabb{Vec3(0, 0, 0), Vec3(0.9, 0.3, 0.3)}, Vec3(0.3, 0.3, 0.3)).size(), 3u);
  EXPECT_THROW(makeSectors(box, Vec3(10, 0, 5)), std::invalid_argument);
  EXPECT_THROW(makeSectors(Aabb{Vec3(0, 0, 0), Vec3(0, 1, 1)}, Vec3(1, 1, 1)),
               std::invalid_argument);
}

TEST(SectorContaining, HalfOpenExceptAtTheOuterFaces) {
  const auto sectors = makeSectors(Aabb{Vec3(0, 0, 0), Vec3(20, 10, 5)}, Vec3(10, 10, 5));
  EXPECT_EQ(sectorContaining(sectors, Vec3(5, 5, 2)), 0);
  EXPECT_EQ(sectorContaining(sectors, Vec3(10, 5, 2)), 1);
  EXPECT_EQ(sectorContaining(sectors, Vec3(20, 10, 5)), 1);
  EXPECT_EQ(sectorContaining(sectors, Vec3(20.01, 5, 2)), -1);
  EXPECT_EQ(sectorContaining(sectors, Vec3(5, -0.01, 2)), -1);
}

TEST(AdjacencyCellSize, PowerOfTwoMultipleOfTheResolution) {
  EXPECT_NEAR(adjacencyCellSize(0.3, 2.4), 2.4, 1e-12);
  EXPECT_DOUBLE_EQ(adjacencyCellSize(0.25, 2.4), 4.0);
  EXPECT_DOUBLE_EQ(adjacencyCellSize(0.5, 2.4), 4.0);
  EXPECT_DOUBLE_EQ(adjacencyCellSize(0.3, 0.1), 0.3);
  EXPECT_DOUBLE_EQ(adjacencyCellSize(0.3, 0.0), 0.3);
  EXPECT_THROW(adjacencyCellSize(0.0, 2.4), std::invalid_argument);
  EXPECT_THROW(adjacencyCellSize(0.3, -1.0), std::invalid_argument);
}

/// A 0.3 m map of 14.4 x 7.2 x 2.4 m: 6 x 3 x 1 coarse cells of 2.4 m, two
/// sectors of 3 x 3 x 1 of them.
class TwoSectors : public testing::Test {
 protected:
  TwoSectors() : map_(0.3) {
    map_.setup(box_);
    sectors_ = makeSectors(box_, Vec3(7.2, 7.2, 2.4));
  }

  SectorGraph graph() const { return buildSectorGraph(map_, sectors_, SectorGraphOptions{}); }

  /// Occupies the coarse cell (i, j) completely.
  void block(int i, int j) {
    map_.fill(Aabb{Vec3(2.4 * i, 2.4 * j, 0), Vec3(2.4 * (i + 1), 2.4 * (j + 1), 2.4)},
              CellState::kOccupied);
  }

  Aabb box_{Vec3(0, 0, 0), Vec3(14.4, 7.2, 2.4)};
  GridMap map_;
  std::vector<Sector> sectors_;
};

TEST_F(TwoSectors, UnknownSpaceIsFree) {
  const SectorGraph g = graph();
  EXPECT_NEAR(g.cell_size_m, 2.4, 1e-12);
  ASSERT_EQ(g.vertices_W.size(), 18u);
  std::size_t edges = 0;
  for (const auto& n : g.neighbours) edges += n.size();
  EXPECT_EQ(edges, 2u * (5 * 3 + 6 * 2));  // x-adjacent plus y-adjacent pairs
  EXPECT_EQ(g.neighbours[0].size(), 2u);
  ASSERT_EQ(g.sector_vertex.size(), 2u);
  EXPECT_TRUE(g.sectors[0].vertex_W.isApprox(Vec3(3.6, 3.6, 1.2), 1e-12));
  EXPECT_TRUE(g.sectors[1].vertex_W.isApprox(Vec3(10.8, 3.6, 1.2), 1e-12));
  const auto d = sectorDistances(g);
  EXPECT_NEAR(d[0][1], 7.2, 1e-9);
  EXPECT_NEAR(d[1][0], 7.2, 1e-9);
  EXPECT_EQ(d[0][0], 0.0);
}

TEST_F(TwoSectors, OneOccupiedFineCellBlocksACoarseCellAndPathsGoAround) {
  map_.setState(Vec3(7.35, 0.15, 0.15), CellState::kOccupied);  // corner of coarse cell (3, 0)
  block(3, 1);
  map_.fill(Aabb{Vec3(9.6, 4.8, 0), Vec3(14.4, 7.2, 2.4)}, CellState::kFree);  // free like unknown
  const SectorGraph g = graph();
  EXPECT_EQ(g.vertices_W.size(), 16u);
  // (1,1) -> (2,1) -> (2,2) -> (3,2) -> (4,2) -> (4,1): five steps.
  EXPECT_NEAR(sectorDistances(g)[0][1], 5 * 2.4, 1e-9);
}

TEST_F(TwoSectors, OneOccupiedFineCellMarksItsSectorAsHoldingStructure) {
  EXPECT_FALSE(graph().sectors[1].has_structure);
  map_.setState(Vec3(10.05, 6.45, 2.25), CellState::kOccupied);
  const SectorGraph g = graph();
  EXPECT_FALSE(g.sectors[0].has_structure);
  EXPECT_TRUE(g.sectors[1].has_structure);
}

TEST_F(TwoSectors, AWallMakesSectorsUnreachable) {
  for (int j = 0; j < 3; ++j) block(3, j);
  const auto d = sectorDistances(graph());
  EXPECT_EQ(d[0][1], kInf);
  EXPECT_EQ(d[1][0], kInf);
}

TEST_F(TwoSectors, ASectorWithoutFreeSpaceHasNoVertex) {
  map_.fill(sectors_[1].box_W, CellState::kOccupied);
  const SectorGraph g = graph();
  EXPECT_FALSE(g.sectors[1].has_free);
  EXPECT_EQ(g.sector_vertex[1], -1);
  EXPECT_EQ(g.sectors[1].vertex_W, sectors_[1].box_W.center());
  EXPECT_TRUE(g.sectors[0].has_free);
  const auto d = sectorDistances(g);
  EXPECT_EQ(d[0][1], kInf);
  EXPECT_EQ(d[1][0], kInf);
  EXPECT_EQ(d[1][1], 0.0);
}

TEST_F(TwoSectors, VertexIsTheFreeCellNearestTheMeanLowestIndexOnTies) {
  block(1, 1);  // the centre: the ring's mean is still the centre
  EXPECT_TRUE(graph().sectors[0].vertex_W.isApprox(Vec3(3.6, 1.2, 1.2), 1e-12));
  block(1, 0);
  block(0, 0);
  block(2, 0);  // free: (0,1), (2,1), (0,2), (1,2), (2,2); mean (1, 1.6)
  EXPECT_TRUE(graph().sectors[0].vertex_W.isApprox(Vec3(3.6, 6.0, 1.2), 1e-12));
}

TEST(SectorGraph, ASectorHoldingNoCellCentreTakesTheCellOfItsCentre) {
  // 2 m sectors over 2.4 m cells: no cell centre lies in [4, 6).
  GridMap map(0.3);
  const Aabb box{Vec3(0, 0, 0), Vec3(9, 2.4, 2.4)};
  map.setup(box);
  const auto sectors = makeSectors(box, Vec3(2, 2.4, 2.4));
  ASSERT_EQ(sectors.size(), 5u);
  const SectorGraph g = buildSectorGraph(map, sectors, SectorGraphOptions{});
  for (const Sector& s : g.sectors) EXPECT_TRUE(s.has_free) << "sector " << s.id;
  EXPECT_TRUE(g.sectors[2].vertex_W.isApprox(Vec3(6.0, 1.2, 1.2), 1e-12));
  EXPECT_EQ(g.sector_vertex[2], g.sector_vertex[3]);
  EXPECT_EQ(sectorDistances(g)[2][3], 0.0);
}

TEST(SectorGraph, StructureBelongsToTheSectorHoldingTheFineCellNotItsCoarseCell) {
  // 2 m sectors over 2.4 m cells: the coarse cell [2.4, 4.8) has its centre
  // in sector 1 ([2, 4)) and reaches into sector 2 ([4, 6)).
  GridMap map(0.3);
  const Aabb box{Vec3(0, 0, 0), Vec3(9, 2.4, 2.4)};
  map.setup(box);
  map.setState(Vec3(4.35, 1.05, 1.05), CellState::kOccupied);
  const SectorGraph g = buildSectorGraph(map, makeSectors(box, Vec3(2, 2.4, 2.4)), {});
  EXPECT_FALSE(g.sectors[1].has_structure);
  EXPECT_TRUE(g.sectors[2].has_structure);
  for (const int s : {0, 3, 4}) EXPECT_FALSE(g.sectors[s].has_structure) << "sector " << s;
}

class SectorOrder : public testing::Test {
 protected:
  void SetUp() override {
    for (const char* library : {"libsurfscout_two_opt.so", "libsurfscout_gtsp_two_opt.so"}) {
      const auto path = std::filesystem::path(SURFSCOUT_PLUGIN_DIR) / library;
      ASSERT_TRUE(host_.loadLibrary(path))
          << path << ": " << (host_.errors().empty() ? "" : host_.errors().back().reason);
    }
  }

  std::unique_ptr<TourSolver> make(const std::string& name) {
    auto solver = host_.registry().create<TourSolver>(
        defaultChoice(host_.registry(), TourSolver::kInterfaceName, name));
    solver->setup(Rng(1));
    return solver;
  }

  /// |x_i - x_j| for sectors on a line.
  static std::vector<std::vector<double>> line(const std::vector<double>& x) {
    std::vector<std::vector<double>> d(x.size(), std::vector<double>(x.size()));
    for (std::size_t i = 0; i < x.size(); ++i) {
      for (std::size_t j = 0; j < x.size(); ++j) d[i][j] = std::abs(x[i] - x[j]);
    }
    return d;
  }

  PluginHost host_;
};

TEST_F(SectorOrder, OpenPathFromTheCurrentSector) {
  for (const char* name : {"two_opt", "gtsp_two_opt"}) {
    auto solver = make(name);
    const auto d = line({0, 1, 2, 3, 10});
    // From 1: 0 first (1 + 10 = 11 in all) beats 2, 3, 10 then back to 0 (19).
    EXPECT_EQ(sectorOrder(1, {4, 0, 3, 2, 1}, d, *solver, 1.0), (std::vector<int>{0, 2, 3, 4}))
        << name;
    EXPECT_EQ(sectorOrder(0, {3, 1, 2}, d, *solver, 1.0), (std::vector<int>{1, 2, 3})) << name;
    EXPECT_TRUE(sectorOrder(2, {2}, d, *solver, 1.0).empty());
    EXPECT_TRUE(sectorOrder(2, {}, d, *solver, 1.0).empty());
  }
}

TEST_F(SectorOrder, UnreachableSectorsComeLast) {
  auto solver = make("two_opt");
  auto d = line({0, 1, 2, 3});
  for (int i = 0; i < 4; ++i) {
    if (i != 1) d[1][i] = d[i][1] = kInf;
  }
  EXPECT_EQ(sectorOrder(0, {1, 2, 3}, d, *solver, 1.0), (std::vector<int>{2, 3, 1}));
}

/// Distances between the centres of the sectors' boxes.
std::vector<std::vector<double>> centreDistances(const std::vector<Sector>& sectors) {
  std::vector<std::vector<double>> d(sectors.size(), std::vector<double>(sectors.size()));
  for (std::size_t i = 0; i < sectors.size(); ++i) {
    for (std::size_t j = 0; j < sectors.size(); ++j) {
      d[i][j] = (0.5 * (sectors[i].box_W.min + sectors[i].box_W.max) -
                 0.5 * (sectors[j].box_W.min + sectors[j].box_W.max))
                    .norm();
    }
  }
  return d;
}

TEST_F(SectorOrder, LayerByLayerVisitsEachLayerInOneRunTheRobotsFirst) {
  // Three layers of two sectors, 10 m across and 5 m up, the top one clipped
  // to 2 m: ids 0 1 (z 0-5), 2 3 (z 5-10), 4 5 (z 10-12).
  const auto sectors = makeSectors(Aabb{Vec3(0, 0, 0), Vec3(20, 10, 12)}, Vec3(10, 10, 5));
  ASSERT_EQ(sectors.size(), 6u);
  auto d = centreDistances(sectors);
  auto solver = make("two_opt");
  const auto layer = [](int id) { return id / 2; };
  const auto runs = [&](const std::vector<int>& order, int start) {
    std::vector<int> layers{layer(start)};
    for (const int id : order) {
      if (layer(id) != layers.back()) layers.push_back(layer(id));
    }
    return layers;
  };
  // From the middle layer the shortest open path splits it (2, 4, 5, 3, 1, 0:
  // 32 m, against 42 m for any path that finishes it first).
  EXPECT_GT(runs(sectorOrder(2, {0, 1, 3, 4, 5}, d, *solver, 1.0), 2).size(), 3u);
  for (const int start : {0, 2, 3, 5}) {
    std::vector<int> rest;
    for (int id = 0; id < 6; ++id) {
      if (id != start) rest.push_back(id);
    }
    const auto order = sectorOrder(start, rest, layerMajorDistances(d, sectors), *solver, 1.0);
    ASSERT_EQ(order.size(), 5u) << "from " << start;
    EXPECT_EQ(layer(order.front()), layer(start)) << "from " << start;
    EXPECT_EQ(runs(order, start).size(), 3u) << "from " << start << ": a layer split";
  }
  // The cost per change exceeds any path through the finite distances; an
  // unreachable pair stays unreachable.
  d[0][5] = d[5][0] = std::numeric_limits<double>::infinity();
  const auto layered = layerMajorDistances(d, sectors);
  EXPECT_DOUBLE_EQ(layered[0][1], 10.0);
  EXPECT_TRUE(std::isinf(layered[0][5]));
  EXPECT_GT(layered[0][2] - d[0][2], 5 * 10.0);
  EXPECT_DOUBLE_EQ(layered[0][4] - d[0][4], layered[0][2] - d[0][2]);  // per change, not per layer
  EXPECT_THROW(layerMajorDistances(d, {sectors[0]}), std::invalid_argument);
}

TEST_F(SectorOrder, StructureLeadsWithinEachLayerRun) {
  auto sectors = makeSectors(Aabb{Vec3(0, 0, 0), Vec3(30, 10, 10)}, Vec3(10, 10, 5));
  for (const int id : {1, 5}) sectors[id].has_structure = true;
  std::vector<int> order{0, 1, 2, 5, 4, 3};  // bottom 0 1 2, then top 5 4 3
  structureFirstWithinLayers(order, sectors);
  EXPECT_EQ(order, (std::vector<int>{1, 0, 2, 5, 4, 3}));
}

TEST_F(SectorOrder, RejectsUnknownIds) {
  auto solver = make("two_opt");
  const auto d = line({0, 1, 2});
  EXPECT_THROW(sectorOrder(3, {0}, d, *solver, 1.0), std::invalid_argument);
  EXPECT_THROW(sectorOrder(0, {-1}, d, *solver, 1.0), std::invalid_argument);
}

TEST_F(SectorOrder, FromTheMapToTheOrder) {
  // Four sectors in a row; a block fills the lower two thirds of sector 2's
  // middle column, so its vertex is the gap above it.
  GridMap map(0.3);
  const Aabb box{Vec3(0, 0, 0), Vec3(28.8, 7.2, 2.4)};
  map.setup(box);
  map.fill(Aabb{Vec3(16.8, 0, 0), Vec3(19.2, 4.8, 2.4)}, CellState::kOccupied);
  const auto sectors = makeSectors(box, Vec3(7.2, 7.2, 2.4));
  const auto d = sectorDistances(buildSectorGraph(map, sectors, SectorGraphOptions{}));
  EXPECT_NEAR(d[0][1], 7.2, 1e-9);
  EXPECT_NEAR(d[1][2], 4 * 2.4, 1e-9);
  EXPECT_NEAR(d[2][3], 4 * 2.4, 1e-9);
  EXPECT_NEAR(d[1][3], 8 * 2.4, 1e-9);  // around the block through (7, 2)
  auto solver = make("gtsp_two_opt");
  EXPECT_EQ(sectorOrder(0, {3, 2, 1}, d, *solver, 1.0), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(sectorOrder(2, {0, 1, 3}, d, *solver, 1.0), (std::vector<int>{3, 1, 0}));
}

}  // namespace
}  // namespace surfscout
