#include "surfscout/sdk/sensor_model.hpp"

#include <cmath>

namespace surfscout {

bool SensorModel::inFrustum(const Vec3& p_C) const {
  if (p_C.z() < min_range_m || p_C.z() > max_range_m) return false;
  return std::abs(p_C.x()) <= p_C.z() * std::tan(0.5 * fov_horizontal_rad) &&
         std::abs(p_C.y()) <= p_C.z() * std::tan(0.5 * fov_vertical_rad);
}

Vec3 DepthImage::rayAtUnitDepth(double u, double v) const {
  return Vec3((u - intrinsics.cx) / intrinsics.fx, (v - intrinsics.cy) / intrinsics.fy, 1.0);
}

}  // namespace surfscout
