#pragma once
// The paper's depth camera model (90 x 60 deg, 0.3-8 m), looking along
// body x, for suites and tests that need a SensorModel without a sensor plugin.

#include <Eigen/Core>

#include "surfscout/sdk/sensor_model.hpp"

namespace surfscout::conformance {

/// The optical frame (z forward, x right, y down) looking along body x, with
/// its origin at p_B_C in the body frame.
inline SensorModel forwardDepthCamera(const Vec3& p_B_C = Vec3::Zero()) {
  SensorModel sensor;
  sensor.fov_horizontal_rad = 90.0 * M_PI / 180.0;
  sensor.fov_vertical_rad = 60.0 * M_PI / 180.0;
  sensor.min_range_m = 0.3;
  sensor.max_range_m = 8.0;
  Eigen::Matrix3d R_B_C;
  R_B_C << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  sensor.T_B_C.linear() = R_B_C;
  sensor.T_B_C.translation() = p_B_C;
  return sensor;
}

}  // namespace surfscout::conformance
