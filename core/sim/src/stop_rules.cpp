#include "surfscout/sim/stop_rules.hpp"

#include <iomanip>
#include <sstream>

namespace surfscout {
namespace {

/// "12.3 %" of a fraction in [0, 1].
std::string percent(double fraction) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << 100.0 * fraction << " %";
  return out.str();
}

}  // namespace

StopRules::StopRules(const ParamSet& run)
    : max_time_s_(run.getDouble("max_time_s")),
      stop_fraction_(run.getDouble("stop_explored_fraction")),
      max_failures_(run.getInt("max_consecutive_plan_failures")) {}

std::optional<Termination> StopRules::beforePlan(double time_s, double explored_fraction) const {
  if (explored_fraction >= stop_fraction_) {
    return Termination{"explored_fraction",
                       "mapped " + percent(explored_fraction) + " of the true free space"};
  }
  if (time_s >= max_time_s_) return Termination{"time_limit", "simulated time limit reached"};
  return std::nullopt;
}

std::optional<Termination> StopRules::onPlan(const PlanResult& plan) const {
  if (plan.status == PlanStatus::kDone) return Termination{"planner_done", plan.message};
  return std::nullopt;
}

std::optional<Termination> StopRules::afterMotion(bool moved, const PlanResult& plan) {
  if (moved) {
    failures_ = 0;
    return std::nullopt;
  }
  if (++failures_ >= max_failures_) {
    return Termination{"planner_failed", "no executable motion in " + std::to_string(failures_) +
                                             " plans in a row; last: " + plan.message};
  }
  return std::nullopt;
}

}  // namespace surfscout
