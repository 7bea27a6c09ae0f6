#include "surfscout/sim/mode_attribution.hpp"

namespace surfscout {
namespace {

/// Shorter translations count as none (a yaw turn in place).
constexpr double kMinTranslationM = 1e-6;

}  // namespace

void ModeAttribution::book(const std::string& mode, const LegSnapshot& before,
                           const LegSnapshot& after, const Vec3& first_target_W) {
  const double time_s = after.t_s - before.t_s;
  if (time_s <= 0) return;
  const double path_m = after.path_m - before.path_m;
  const bool translated = path_m > kMinTranslationM;
  std::string label = mode.empty() ? kUnlabelled : mode;
  if (!translated && mode != kLookAround && mode != kEscape) label = kYawTurn;
  ModeTotals& totals = totals_[label];
  ++totals.legs;
  totals.path_m += path_m;
  totals.time_s += time_s;
  totals.yaw_limited_s += after.yaw_limited_s - before.yaw_limited_s;
  totals.new_surface_m2 += after.surface_m2 - before.surface_m2;
  if (!translated) return;
  const Vec3 first = first_target_W - before.q.p_W;
  if (first.norm() > kMinTranslationM) {
    const Vec3 heading = first.normalized();
    if (last_heading_W_ && heading.dot(*last_heading_W_) < 0) ++totals.reversals;
  }
  // A leg of several waypoints ends heading its net displacement.
  const Vec3 moved = after.q.p_W - before.q.p_W;
  if (moved.norm() > kMinTranslationM) last_heading_W_ = moved.normalized();
}

}  // namespace surfscout
