#pragma once
// The simulated flight: 4D straight segments flown at the velocity limits,
// the camera fired at its rate and at every stop, the trajectory recorded,
// and the escape from a pose the map calls blocked. What the flight touches
// (the map's collision checks, the camera, the referee's audit) is behind
// FlightEnvironment, so that flight and escape can be tested on their own.
//
// Thread safety: none; one flight per run.

#include <cstddef>
#include <string>
#include <vector>

#include "surfscout/sdk/robot_model.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

/// What a flight needs from the run. Not owned by the flight.
class FlightEnvironment {
 public:
  virtual ~FlightEnvironment() = default;
  /// Whether the robot at q is free in the map, unknown space blocked.
  virtual bool poseFree(const Pose4& q) = 0;
  /// Whether the straight motion a -> b is free in the map, unknown space blocked.
  virtual bool segmentFree(const Pose4& a, const Pose4& b) = 0;
  /// The camera fires at q at simulated time t_s (render, integrate).
  virtual void capture(const Pose4& q, double t_s) = 0;
  /// Whether the flown step from -> to touched the structure (the audit).
  virtual bool stepCollides(const Pose4& from, const Pose4& to) = 0;
  virtual void log(const std::string& text) = 0;
  virtual void warn(const std::string& text) = 0;
};

/// Counters of one flight, for metrics.json.
struct FlightCounts {
  std::size_t collisions = 0;         // flown steps the audit found touching the structure
  std::size_t rejected_segments = 0;  // segments not started: not free in the map
  std::size_t aborted_segments = 0;   // segments stopped midway: no longer free
  std::size_t escapes = 0;
  std::size_t frames = 0;
};

class Flight {
 public:
  /// Starts at `start` at time 0 and records it. `environment` must outlive
  /// the flight.
  Flight(const RobotModel& robot, double frame_period_s, const Pose4& start,
         FlightEnvironment& environment);

  /// Fires the camera where the robot is (the first frame, before any motion).
  void capture();
  /// Flies `waypoints` in order while each segment is free, until the first
  /// one not reached or `max_time_s`. Returns whether the robot moved at all.
  bool execute(const std::vector<Pose4>& waypoints, double max_time_s);
  /// Turns a full circle in place, a quarter at a time, each quarter checked.
  void spin();
  /// A newly seen obstacle can end up inside the safety margin around the
  /// robot, so the map calls its pose blocked although the audit finds no
  /// contact; no plan can start from there. Steps straight out to the nearest
  /// free pose (26 directions, up to 1.2 m), checking the segment from just
  /// past the start, the only part that may touch the margin; when boxed in,
  /// flies back along the recorded trajectory (flown without contact) until
  /// the map calls the pose free again.
  void escape();

  const Pose4& pose() const { return q_; }
  double timeS() const { return time_s_; }
  double pathLengthM() const { return path_length_m_; }
  /// Seconds flown slower than the speed limit because the yaw rate set the
  /// pace (a segment's duration beyond its distance / max speed).
  double yawLimitedS() const { return yaw_limited_s_; }
  const FlightCounts& counts() const { return counts_; }
  /// "t_s,x_m,y_m,z_m,yaw_rad" rows, one per recorded pose (no header).
  const std::string& trajectoryCsv() const { return trajectory_; }

 private:
  /// Recorded poses an escape may fly back through (one per camera frame).
  static constexpr std::size_t kMaxRetraceSteps = 60;

  bool moveTo(const Pose4& target, double max_time_s);
  void fly(const Pose4& target, double max_time_s, bool recheck);
  double durationTo(const Pose4& target) const;
  void record();

  RobotModel robot_;
  double frame_period_s_;
  FlightEnvironment& environment_;
  Pose4 q_;
  double time_s_ = 0;
  double since_frame_s_ = 0;
  double path_length_m_ = 0;
  double yaw_limited_s_ = 0;
  FlightCounts counts_;
  std::string trajectory_;
  std::vector<Pose4> recorded_;  // the trajectory's poses, for escapes
};

}  // namespace surfscout
