#pragma once
// Dual sampling of a cluster's cover region (Song & Jo 2018, IV.D step 2):
// instead of drawing configurations near the path and asking what they see,
// draw them where the cluster is seen from, so that every sample is a view of
// it. coverView holds the checks a view must pass, so that a solver refining
// the surface tour (CoverConstraints) moves views within the same region.
//
// Frames: W, metres, degrees where a name says _deg. Randomness: only from the
// Rng passed in. Reentrant as long as the map and checker are not written
// meanwhile.

#include <optional>
#include <vector>

#include "clustering.hpp"
#include "surfscout/sdk/interfaces/collision_checker.hpp"
#include "surfscout/sdk/interfaces/volumetric_map.hpp"
#include "surfscout/sdk/random.hpp"
#include "surfscout/sdk/sensor_model.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

struct DualSamplingOptions {
  /// θ_min-inc: the angle between the cluster normal and the direction from
  /// the point to the camera must be below this.
  double min_incidence_deg = 60.0;
  int samples_per_cluster = 10;   // accepted samples wanted per cluster
  int max_attempts = 300;         // draws per cluster, accepted or not
  double max_detour_ratio = 1.5;  // |q_curr q| + |q q_goal| <= ratio * |q_curr q_goal|
  /// ... or <= |q_curr q_goal| + this, whichever is larger (0: the paper's
  /// bound alone, which leaves nothing when q_goal is near q_curr).
  double min_detour_allowance_m = 0.0;
  /// Views nearer the cluster point than this are not drawn (0: from the
  /// sensor's min range, the paper's cover region). A view from afar sees
  /// more of the surface around the cluster in the same frame.
  double min_view_distance_m = 0.0;
};

/// The view of `cluster` with the body at p_W, when p_W is in its cover
/// region: the yaw is yawCentering's, and the configuration must lie in
/// r_search_W, at least min_view_distance_m from the cluster point, meet the
/// detour bound, see the point inside the frustum at an
/// incidence below min_incidence_deg (both measured from the camera, not the
/// body), be free (UnknownPolicy::kBlocked) and have a free line of sight.
/// nullopt when any check fails. The checks of sampleCoverRegion and of tour
/// refinement (planSurfaceTour with CoverConstraints). Options are not
/// validated here.
std::optional<Pose4> coverView(const Vec3& p_W, const SurfaceCluster& cluster,
                               const DualSamplingOptions& options, const VolumetricMap& map,
                               const CollisionChecker& checker, const SensorModel& sensor,
                               const Pose4& q_curr, const Pose4& q_goal, const Aabb& r_search_W);

/// Uniform samples of the cover region of `cluster` (IV.D step 2): body
/// positions drawn uniformly in volume in the cone of half-angle
/// min_incidence_deg about the cluster normal, between the sensor's min range
/// (or min_view_distance_m, if larger) and its max range from the cluster point, each kept when
/// coverView accepts it. Stops at samples_per_cluster accepted or max_attempts draws. Empty when
/// nothing is feasible: the caller drops the cluster. Throws
/// std::invalid_argument for options out of range.
std::vector<Pose4> sampleCoverRegion(const SurfaceCluster& cluster,
                                     const DualSamplingOptions& options, const VolumetricMap& map,
                                     const CollisionChecker& checker, const SensorModel& sensor,
                                     const Pose4& q_curr, const Pose4& q_goal,
                                     const Aabb& r_search_W, Rng& rng);

}  // namespace surfscout
