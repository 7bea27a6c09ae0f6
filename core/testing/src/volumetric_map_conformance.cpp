// Conformance suite for VolumetricMap plugins. Every case builds the plugin with
// its default parameters and feeds it hand-made depth frames of a known scene:
// a camera at kOrigin_W looking along +x of W, seeing either a wall at
// kWallDepth_m (every pixel returns) or nothing (every pixel is a no-return).
// Expected cells are derived from the map's own resolution(): frames are sized
// so that neighbouring pixels are at most half a cell apart at the far end, so
// that even a map casting one ray per endpoint cell crosses every cell of the
// frustum's interior.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "surfscout/sdk/interfaces/volumetric_map.hpp"
#include "surfscout/sdk/lifecycle.hpp"
#include "surfscout/sdk/plugin_defaults.hpp"
#include "surfscout/testing/suites.hpp"

namespace surfscout::conformance {
namespace {

// Off the round numbers so that no probe lands on a cell face of a grid
// anchored at the origin.
const Vec3 kOrigin_W(0.113, -0.071, 0.047);
constexpr double kWallDepth_m = 4.0;
constexpr double kMinRange_m = 0.3;
constexpr double kMaxRange_m = 8.0;
constexpr double kFovHorizontal_rad = std::numbers::pi / 2;
constexpr double kFovVertical_rad = std::numbers::pi / 3;

/// Holds the whole frustum of a camera at kOrigin_W.
Aabb mapBox() { return Aabb{Vec3(-10, -10, -6), Vec3(10, 10, 6)}; }

/// Camera optical axes (z forward, x right, y down) for a camera facing +x of W.
Eigen::Matrix3d forwardRotation() {
  Eigen::Matrix3d R_W_C;
  R_W_C << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return R_W_C;
}

/// Every pixel reads `depth_m`; pixels are at most res/2 apart at depth far_m.
DepthImage frame(float depth_m, double far_m, double res) {
  const double tan_h = std::tan(0.5 * kFovHorizontal_rad);
  const double tan_v = std::tan(0.5 * kFovVertical_rad);
  const int width = static_cast<int>(std::ceil(2 * tan_h * far_m / (0.5 * res)));
  const int height = static_cast<int>(std::ceil(2 * tan_v * far_m / (0.5 * res)));
  DepthImage image;
  image.intrinsics = CameraIntrinsics{width,
                                      height,
                                      0.5 * width / tan_h,
                                      0.5 * height / tan_v,
                                      0.5 * (width - 1),
                                      0.5 * (height - 1)};
  image.min_range_m = kMinRange_m;
  image.max_range_m = kMaxRange_m;
  image.T_W_C = Transform::Identity();
  image.T_W_C.linear() = forwardRotation();
  image.T_W_C.translation() = kOrigin_W;
  image.depth_m.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), depth_m);
  return image;
}

DepthImage wallFrame(const VolumetricMap& map) {
  return frame(static_cast<float>(kWallDepth_m), kWallDepth_m, map.resolution());
}
DepthImage noReturnFrame(const VolumetricMap& map) {
  return frame(DepthImage::kNoReturn, kMaxRange_m, map.resolution());
}

SensorModel sensorModel() {
  SensorModel sensor;
  sensor.fov_horizontal_rad = kFovHorizontal_rad;
  sensor.fov_vertical_rad = kFovVertical_rad;
  sensor.min_range_m = kMinRange_m;
  sensor.max_range_m = kMaxRange_m;
  sensor.T_B_C.linear() = forwardRotation();
  return sensor;
}

/// The configuration whose camera is exactly the frames' camera.
Pose4 cameraPose() { return Pose4{kOrigin_W, 0.0}; }

/// Point at `distance_m` along the optical axis of the frames' camera.
Vec3 onAxis(double distance_m) { return kOrigin_W + distance_m * Vec3::UnitX(); }

std::unique_ptr<VolumetricMap> create(const Registry& registry, const std::string& plugin) {
  return registry.create<VolumetricMap>(
      defaultChoice(registry, VolumetricMap::kInterfaceName, plugin));
}

