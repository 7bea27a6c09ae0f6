// InspectionExplorer, the headings of the flight between views (not in the
// paper, `plan_headings`): a view's yaw is set by what it must see, but the
// waypoints on the way to it (A* corners and the points a long leg is split
// at) kept the yaw of where the leg began, so the camera looked back at
// what was already mapped. Each such waypoint now faces the most unknown
// space it can see, within what the yaw rate allows over its legs.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "inspection_explorer.hpp"
#include "surfscout/sdk/interfaces/collision_checker.hpp"
#include "surfscout/sdk/interfaces/volumetric_map.hpp"

namespace surfscout {
namespace {

// Headings tried at a waypoint; 8 cover the circle with any sensor of more
// than 45 degrees horizontal field of view.
constexpr int kHeadings = 8;

/// Whether turning by dyaw over a leg of length_m leaves the speed limit in charge.
bool turnFits(double dyaw_rad, double length_m, const RobotModel& robot) {
  return std::abs(wrapAngle(dyaw_rad)) / robot.max_yaw_rate_radps <=
         length_m / robot.max_speed_mps + 1e-9;
}

}  // namespace

std::vector<InspectionExplorer::Waypoint> InspectionExplorer::withHeadings(
    const Pose4& q_curr, std::vector<Waypoint> path) const {
  if (!options_.plan_headings || path.empty()) return path;
  // Split long legs, so that the camera turns towards what opens up on the way.
  std::vector<Waypoint> split;
  Pose4 from = q_curr;
  for (const Waypoint& w : path) {
    const Vec3 delta = w.q.p_W - from.p_W;
    const int pieces =
        std::max(1, static_cast<int>(std::floor(delta.norm() / options_.heading_spacing_m)));
    const double dyaw = wrapAngle(w.q.yaw_rad - from.yaw_rad);
    for (int k = 1; k < pieces; ++k) {
      // On the leg as it was flown (yaw interpolated), which the checker passed.
      const double s = static_cast<double>(k) / pieces;
      split.push_back(Waypoint{Pose4{from.p_W + s * delta, wrapAngle(from.yaw_rad + s * dyaw)},
                               w.mode, /*view=*/false});
    }
    split.push_back(w);
    from = w.q;
  }
  const VolumetricMap& map = *context_.map;
  const CollisionChecker& checker = *context_.checker;
  Pose4 previous = q_curr;
  for (std::size_t i = 0; i < split.size(); ++i) {
    Waypoint& w = split[i];
    if (w.view || i + 1 == split.size()) {  // views and the goal keep their yaw
      previous = w.q;
      continue;
    }
    const Pose4& next = split[i + 1].q;
    const double in_m = (w.q.p_W - previous.p_W).norm();
    const double out_m = (next.p_W - w.q.p_W).norm();
    double best_gain = -1;
    Pose4 best = w.q;
    for (int h = 0; h <= kHeadings; ++h) {
      // h == kHeadings: the yaw the waypoint had, which the path was checked with.
      const Pose4 q{w.q.p_W, h == kHeadings ? w.q.yaw_rad : 2.0 * std::numbers::pi * h / kHeadings};
      if (!turnFits(q.yaw_rad - previous.yaw_rad, in_m, context_.robot) ||
          !turnFits(next.yaw_rad - q.yaw_rad, out_m, context_.robot)) {
        continue;
      }
      const double gain = map.visibleUnknownVolume(q, context_.sensor, context_.box_W);
      if (gain <= best_gain) continue;
      if (h != kHeadings && (!checker.isSegmentFree(previous, q, UnknownPolicy::kBlocked) ||
                             !checker.isSegmentFree(q, next, UnknownPolicy::kBlocked))) {
        continue;
      }
      best_gain = gain;
      best = q;
    }
    w.q = best;
    previous = w.q;
  }
  return split;
}

}  // namespace surfscout
