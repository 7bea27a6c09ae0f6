#pragma once
// Small hand-made worlds with known answers for the tests of SBE's toolkit: a
// dense GridMap double, a ball-shaped robot checked against it, the Firefly's
// camera, and the tour solver plugins loaded as the run loop loads them.

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "clustering.hpp"
#include "dual_sampling.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/collision_checker.hpp"
#include "surfscout/sdk/interfaces/tour_solver.hpp"
#include "surfscout/sdk/sensor_model.hpp"
#include "surfscout/testing/grid_map_double.hpp"

namespace surfscout::toolkit_testing {

using conformance::GridMap;

inline constexpr double kBudgetS = 5.0;

/// A ball of radius_m probed at its centre and 26 points on its surface:
/// free when none is occupied (nor unknown when unknown blocks).
class BallChecker final : public CollisionChecker {
 public:
  explicit BallChecker(const VolumetricMap& map, double radius_m = 0.3)
      : map_(map), radius_m_(radius_m) {}

  void setup(const RobotModel&, const VolumetricMap&) override {}
  bool isFree(const Pose4& q, UnknownPolicy unknown) const override;
  bool isSegmentFree(const Pose4& a, const Pose4& b, UnknownPolicy unknown) const override;

  mutable int free_calls = 0;
  mutable int segment_calls = 0;

 private:
  const VolumetricMap& map_;
  double radius_m_;
};

/// The Firefly's camera: 90 x 60 deg, 0.3-8 m, 0.15 m ahead and 0.05 m below
/// the body origin, looking along body x.
SensorModel fireflyCamera();

Vec3 inCamera(const Pose4& q, const SensorModel& sensor, const Vec3& p_W);

double length(const std::vector<Pose4>& path);

/// Tour solver plugin `name` with its defaults, from the build's plugin folder.
std::unique_ptr<TourSolver> loadSolver(PluginHost& host, const std::string& name);

/// A known-free box, 12 x 6 x 3 m at 0.3 m.
class Room : public testing::Test {
 protected:
  Room();

  std::unique_ptr<TourSolver> solver(const std::string& name) { return loadSolver(host_, name); }

  /// Occupied slab x in [5.7, 6.3] across the room, with a door 1.2 m wide
  /// from y = door_y_m, z in [0.6, 2.4] unless closed.
  void buildWall(bool with_door, double door_y_m = 2.4);

  Aabb box_{Vec3(0, 0, 0), Vec3(12, 6, 3)};
  GridMap map_;
  BallChecker checker_;
  SensorModel sensor_ = fireflyCamera();
  PluginHost host_;
};

/// A free 20 x 20 x 10 m box with an occupied wall at x in [12, 12.6]; the
/// cluster sits on its face, normal -x.
class WallFace : public testing::Test {
 protected:
  WallFace();

  std::vector<Pose4> sample(const Aabb& r_search, std::uint64_t seed = 1,
                            const DualSamplingOptions& options = {});
  void expectValid(const std::vector<Pose4>& samples, const Aabb& r_search);

  Aabb box_{Vec3(0, 0, 0), Vec3(20, 20, 10)};
  GridMap map_;
  BallChecker checker_;
  SensorModel sensor_ = fireflyCamera();
  SurfaceCluster cluster_;
  Pose4 q_curr_{Vec3(5, 6, 5), 0.0};
  Pose4 q_goal_{Vec3(5, 14, 5), 0.0};
};

}  // namespace surfscout::toolkit_testing
