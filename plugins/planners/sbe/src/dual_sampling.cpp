#include "dual_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "sbe_internal.hpp"
#include "visibility.hpp"

namespace surfscout {
namespace {

/// Two unit vectors completing `n` (unit) to an orthonormal basis.
std::pair<Vec3, Vec3> basisAround(const Vec3& n) {
  const Vec3 helper = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = n.cross(helper).normalized();
  return {e1, n.cross(e1)};
}

}  // namespace

using sbe_internal::require;

std::optional<Pose4> coverView(const Vec3& p_W, const SurfaceCluster& cluster,
                               const DualSamplingOptions& options, const VolumetricMap& map,
                               const CollisionChecker& checker, const SensorModel& sensor,
                               const Pose4& q_curr, const Pose4& q_goal, const Aabb& r_search_W) {
  if (!r_search_W.contains(p_W) || (p_W - cluster.p_W).norm() < options.min_view_distance_m)
    return std::nullopt;
  const double direct_m = (q_goal.p_W - q_curr.p_W).norm();
  const double detour_budget_m =
      std::max(options.max_detour_ratio * direct_m, direct_m + options.min_detour_allowance_m);
  if ((p_W - q_curr.p_W).norm() + (q_goal.p_W - p_W).norm() > detour_budget_m) {
    return std::nullopt;
  }
  const std::optional<double> yaw = yawCentering(p_W, cluster.p_W, sensor);
  if (!yaw) return std::nullopt;
  const Pose4 q{p_W, *yaw};
  if (!checker.isFree(q, UnknownPolicy::kBlocked) ||
      !seesSurfacePoint(q, cluster.p_W, cluster.normal_W, options.min_incidence_deg, sensor, map)) {
    return std::nullopt;
  }
  return q;
}

std::vector<Pose4> sampleCoverRegion(const SurfaceCluster& cluster,
                                     const DualSamplingOptions& options, const VolumetricMap& map,
                                     const CollisionChecker& checker, const SensorModel& sensor,
                                     const Pose4& q_curr, const Pose4& q_goal,
                                     const Aabb& r_search_W, Rng& rng) {
  require(options.min_incidence_deg > 0 && options.min_incidence_deg <= 90,
          "DualSamplingOptions::min_incidence_deg", options.min_incidence_deg,
          "must lie in (0, 90]");
  require(options.samples_per_cluster >= 1, "DualSamplingOptions::samples_per_cluster",
          options.samples_per_cluster, "must be at least 1");
  require(options.max_attempts >= 0, "DualSamplingOptions::max_attempts", options.max_attempts,
          "must be non-negative");
  require(options.max_detour_ratio >= 1, "DualSamplingOptions::max_detour_ratio",
          options.max_detour_ratio, "must be at least 1");
  require(options.min_detour_allowance_m >= 0, "DualSamplingOptions::min_detour_allowance_m",
          options.min_detour_allowance_m, "must not be negative");
  const double cos_incidence = std::cos(degToRad(options.min_incidence_deg));
  const Vec3 n = cluster.normal_W.normalized();
  const auto [e1, e2] = basisAround(n);
  require(options.min_view_distance_m >= 0, "DualSamplingOptions::min_view_distance_m",
          options.min_view_distance_m, "must not be negative");
  const double r0_3 = std::pow(std::max(sensor.min_range_m, options.min_view_distance_m), 3);
  const double r1_3 = std::pow(sensor.max_range_m, 3);

  std::vector<Pose4> samples;
  for (int attempt = 0; attempt < options.max_attempts &&
                        static_cast<int>(samples.size()) < options.samples_per_cluster;
       ++attempt) {
    // Uniform in volume over the cone shell: cos(angle) uniform on the cap,
    // radius with density r^2.
    const double cos_a = rng.uniform(cos_incidence, 1.0);
    const double sin_a = std::sqrt(std::max(0.0, 1 - cos_a * cos_a));
    const double phi = rng.uniform(0.0, 2 * std::numbers::pi);
    const double r = std::cbrt(rng.uniform(r0_3, r1_3));
    const Vec3 dir = cos_a * n + sin_a * (std::cos(phi) * e1 + std::sin(phi) * e2);
    if (auto q = coverView(cluster.p_W + r * dir, cluster, options, map, checker, sensor, q_curr,
                           q_goal, r_search_W)) {
      samples.push_back(*q);
    }
  }
  return samples;
}

}  // namespace surfscout
