// The flight on its own: kinematics at the velocity limits, camera timing,
// checks before and during segments, the audit count, spins, the time limit
// and both kinds of escape, against a scripted FlightEnvironment.
#include "surfscout/sim/flight.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace surfscout {
namespace {

using ::testing::HasSubstr;

/// Free everywhere unless a predicate says otherwise; records what the flight did.
class ScriptedEnvironment : public FlightEnvironment {
 public:
  std::function<bool(const Pose4&)> pose_free = [](const Pose4&) { return true; };
  std::function<bool(const Pose4&, const Pose4&)> segment_free = [](const Pose4&, const Pose4&) {
    return true;
  };
  std::function<bool(const Pose4&, const Pose4&)> collides = [](const Pose4&, const Pose4&) {
    return false;
  };
  std::vector<std::pair<Pose4, double>> frames;
  std::vector<std::string> lines;

  bool poseFree(const Pose4& q) override { return pose_free(q); }
  bool segmentFree(const Pose4& a, const Pose4& b) override { return segment_free(a, b); }
  void capture(const Pose4& q, double t_s) override { frames.emplace_back(q, t_s); }
  bool stepCollides(const Pose4& from, const Pose4& to) override { return collides(from, to); }
  void log(const std::string& text) override { lines.push_back(text); }
  void warn(const std::string& text) override { lines.push_back("warning: " + text); }
};

RobotModel slowRobot() {
  RobotModel robot;
  robot.max_speed_mps = 0.2;
  robot.max_yaw_rate_radps = 0.5;
  return robot;
}

Pose4 at(double x, double y, double z, double yaw_rad = 0) { return Pose4{Vec3(x, y, z), yaw_rad}; }

std::size_t rows(const Flight& flight) {
  std::istringstream text(flight.trajectoryCsv());
  std::size_t n = 0;
  for (std::string line; std::getline(text, line);) ++n;
  return n;
}

TEST(Flight, FliesASegmentAtTheSpeedLimitAndFiresTheCameraAtItsRate) {
  ScriptedEnvironment env;
  Flight flight(slowRobot(), /*frame_period_s=*/1.0, at(0, 0, 1), env);
  EXPECT_EQ(rows(flight), 1u);  // the start
  ASSERT_TRUE(flight.execute({at(1, 0, 1)}, kInf));
  EXPECT_NEAR(flight.timeS(), 5.0, 1e-9);  // 1 m at 0.2 m/s
  EXPECT_NEAR(flight.pathLengthM(), 1.0, 1e-9);
  EXPECT_NEAR(flight.pose().p_W.x(), 1.0, 1e-12);
  // One frame per second, the last at the stop: t = 1 .. 5, then the stop frame.
  ASSERT_EQ(env.frames.size(), 6u);
  EXPECT_NEAR(env.frames.front().second, 1.0, 1e-9);
  EXPECT_NEAR(env.frames.back().second, 5.0, 1e-9);
  EXPECT_EQ(flight.counts().frames, 6u);
  EXPECT_EQ(rows(flight), 7u);
  EXPECT_EQ(flight.counts().collisions, 0u);
}

TEST(Flight, YawLimitsASegmentThatTurnsMoreThanItMoves) {
  ScriptedEnvironment env;
  Flight flight(slowRobot(), 1.0, at(0, 0, 1), env);
  ASSERT_TRUE(flight.execute({at(0.1, 0, 1, 1.0)}, kInf));
  EXPECT_NEAR(flight.timeS(), 2.0, 1e-9);  // 1 rad at 0.5 rad/s beats 0.1 m at 0.2 m/s
  // 0.5 s of the 2 s would have flown the 0.1 m; the yaw rate set the rest.
  EXPECT_NEAR(flight.yawLimitedS(), 1.5, 1e-9);
  ASSERT_TRUE(flight.execute({at(1.1, 0, 1, 1.0)}, kInf));
  EXPECT_NEAR(flight.yawLimitedS(), 1.5, 1e-9) << "a segment the speed limit paces adds none";
}

TEST(Flight, ASegmentNotFreeIsRejectedWithoutMotion) {
  ScriptedEnvironment env;
  env.segment_free = [](const Pose4&, const Pose4&) { return false; };
  Flight flight(slowRobot(), 1.0, at(0, 0, 1), env);
  EXPECT_FALSE(flight.execute({at(1, 0, 1)}, kInf));
  EXPECT_EQ(flight.counts().rejected_segments, 1u);
  EXPECT_EQ(flight.timeS(), 0.0);
  EXPECT_TRUE(env.frames.empty());
}

TEST(Flight, ASegmentBlockedMidwayStopsAfterTheFrameThatSawIt) {
  ScriptedEnvironment env;
  // Free to start; from x >= 0.4 m on, the rest of the segment is blocked.
  env.segment_free = [](const Pose4& a, const Pose4&) { return a.p_W.x() < 0.4 - 1e-9; };
  Flight flight(slowRobot(), 1.0, at(0, 0, 1), env);
  EXPECT_TRUE(flight.execute({at(1, 0, 1), at(2, 0, 1)}, kInf));
  EXPECT_EQ(flight.counts().aborted_segments, 1u);
  EXPECT_NEAR(flight.pose().p_W.x(), 0.4, 1e-9);  // two frames in, at 0.2 m/s
  EXPECT_NEAR(flight.timeS(), 2.0, 1e-9);
}

TEST(Flight, ExecuteStopsAtTheTimeLimit) {
  ScriptedEnvironment env;
  Flight flight(slowRobot(), 1.0, at(0, 0, 1), env);
  EXPECT_TRUE(flight.execute({at(1, 0, 1), at(2, 0, 1)}, /*max_time_s=*/3.0));
  EXPECT_NEAR(flight.timeS(), 3.0, 1e-9);
  EXPECT_NEAR(flight.pose().p_W.x(), 0.6, 1e-9);
}

TEST(Flight, EveryFlownStepIsAudited) {
  ScriptedEnvironment env;
  env.collides = [](const Pose4& from, const Pose4&) { return from.p_W.x() > 0.5; };
  Flight flight(slowRobot(), 1.0, at(0, 0, 1), env);
  flight.execute({at(1, 0, 1)}, kInf);
  EXPECT_EQ(flight.counts().collisions, 2u);  // the steps from x = 0.6 and 0.8
}

TEST(Flight, SpinTurnsAFullCircleInFourCheckedQuarters) {
  ScriptedEnvironment env;
  int checks = 0;
  env.segment_free = [&](const Pose4&, const Pose4&) {
    ++checks;
    return true;
  };
  Flight flight(slowRobot(), 1.0, at(0, 0, 1, 0.3), env);
  flight.spin();
  EXPECT_NEAR(flight.timeS(), 2 * std::numbers::pi / 0.5, 1e-9);
  EXPECT_NEAR(std::abs(wrapAngle(flight.pose().yaw_rad - 0.3)), 0.0, 1e-9);
  EXPECT_EQ(flight.pathLengthM(), 0.0);
  EXPECT_GE(checks, 4);
}

TEST(Flight, EscapeStepsOutToTheNearestFreePose) {
  ScriptedEnvironment env;
  // The map calls everything within 0.5 m of the start blocked.
  env.pose_free = [](const Pose4& q) { return (q.p_W - Vec3(0, 0, 1)).norm() > 0.5; };
  Flight flight(slowRobot(), 1.0, at(0, 0, 1), env);
  flight.escape();
  EXPECT_EQ(flight.counts().escapes, 1u);
  EXPECT_NEAR((flight.pose().p_W - Vec3(0, 0, 1)).norm(), 0.6, 1e-9);  // the first step that works
  ASSERT_FALSE(env.lines.empty());
  EXPECT_THAT(env.lines.back(), HasSubstr("stepping 0.6 m out"));
}

TEST(Flight, BoxedInEscapeRetracesTheRecordedTrajectory) {
  ScriptedEnvironment env;
  Flight flight(slowRobot(), 1.0, at(0, 0, 1), env);
  ASSERT_TRUE(flight.execute({at(1, 0, 1)}, kInf));
  // Now only the first half of the flown path counts as free, and no step out works.
  env.pose_free = [](const Pose4& q) { return q.p_W.x() < 0.5; };
  env.segment_free = [](const Pose4&, const Pose4&) { return false; };
  flight.escape();
  EXPECT_EQ(flight.counts().escapes, 1u);
  EXPECT_LT(flight.pose().p_W.x(), 0.5);
  EXPECT_THAT(env.lines.back(), HasSubstr("retraced"));
}

TEST(Flight, AnEscapeWithNowhereToGoWarnsAndStays) {
  ScriptedEnvironment env;
  env.pose_free = [](const Pose4&) { return false; };
  Flight flight(slowRobot(), 1.0, at(0, 0, 1), env);
  flight.escape();
  EXPECT_EQ(flight.counts().escapes, 0u);
  EXPECT_THAT(env.lines.back(), HasSubstr("warning: escape failed"));
}

}  // namespace
}  // namespace surfscout
