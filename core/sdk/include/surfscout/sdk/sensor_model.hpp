#pragma once
// Depth frames and the geometric model of the sensor that planners use for
// visibility (frustum, range, mounting).

#include <limits>
#include <vector>

#include "surfscout/sdk/types.hpp"

namespace surfscout {

/// Pinhole intrinsics in pixels.
struct CameraIntrinsics {
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

/// What the planners may know about the sensor: its frustum and where it sits on the body.
struct SensorModel {
  double fov_horizontal_rad = 0;
  double fov_vertical_rad = 0;
  double min_range_m = 0;
  double max_range_m = 0;
  Transform T_B_C = Transform::Identity();  // camera optical frame in the body frame

  /// True when p_C (camera frame) is inside the frustum and the range limits.
  bool inFrustum(const Vec3& p_C) const;
};

/// One depth image. depth_m[v * width + u] is the z coordinate in C of the
/// surface seen through pixel (u, v), or kNoReturn when nothing lies within
/// [min_range_m, max_range_m] along that ray.
struct DepthImage {
  static constexpr float kNoReturn = std::numeric_limits<float>::infinity();

  CameraIntrinsics intrinsics;
  double min_range_m = 0;
  double max_range_m = 0;
  Transform T_W_C = Transform::Identity();
  double stamp_s = 0;  // simulated time
  std::vector<float> depth_m;

  float at(int u, int v) const {
    return depth_m[static_cast<std::size_t>(v) * intrinsics.width + u];
  }
  /// Unit-z direction of pixel (u, v) in C, i.e. the point at depth 1.
  Vec3 rayAtUnitDepth(double u, double v) const;
};

}  // namespace surfscout
