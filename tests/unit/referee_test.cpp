// The referee on its own: the start checks it makes before anything flies,
// the explored share it measures, the audit of flown steps and coverage.
#include "surfscout/sim/referee.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "surfscout/testing/meshes.hpp"

namespace surfscout {
namespace {

using ::testing::HasSubstr;

// A 2 m cube in the middle of a 10 x 10 x 6 m box, the start 3 m from it.
Scene cubeScene(const Vec3& start_W) {
  Scene scene;
  scene.name = "cube";
  conformance::addCube(scene.mesh_W, Vec3(4, 4, 0), Vec3(6, 6, 2));
  scene.box_W = Aabb{Vec3(0, 0, 0), Vec3(10, 10, 6)};
  scene.start.p_W = start_W;
  return scene;
}

RobotModel ballRobot(double radius_m = 0.3) {
  RobotModel robot;
  robot.collision.kind = CollisionShape::Kind::kSphere;
  robot.collision.radius_m = radius_m;
  return robot;
}

SensorModel camera() {
  SensorModel sensor;
  sensor.fov_horizontal_rad = 1.5;
  sensor.fov_vertical_rad = 1.0;
  sensor.min_range_m = 0.1;
  sensor.max_range_m = 5.0;
  return sensor;
}

RefereeOptions coarse() {
  RefereeOptions options;
  options.map_resolution_m = 0.25;
  options.min_passage_m = 0.0;
  options.start_free_radius_m = 0.5;
  options.surface_spacing_m = 0.05;
  return options;
}

std::string startError(const Scene& scene, const RefereeOptions& options,
                       const RobotModel& robot = ballRobot()) {
  std::map<std::string, double> cpu_s;
  MissionLog log;
  try {
    Referee referee(scene, robot, camera(), options, cpu_s, log);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Referee, MeasuresTheExploredShareOfTheTrueFreeSpace) {
  std::map<std::string, double> cpu_s;
  MissionLog log;
  const Scene scene = cubeScene(Vec3(1.5, 1.5, 1.0));
  const Referee referee(scene, ballRobot(), camera(), coarse(), cpu_s, log);
  EXPECT_GT(referee.freeSpace().free_count, 0u);
  EXPECT_DOUBLE_EQ(referee.exploredFraction([](const Vec3&) { return true; }), 1.0);
  EXPECT_DOUBLE_EQ(referee.exploredFraction([](const Vec3&) { return false; }), 0.0);
  const double half = referee.exploredFraction([](const Vec3& p) { return p.x() < 5.0; });
  EXPECT_GT(half, 0.4);
  EXPECT_LT(half, 0.6);
  EXPECT_GT(cpu_s["ground_truth"], 0.0);
  EXPECT_THAT(log.text(), HasSubstr("ground truth surface"));
}

TEST(Referee, TheStartCubeIsCentredOnTheStart) {
  std::map<std::string, double> cpu_s;
  MissionLog log;
  const Referee referee(cubeScene(Vec3(1.5, 1.5, 1.0)), ballRobot(), camera(), coarse(), cpu_s,
                        log);
  EXPECT_TRUE(referee.startFreeCube().min.isApprox(Vec3(1.0, 1.0, 0.5)));
  EXPECT_TRUE(referee.startFreeCube().max.isApprox(Vec3(2.0, 2.0, 1.5)));
}

TEST(Referee, AuditsFlownStepsAgainstTheMesh) {
  std::map<std::string, double> cpu_s;
  MissionLog log;
  const Referee referee(cubeScene(Vec3(1.5, 1.5, 1.0)), ballRobot(), camera(), coarse(), cpu_s,
                        log);
  EXPECT_FALSE(referee.stepCollides(Pose4{Vec3(1.5, 1.5, 1), 0}, Pose4{Vec3(3, 1.5, 1), 0}));
  EXPECT_TRUE(referee.stepCollides(Pose4{Vec3(3, 5, 1), 0}, Pose4{Vec3(3.9, 5, 1), 0}));
}

TEST(Referee, CoverageOfNothingIsZeroAndOfTheSurfaceItselfIsFull) {
  std::map<std::string, double> cpu_s;
  MissionLog log;
  const Referee referee(cubeScene(Vec3(1.5, 1.5, 1.0)), ballRobot(), camera(), coarse(), cpu_s,
                        log);
  EXPECT_EQ(referee.coverage({}).surface_coverage, 0.0);
  std::vector<SurfacePoint> truth;
  for (const Eigen::Vector3f& p : referee.surface().points_W) {
    SurfacePoint point;
    point.p_W = p.cast<double>();
    point.normal_W = Vec3::UnitZ();
    point.confidence = 1.0;
    truth.push_back(point);
  }
  EXPECT_NEAR(referee.coverage(truth).surface_coverage, 1.0, 1e-9);
}

TEST(Referee, RefusesStartsTheRunCannotBeginFrom) {
  // Inside the cube: the free space it reaches touches no side of the box.
  EXPECT_THAT(startError(cubeScene(Vec3(5, 5, 1)), coarse()), HasSubstr("inside the structure"));
  // Next to the cube: within the start's free radius.
  EXPECT_THAT(startError(cubeScene(Vec3(3.7, 5, 1)), coarse()),
              HasSubstr("within run.start_free_radius_m"));
  // No free radius, but the robot itself (0.6 m round, 0.4 m from the face) touches the cube.
  RefereeOptions no_radius = coarse();
  no_radius.start_free_radius_m = 0.0;
  EXPECT_THAT(startError(cubeScene(Vec3(3.6, 5, 1)), no_radius, ballRobot(0.6)),
              HasSubstr("the robot at the start pose intersects the structure"));
}

}  // namespace
}  // namespace surfscout
