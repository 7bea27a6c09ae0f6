// What the `fcl` checker adds to the CollisionChecker contract (the generic
// part is the conformance suite): the safety margin, the box boundary under
// each unknown policy, the segment step and the shape's offset in the body.
#include <gtest/gtest.h>

#include <numbers>

#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/collision_checker.hpp"
#include "surfscout/testing/grid_map_double.hpp"

namespace surfscout {
namespace {

const Aabb kBox{Vec3(0, 0, 0), Vec3(6, 6, 6)};

RobotModel cylinderRobot() {
  RobotModel robot;
  robot.collision.kind = CollisionShape::Kind::kCylinder;
  robot.collision.radius_m = 0.35;
  robot.collision.length_m = 0.2;
  return robot;
}

class FclCollisionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(host_.loadLibrary(SURFSCOUT_FCL_COLLISION_PLUGIN)) << host_.errors().front().reason;
    map_.setup(kBox);
    map_.fill(kBox, CellState::kFree);
  }

  /// The checker with its defaults, `key` set to `value` when given.
  std::unique_ptr<CollisionChecker> make(const RobotModel& robot, const std::string& key = "",
                                         double value = 0) {
    PluginChoice choice = defaultChoice(host_.registry(), CollisionChecker::kInterfaceName, "fcl");
    auto params = std::make_shared<ParamSet>(*choice.params);
    if (!key.empty()) params->values.at(key) = value;
    choice.params = params;
    auto checker = host_.registry().create<CollisionChecker>(choice);
    checker->setup(robot, map_);
    return checker;
  }

  PluginHost host_;
  conformance::GridMap map_{0.3};
};

TEST_F(FclCollisionTest, SafetyMarginGrowsTheShape) {
  // Cell 3.6 .. 3.9 in x; the rim of the robot at x = 3.2 is at 3.55, 5 cm short.
  map_.setState(Vec3(3.75, 3.15, 3.15), CellState::kOccupied);
  const Pose4 q{Vec3(3.2, 3.15, 3.15), 0};
  EXPECT_FALSE(make(cylinderRobot())->isFree(q, UnknownPolicy::kFree)) << "default 0.1 m";
  EXPECT_FALSE(make(cylinderRobot(), "safety_margin_m", 0.06)->isFree(q, UnknownPolicy::kFree));
  EXPECT_TRUE(make(cylinderRobot(), "safety_margin_m", 0.04)->isFree(q, UnknownPolicy::kFree));
  EXPECT_TRUE(make(cylinderRobot(), "safety_margin_m", 0.0)->isFree(q, UnknownPolicy::kFree));
}

TEST_F(FclCollisionTest, OutsideTheBoxBlocksOnlyWhenUnknownBlocks) {
  const auto checker = make(cylinderRobot());
  // The grown cylinder reaches 0.2 m below the body origin.
  const Pose4 inside{Vec3(3, 3, 0.25), 0};
  const Pose4 poking_out{Vec3(3, 3, 0.15), 0};
  EXPECT_TRUE(checker->isFree(inside, UnknownPolicy::kBlocked));
  EXPECT_FALSE(checker->isFree(poking_out, UnknownPolicy::kBlocked));
  EXPECT_TRUE(checker->isFree(poking_out, UnknownPolicy::kFree));
  const Pose4 side{Vec3(5.6, 3, 3), 0};  // the rim reaches 6.05
  EXPECT_FALSE(checker->isFree(side, UnknownPolicy::kBlocked));
  EXPECT_TRUE(checker->isFree(side, UnknownPolicy::kFree));
}

TEST_F(FclCollisionTest, SegmentStepIsHonoured) {
  map_.fill(Aabb{Vec3(3.1, 0, 0), Vec3(3.2, 6, 6)}, CellState::kOccupied);
  const Pose4 a{Vec3(1.2, 3, 3), 0};
  const Pose4 b{Vec3(5.1, 3, 3), 0};
  EXPECT_FALSE(make(cylinderRobot())->isSegmentFree(a, b, UnknownPolicy::kFree));
  // 5 m steps check only the two ends, both clear of the wall.
  EXPECT_TRUE(
      make(cylinderRobot(), "segment_step_m", 5.0)->isSegmentFree(a, b, UnknownPolicy::kFree));
}

TEST_F(FclCollisionTest, ShapeOffsetInTheBodyIsHonoured) {
  RobotModel robot = cylinderRobot();
  robot.collision.T_B_S.translation() = Vec3(1.0, 0, 0);
  const auto checker = make(robot);
  map_.setState(Vec3(4.35, 3.15, 3.15), CellState::kOccupied);
  const Pose4 facing{Vec3(3.3, 3.15, 3.15), 0};
  const Pose4 away{Vec3(3.3, 3.15, 3.15), std::numbers::pi};
  EXPECT_FALSE(checker->isFree(facing, UnknownPolicy::kFree));
  EXPECT_TRUE(checker->isFree(away, UnknownPolicy::kFree));
}

}  // namespace
}  // namespace surfscout
