// What the octomap plugin adds to the VolumetricMap contract (that part is the
// conformance suite's): its cross-parameter rule, its box checks, the .bt
// format, discretised vs per-pixel insertion, occupied cells that rays do not
// free, and frontier cluster filtering.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <set>
#include <string>
#include <tuple>

#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/volumetric_map.hpp"

namespace surfscout {
namespace {

using testing::HasSubstr;

const Aabb kBox_W{Vec3(-10, -10, -6), Vec3(10, 10, 6)};

class OctomapMapTest : public testing::Test {
 protected:
  void SetUp() override {
    const auto library = std::filesystem::path(SURFSCOUT_PLUGIN_DIR) / "libsurfscout_octomap.so";
    ASSERT_TRUE(host_.loadLibrary(library))
        << library << ": " << (host_.errors().empty() ? "" : host_.errors().front().reason);
  }

  /// The default parameters with `name` set to `value`.
  std::unique_ptr<VolumetricMap> create(const std::string& name = "", ParamValue value = {}) {
    PluginChoice choice = defaultChoice(host_.registry(), VolumetricMap::kInterfaceName, "octomap");
    auto params = std::make_shared<ParamSet>(*choice.params);
    if (!name.empty()) params->values.at(name) = std::move(value);
    choice.params = params;
    return host_.registry().create<VolumetricMap>(choice);
  }

  PluginHost host_;
};

/// A 64x48 camera at the origin facing +x of W, every pixel seeing a wall 4 m away.
DepthImage wallFrame() {
  DepthImage image;
  image.intrinsics = CameraIntrinsics{
      64,   48,  32.0 / std::tan(std::numbers::pi / 4), 24.0 / std::tan(std::numbers::pi / 6),
      31.5, 23.5};
  image.min_range_m = 0.3;
  image.max_range_m = 8.0;
  image.T_W_C.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  image.T_W_C.translation() = Vec3(0.113, -0.071, 0.047);
  image.depth_m.assign(64 * 48, 4.0f);
  return image;
}

std::set<std::tuple<double, double, double>> cellsIn(const VolumetricMap& map, CellState state) {
  std::set<std::tuple<double, double, double>> result;
  for (const MapCell& c : map.cells(kBox_W)) {
    if (c.state == state) result.emplace(c.center_W.x(), c.center_W.y(), c.center_W.z());
  }
  return result;
}

TEST_F(OctomapMapTest, OccupancyThresholdOutsideTheClampsIsRejectedWithContext) {
  try {
    create("occupancy_threshold", 0.98);
    FAIL() << "expected ParamError";
  } catch (const ParamError& e) {
    EXPECT_THAT(e.what(), HasSubstr("occupancy_threshold = 0.98"));
    EXPECT_THAT(e.what(), HasSubstr("clamp_max (0.97)"));
  }
}

TEST_F(OctomapMapTest, BoxWithoutACellCentreIsRejected) {
  EXPECT_THROW(create()->setup(Aabb{Vec3(0.01, 0.01, 0.01), Vec3(0.02, 0.02, 0.02)}), SceneError);
  EXPECT_THROW(create()->setup(Aabb{Vec3(1, 1, 1), Vec3(0, 2, 2)}), SceneError);
  EXPECT_THROW(create()->setup(Aabb{Vec3(0, 0, 0), Vec3(1e6, 1, 1)}), SceneError);
}

TEST_F(OctomapMapTest, SavesAnOctomapBinaryFile) {
  auto map = create();
  map->setup(kBox_W);
  map->integrate(wallFrame());
  const auto path = std::filesystem::path(testing::TempDir()) / "octomap_map_test.bt";
  map->save(path);
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_THAT(header, HasSubstr("Octomap OcTree binary file"));
  std::filesystem::remove(path);
}

TEST_F(OctomapMapTest, DiscretisedInsertionMarksTheSameReturnsAndNearlyTheSameFreeSpace) {
  auto discretised = create();
  auto per_pixel = create("discretize", false);
  for (auto* map : {discretised.get(), per_pixel.get()}) {
    map->setup(kBox_W);
    map->integrate(wallFrame());
  }
  EXPECT_EQ(cellsIn(*discretised, CellState::kOccupied), cellsIn(*per_pixel, CellState::kOccupied));
  const auto free_discretised = cellsIn(*discretised, CellState::kFree);
  const auto free_per_pixel = cellsIn(*per_pixel, CellState::kFree);
  ASSERT_FALSE(free_per_pixel.empty());
  std::size_t shared = 0;
  for (const auto& c : free_discretised) shared += free_per_pixel.count(c);
  EXPECT_GT(static_cast<double>(shared), 0.95 * static_cast<double>(free_per_pixel.size()));
  EXPECT_GT(static_cast<double>(shared), 0.95 * static_cast<double>(free_discretised.size()));
}

TEST_F(OctomapMapTest, FrontierClustersBelowTheMinimumSizeAreDropped) {
  auto all = create("frontier_min_cluster_size", 1LL);
  auto none = create("frontier_min_cluster_size", 1000000LL);
  for (auto* map : {all.get(), none.get()}) {
    map->setup(kBox_W);
    map->integrate(wallFrame());
  }
  const auto clusters = all->frontierClusters(kBox_W);
  ASSERT_FALSE(clusters.empty());
  std::size_t largest = 0;
  for (const auto& c : clusters) largest = std::max(largest, c.cells_W.size());
  EXPECT_LT(largest, 1000000u);
  EXPECT_TRUE(none->frontierClusters(kBox_W).empty());
}

TEST_F(OctomapMapTest, RaysPassingThroughAnOccupiedCellLeaveItOccupiedUnlessAskedOtherwise) {
  // The wall's cells, then rays through them to a wall further away: the
  // grazing-ray case in its plainest form (a static world cannot do this).
  auto kept = create();
  auto freed = create("keep_occupied", false);
  DepthImage further = wallFrame();
  further.depth_m.assign(further.depth_m.size(), 6.0f);
  std::set<std::tuple<double, double, double>> wall;
  for (auto* map : {kept.get(), freed.get()}) {
    map->setup(kBox_W);
    map->integrate(wallFrame());
    wall = cellsIn(*map, CellState::kOccupied);
    for (int i = 0; i < 3; ++i) map->integrate(further);
  }
  ASSERT_FALSE(wall.empty());
  const auto still_kept = cellsIn(*kept, CellState::kOccupied);
  const auto still_freed = cellsIn(*freed, CellState::kOccupied);
  std::size_t kept_count = 0, freed_count = 0;
  for (const auto& c : wall) {
    kept_count += still_kept.count(c);
    freed_count += still_freed.count(c);
  }
  EXPECT_EQ(kept_count, wall.size());
  EXPECT_LT(static_cast<double>(freed_count), 0.5 * static_cast<double>(wall.size()));
}

}  // namespace
}  // namespace surfscout