std::unique_ptr<VolumetricMap> createSetUp(const Registry& registry, const std::string& plugin,
                                           const Aabb& box_W = mapBox()) {
  auto map = create(registry, plugin);
  map->setup(box_W);
  return map;
}

const char* name(CellState state) {
  switch (state) {
    case CellState::kUnknown:
      return "unknown";
    case CellState::kFree:
      return "free";
    case CellState::kOccupied:
      return "occupied";
  }
  return "invalid";
}

testing::AssertionResult hasState(const VolumetricMap& map, const Vec3& p_W, CellState expected) {
  const CellState actual = map.state(p_W);
  if (actual == expected) return testing::AssertionSuccess();
  return testing::AssertionFailure() << "state(" << p_W.transpose() << ") is " << name(actual)
                                     << ", expected " << name(expected);
}

using CellTuple = std::tuple<double, double, double, double, CellState>;

std::vector<CellTuple> tuples(const std::vector<MapCell>& cells) {
  std::vector<CellTuple> result;
  result.reserve(cells.size());
  for (const MapCell& c : cells) {
    result.emplace_back(c.center_W.x(), c.center_W.y(), c.center_W.z(), c.size_m, c.state);
  }
  return result;
}

std::vector<std::vector<double>> flatten(const std::vector<FrontierCluster>& clusters) {
  std::vector<std::vector<double>> result;
  for (const FrontierCluster& cluster : clusters) {
    std::vector<double> values{cluster.center_W.x(), cluster.center_W.y(), cluster.center_W.z()};
    for (const Vec3& c : cluster.cells_W) values.insert(values.end(), {c.x(), c.y(), c.z()});
    result.push_back(std::move(values));
  }
  return result;
}

void rayFreesUpToItsReturn(const Registry& registry, const std::string& plugin) {
  auto map = createSetUp(registry, plugin);
  map->integrate(wallFrame(*map));
  const double res = map->resolution();
  for (double s = 0.5; s < kWallDepth_m - res; s += 0.5 * res) {
    EXPECT_TRUE(hasState(*map, onAxis(s), CellState::kFree)) << "at " << s << " m along the axis";
  }
  EXPECT_TRUE(hasState(*map, onAxis(kWallDepth_m), CellState::kOccupied)) << "the return's cell";
  EXPECT_TRUE(hasState(*map, onAxis(kWallDepth_m + 2 * res), CellState::kUnknown))
      << "behind the wall";
  EXPECT_TRUE(hasState(*map, onAxis(kWallDepth_m + 2.0), CellState::kUnknown)) << "behind the wall";

  // So does an off-axis pixel, halfway between the centre and the image corner.
  const DepthImage image = wallFrame(*map);
  const Vec3 ray_W = image.T_W_C.linear() *
                     image.rayAtUnitDepth(image.intrinsics.width / 4, image.intrinsics.height / 4);
  EXPECT_TRUE(hasState(*map, kOrigin_W + 0.5 * kWallDepth_m * ray_W, CellState::kFree));
  EXPECT_TRUE(hasState(*map, kOrigin_W + kWallDepth_m * ray_W, CellState::kOccupied));
}

void noReturnClearsUpToMaxRange(const Registry& registry, const std::string& plugin) {
  auto map = createSetUp(registry, plugin);
  map->integrate(noReturnFrame(*map));
  const double res = map->resolution();
  for (double s = 0.5; s < kMaxRange_m - res; s += 0.5 * res) {
    EXPECT_TRUE(hasState(*map, onAxis(s), CellState::kFree)) << "at " << s << " m along the axis";
  }
  EXPECT_TRUE(hasState(*map, onAxis(kMaxRange_m + 2 * res), CellState::kUnknown))
      << "beyond the max range";
  std::size_t free = 0;
  for (const MapCell& cell : map->cells(mapBox())) {
    EXPECT_NE(cell.state, CellState::kOccupied) << "cell at " << cell.center_W.transpose();
    if (cell.state == CellState::kFree) ++free;
  }
  EXPECT_GT(free, 0u);
}

