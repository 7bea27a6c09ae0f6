#pragma once
// Geometry types shared by every interface. Frames are named in variables:
// W = world (z up), B = robot body (x forward, z up), C = camera optical frame
// (z forward, x right, y down). T_W_C maps points from C into W.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace surfscout {

using Vec3 = Eigen::Vector3d;
using Transform = Eigen::Isometry3d;

/// +infinity: an unreachable cost, an unbounded distance.
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// A configuration of the robot: position of B in W and yaw about W's z axis
/// (radians, roll and pitch are always zero).
struct Pose4 {
  Vec3 p_W = Vec3::Zero();
  double yaw_rad = 0.0;

  /// T_W_B for this configuration.
  Transform transform() const;
};

/// Wraps an angle to (-pi, pi].
double wrapAngle(double angle_rad);

/// Degrees (as configs give angles, like the paper's Table I) to radians.
inline double degToRad(double deg) { return deg * std::numbers::pi / 180.0; }

/// Axis-aligned box in W, metres. Empty when any max < min.
struct Aabb {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();

  bool contains(const Vec3& p_W) const;
  Vec3 size() const { return max - min; }
  Vec3 center() const { return 0.5 * (min + max); }
  double volume() const;
  Aabb intersection(const Aabb& other) const;
  bool empty() const;
  /// The box with `margin_m` added on every side.
  Aabb grown(double margin_m) const {
    return Aabb{min - Vec3::Constant(margin_m), max + Vec3::Constant(margin_m)};
  }
};

/// Indexed triangle mesh in W, metres.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;

  double area() const;
  Aabb bounds() const;
};

}  // namespace surfscout
