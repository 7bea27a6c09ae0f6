#include "surfscout/sdk/types.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace surfscout {

Transform Pose4::transform() const {
  Transform T_W_B = Transform::Identity();
  T_W_B.translation() = p_W;
  T_W_B.linear() = Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()).toRotationMatrix();
  return T_W_B;
}

double wrapAngle(double angle_rad) {
  double wrapped = std::remainder(angle_rad, 2.0 * std::numbers::pi);
  if (wrapped <= -std::numbers::pi) wrapped += 2.0 * std::numbers::pi;
  return wrapped;
}

bool Aabb::contains(const Vec3& p_W) const {
  return (p_W.array() >= min.array()).all() && (p_W.array() <= max.array()).all();
}

bool Aabb::empty() const { return (max.array() < min.array()).any(); }

double Aabb::volume() const { return empty() ? 0.0 : size().prod(); }

Aabb Aabb::intersection(const Aabb& other) const {
  return Aabb{min.cwiseMax(other.min), max.cwiseMin(other.max)};
}

double TriangleMesh::area() const {
  double total = 0;
  for (const auto& t : triangles) {
    const Eigen::Vector3d a = vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = vertices[t[2]].cast<double>();
    total += 0.5 * (b - a).cross(c - a).norm();
  }
  return total;
}

Aabb TriangleMesh::bounds() const {
  if (vertices.empty()) return Aabb{Vec3::Constant(1), Vec3::Constant(-1)};
  Eigen::Vector3f lo = vertices.front(), hi = vertices.front();
  for (const auto& v : vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return Aabb{lo.cast<double>(), hi.cast<double>()};
}

}  // namespace surfscout