void nothingOutsideTheBoxBecomesKnown(const Registry& registry, const std::string& plugin) {
  // The wall lies outside this box; the rays to it still cross the box.
  const Aabb box_W{Vec3(-1.0, -1.5, -1.0), Vec3(2.6, 1.5, 1.0)};
  auto map = createSetUp(registry, plugin, box_W);
  map->integrate(wallFrame(*map));
  const double res = map->resolution();
  EXPECT_TRUE(hasState(*map, onAxis(1.0), CellState::kFree))
      << "free space inside the box along rays whose return lies outside it";
  EXPECT_TRUE(hasState(*map, onAxis(2.0), CellState::kFree));
  EXPECT_TRUE(hasState(*map, onAxis(3.0), CellState::kUnknown));
  EXPECT_TRUE(hasState(*map, onAxis(kWallDepth_m), CellState::kUnknown));
  EXPECT_TRUE(hasState(*map, Vec3(1.0, 2.5, 0.0), CellState::kUnknown));

  const std::vector<MapCell> cells = map->cells(mapBox());
  ASSERT_FALSE(cells.empty());
  for (const MapCell& cell : cells) {
    EXPECT_TRUE(box_W.contains(cell.center_W)) << "cell at " << cell.center_W.transpose();
    EXPECT_DOUBLE_EQ(cell.size_m, res);
  }
}

void cellsTileTheRegion(const Registry& registry, const std::string& plugin) {
  auto map = createSetUp(registry, plugin);
  map->integrate(wallFrame(*map));
  const double res = map->resolution();
  const Aabb region_W{onAxis(1.0) - Vec3(0, 1.0, 0.75), onAxis(4.0) + Vec3(0, 1.0, 0.75)};
  const std::vector<MapCell> cells = map->cells(region_W);

  // Along an axis of length L, a grid of pitch res has floor(L/res) or
  // floor(L/res) + 1 centres inside.
  std::size_t min_count = 1, max_count = 1;
  for (int a = 0; a < 3; ++a) {
    const auto along = static_cast<std::size_t>(std::floor(region_W.size()[a] / res));
    min_count *= along;
    max_count *= along + 1;
  }
  EXPECT_GE(cells.size(), min_count);
  EXPECT_LE(cells.size(), max_count);

  std::set<std::tuple<double, double, double>> centres;
  std::size_t known = 0;
  for (const MapCell& cell : cells) {
    EXPECT_TRUE(region_W.contains(cell.center_W)) << "cell at " << cell.center_W.transpose();
    EXPECT_DOUBLE_EQ(cell.size_m, res);
    EXPECT_TRUE(hasState(*map, cell.center_W, cell.state));
    EXPECT_TRUE(centres.emplace(cell.center_W.x(), cell.center_W.y(), cell.center_W.z()).second)
        << "cell at " << cell.center_W.transpose() << " listed twice";
    if (cell.state != CellState::kUnknown) ++known;
  }
  EXPECT_GT(known, 0u);
  EXPECT_TRUE(map->cells(Aabb{Vec3(20, 20, 20), Vec3(21, 21, 21)}).empty())
      << "a region outside the box";
}

void queriesAreIdempotent(const Registry& registry, const std::string& plugin) {
  auto map = createSetUp(registry, plugin);
  map->integrate(wallFrame(*map));
  const double res = map->resolution();
  const SensorModel sensor = sensorModel();
  const Pose4 q{kOrigin_W + Vec3(0.5, 1.0, 0.2), 0.4};

  const std::vector<MapCell> cells = map->cells(mapBox());
  EXPECT_EQ(tuples(map->cells(mapBox())), tuples(cells));
  const auto clusters = flatten(map->frontierClusters(mapBox()));
  EXPECT_EQ(flatten(map->frontierClusters(mapBox())), clusters);
  const double gain = map->visibleUnknownVolume(q, sensor, mapBox());
  EXPECT_EQ(map->visibleUnknownVolume(q, sensor, mapBox()), gain);
  EXPECT_EQ(map->state(onAxis(2.0)), map->state(onAxis(2.0)));

  // Seeing the same thing again confirms it.
  map->integrate(wallFrame(*map));
  for (double s = 0.5; s < kWallDepth_m - res; s += 0.5 * res) {
    EXPECT_TRUE(hasState(*map, onAxis(s), CellState::kFree)) << "at " << s << " m along the axis";
  }
  EXPECT_TRUE(hasState(*map, onAxis(kWallDepth_m), CellState::kOccupied));
  for (const MapCell& cell : cells) {
    if (cell.state == CellState::kFree) {
      EXPECT_TRUE(hasState(*map, cell.center_W, CellState::kFree));
    }
  }
}

