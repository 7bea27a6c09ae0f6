#pragma once
// Where a run's minutes went: the metres, simulated seconds and new
// reconstructed surface of every leg, booked to what the robot was doing
// (the planner's PlanResult::mode, or the run loop's own "look_around" and
// "escape"). metrics.json writes the totals as "modes"; docs/evaluation.md
// defines the figures.
//
// Thread safety: none; one per run.

#include <cstddef>
#include <map>
#include <optional>
#include <string>

#include "surfscout/sdk/types.hpp"

namespace surfscout {

/// The run's running figures at one moment, from the flight and the surface model.
struct LegSnapshot {
  double t_s = 0;
  double path_m = 0;
  double yaw_limited_s = 0;  // time the yaw rate, not the speed, set the pace
  double surface_m2 = 0;     // SurfaceModel::surfaceAreaM2()
  Pose4 q;
};

struct ModeTotals {
  std::size_t legs = 0;
  double path_m = 0;
  double time_s = 0;
  double yaw_limited_s = 0;
  double new_surface_m2 = 0;
  /// Legs that set off more than 90 degrees away from the way the previous
  /// leg ended: the robot turned back (replanning churn, or a tour's order).
  std::size_t reversals = 0;
};

class ModeAttribution {
 public:
  /// A leg without translation that is not the loop's own is a "yaw_turn",
  /// whatever the planner called it; an empty mode is "unlabelled".
  static constexpr const char* kYawTurn = "yaw_turn";
  static constexpr const char* kUnlabelled = "unlabelled";
  /// The run loop's own motions (a planner may label a turn in place
  /// kLookAround too: it is one).
  static constexpr const char* kLookAround = "look_around";
  static constexpr const char* kEscape = "escape";

  /// Books the leg from `before` to `after`, whose first segment headed
  /// towards first_target_W, to `mode`. A leg that took no time is ignored.
  void book(const std::string& mode, const LegSnapshot& before, const LegSnapshot& after,
            const Vec3& first_target_W);

  const std::map<std::string, ModeTotals>& totals() const { return totals_; }

 private:
  std::map<std::string, ModeTotals> totals_;
  std::optional<Vec3> last_heading_W_;  // unit direction the last moving leg ended in
};

}  // namespace surfscout
