#pragma once
// What a configuration sees (Song & Jo 2018, IV.D): the visibility tests the
// inspection path's sampling, tours and shortening share, and the yaw that
// centres a target in the image. A target counts as seen when it lies in the
// sensor frustum and no occupied cell of the map is in the way; unknown cells
// do not block, since the targets are mostly unobserved.
//
// Frames: W, metres, radians unless a name says _deg. Reentrant as long as the
// map is not written meanwhile.

#include <optional>

#include "surfscout/sdk/interfaces/volumetric_map.hpp"
#include "surfscout/sdk/sensor_model.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

/// True when the straight line from_W -> to_W crosses no occupied cell of the
/// map, marched at half the map resolution and stopping one cell short of
/// to_W (the target's own cell, and the one in front of a surface point, may
/// be occupied). Unknown cells do not block: the targets are often unobserved.
bool lineOfSightFree(const VolumetricMap& map, const Vec3& from_W, const Vec3& to_W);

/// True when target_W is inside the sensor frustum (SensorModel::inFrustum)
/// from configuration q and in line of sight from the camera.
bool seesPoint(const Pose4& q, const Vec3& target_W, const SensorModel& sensor,
               const VolumetricMap& map);

/// seesPoint for an oriented surface point: also the angle between normal_W
/// (unit) and the direction from the point to the camera is below
/// min_incidence_deg (θ_min-inc, measured from the camera, not the body).
bool seesSurfacePoint(const Pose4& q, const Vec3& p_W, const Vec3& normal_W,
                      double min_incidence_deg, const SensorModel& sensor,
                      const VolumetricMap& map);

/// The yaw at which a robot whose body sits at p_W sees target_W on the
/// vertical centre line of the image (camera-frame x = 0) and in front of the
/// camera (z > 0), with the camera mounted at sensor.T_B_C. nullopt when no
/// yaw achieves it (the target is right above or below, or inside the mount
/// offset). The target need not be inside the frustum.
std::optional<double> yawCentering(const Vec3& p_W, const Vec3& target_W,
                                   const SensorModel& sensor);

}  // namespace surfscout