void resetEmptiesTheMap(const Registry& registry, const std::string& plugin) {
  auto map = createSetUp(registry, plugin);
  map->integrate(wallFrame(*map));
  ASSERT_TRUE(hasState(*map, onAxis(2.0), CellState::kFree));
  map->reset();
  for (const MapCell& cell : map->cells(mapBox())) {
    EXPECT_EQ(cell.state, CellState::kUnknown) << "cell at " << cell.center_W.transpose();
  }
  EXPECT_TRUE(hasState(*map, onAxis(kWallDepth_m), CellState::kUnknown));
  EXPECT_TRUE(map->frontierClusters(mapBox()).empty());

  map->integrate(wallFrame(*map));
  EXPECT_TRUE(hasState(*map, onAxis(2.0), CellState::kFree)) << "integrating after reset()";
}

void visibleUnknownVolumeShrinksWithMapping(const Registry& registry, const std::string& plugin) {
  auto map = createSetUp(registry, plugin);
  const SensorModel sensor = sensorModel();
  const Pose4 q = cameraPose();
  const Aabb behind_wall_W{onAxis(kWallDepth_m + 1.0) - Vec3(0, 1, 1),
                           onAxis(kWallDepth_m + 3.0) + Vec3(0, 1, 1)};
  const Aabb behind_camera_W{onAxis(-3.0) - Vec3(0, 1, 1), onAxis(-1.0) + Vec3(0, 1, 1)};

  const double before = map->visibleUnknownVolume(q, sensor, mapBox());
  EXPECT_GT(before, 0.0);
  EXPECT_LE(before, mapBox().volume());
  EXPECT_GT(map->visibleUnknownVolume(q, sensor, behind_wall_W), 0.0);
  EXPECT_EQ(map->visibleUnknownVolume(q, sensor, behind_camera_W), 0.0)
      << "a region outside the frustum";

  map->integrate(wallFrame(*map));
  EXPECT_LT(map->visibleUnknownVolume(q, sensor, mapBox()), before);
  EXPECT_EQ(map->visibleUnknownVolume(q, sensor, behind_wall_W), 0.0)
      << "the wall is occupied and blocks every ray";

  const Aabb mapped_W{onAxis(1.0) - Vec3(0, 0.4, 0.3), onAxis(3.0) + Vec3(0, 0.4, 0.3)};
  const std::vector<MapCell> cells = map->cells(mapped_W);
  ASSERT_FALSE(cells.empty());
  for (const MapCell& cell : cells) {
    ASSERT_NE(cell.state, CellState::kUnknown)
        << "precondition: cell at " << cell.center_W.transpose() << " is known";
  }
  EXPECT_EQ(map->visibleUnknownVolume(q, sensor, mapped_W), 0.0) << "a fully known region";
}

void frontiersBoundTheMappedSpace(const Registry& registry, const std::string& plugin) {
  auto map = createSetUp(registry, plugin);
  EXPECT_TRUE(map->frontierClusters(mapBox()).empty()) << "an empty map has no known free cells";
  map->integrate(wallFrame(*map));
  const double res = map->resolution();

  const auto checkClusters = [&](const Aabb& region_W) {
    const std::vector<FrontierCluster> clusters = map->frontierClusters(region_W);
    ASSERT_FALSE(clusters.empty());
    for (const FrontierCluster& cluster : clusters) {
      ASSERT_FALSE(cluster.cells_W.empty());
      EXPECT_TRUE(hasState(*map, cluster.center_W, CellState::kFree)) << "cluster centre";
      for (const Vec3& c_W : cluster.cells_W) {
        EXPECT_TRUE(region_W.contains(c_W)) << "frontier cell at " << c_W.transpose();
        EXPECT_TRUE(hasState(*map, c_W, CellState::kFree)) << "frontier cell";
        bool touches_unknown = false;
        for (int a = 0; a < 3; ++a) {
          for (const double side : {-res, res}) {
            touches_unknown |= map->state(c_W + side * Vec3::Unit(a)) == CellState::kUnknown;
          }
        }
        EXPECT_TRUE(touches_unknown)
            << "frontier cell at " << c_W.transpose() << " has no unknown 6-neighbour";
      }
    }
  };
  checkClusters(mapBox());
  checkClusters(Aabb{mapBox().min, Vec3(10, 0, 6)});
}

void callsBeforeSetupThrow(const Registry& registry, const std::string& plugin) {
  auto map = create(registry, plugin);
  const auto path = std::filesystem::path(testing::TempDir()) / "never_written_map";
  // resolution() may itself require setup, so the frame uses an arbitrary one.
  EXPECT_THROW(map->integrate(frame(static_cast<float>(kWallDepth_m), kWallDepth_m, 0.5)),
               LifecycleError);
  EXPECT_THROW(map->state(onAxis(1.0)), LifecycleError);
  EXPECT_THROW(map->cells(mapBox()), LifecycleError);
  EXPECT_THROW(map->frontierClusters(mapBox()), LifecycleError);
  EXPECT_THROW(map->visibleUnknownVolume(cameraPose(), sensorModel(), mapBox()), LifecycleError);
  EXPECT_THROW(map->save(path), LifecycleError);
  EXPECT_THROW(map->reset(), LifecycleError);
  EXPECT_FALSE(std::filesystem::exists(path));

  map->setup(mapBox());
  EXPECT_THROW(map->setup(mapBox()), LifecycleError) << "a second setup()";
}

void saveWritesAFile(const Registry& registry, const std::string& plugin) {
  auto map = createSetUp(registry, plugin);
  map->integrate(wallFrame(*map));
  const auto path = std::filesystem::path(testing::TempDir()) / ("volumetric_map_" + plugin);
  std::filesystem::remove(path);
  map->save(path);
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_GT(std::filesystem::file_size(path), 0u);
  std::filesystem::remove(path);
}

using Body = void (*)(const Registry&, const std::string&);

class VolumetricMapCase : public testing::Test {
 public:
  VolumetricMapCase(const Registry& registry, std::string plugin, Body body)
      : registry_(registry), plugin_(std::move(plugin)), body_(body) {}
  void TestBody() override { body_(registry_, plugin_); }

 private:
  const Registry& registry_;  // not owned; outlives the test run
  std::string plugin_;
  Body body_;
};

}  // namespace

void registerVolumetricMapSuite(const Registry& registry, const PluginInfo& info) {
  const std::string suite = "VolumetricMapConformance/" + info.name;
  const std::pair<const char*, Body> cases[] = {
      {"RayFreesUpToItsReturn", &rayFreesUpToItsReturn},
      {"NoReturnClearsUpToMaxRange", &noReturnClearsUpToMaxRange},
      {"NothingOutsideTheBoxBecomesKnown", &nothingOutsideTheBoxBecomesKnown},
      {"CellsTileTheRegion", &cellsTileTheRegion},
      {"QueriesAreIdempotent", &queriesAreIdempotent},
      {"ResetEmptiesTheMap", &resetEmptiesTheMap},
      {"VisibleUnknownVolumeShrinksWithMapping", &visibleUnknownVolumeShrinksWithMapping},
      {"FrontiersBoundTheMappedSpace", &frontiersBoundTheMappedSpace},
      {"CallsBeforeSetupThrow", &callsBeforeSetupThrow},
      {"SaveWritesAFile", &saveWritesAFile},
  };
  for (const auto& [test, body] : cases) {
    testing::RegisterTest(suite.c_str(), test, nullptr, nullptr, __FILE__, __LINE__,
                          [&registry, plugin = info.name, body = body]() -> VolumetricMapCase* {
                            return new VolumetricMapCase(registry, plugin, body);
                          });
  }
}

}  // namespace surfscout::conformance
