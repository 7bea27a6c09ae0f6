#include "visibility.hpp"

#include <cmath>

#include "sbe_internal.hpp"

namespace surfscout {

bool lineOfSightFree(const VolumetricMap& map, const Vec3& from_W, const Vec3& to_W) {
  const Vec3 delta = to_W - from_W;
  const double length = delta.norm();
  const double resolution = map.resolution();
  const double stop = length - resolution;
  if (stop <= 0) return true;
  const int steps = static_cast<int>(std::ceil(stop / (0.5 * resolution)));
  for (int i = 0; i <= steps; ++i) {
    const double t = stop * i / steps;
    if (map.state(from_W + delta * (t / length)) == CellState::kOccupied) return false;
  }
  return true;
}

bool seesPoint(const Pose4& q, const Vec3& target_W, const SensorModel& sensor,
               const VolumetricMap& map) {
  const Transform T_W_C = q.transform() * sensor.T_B_C;
  return sensor.inFrustum(T_W_C.inverse() * target_W) &&
         lineOfSightFree(map, T_W_C.translation(), target_W);
}

bool seesSurfacePoint(const Pose4& q, const Vec3& p_W, const Vec3& normal_W,
                      double min_incidence_deg, const SensorModel& sensor,
                      const VolumetricMap& map) {
  const Transform T_W_C = q.transform() * sensor.T_B_C;
  const Vec3 camera_W = T_W_C.translation();
  return sensor.inFrustum(T_W_C.inverse() * p_W) &&
         (camera_W - p_W).normalized().dot(normal_W.normalized()) >
             std::cos(degToRad(min_incidence_deg)) &&
         lineOfSightFree(map, camera_W, p_W);
}

std::optional<double> yawCentering(const Vec3& p_W, const Vec3& target_W,
                                   const SensorModel& sensor) {
  // With d = target - p and R = Rz(yaw), the camera-frame x of the target is
  // u_B . (R^T d - t_B) = (R u_B) . d - u_B . t_B, where u_B is the camera's x
  // axis in the body. Only the horizontal part of R u_B turns with the yaw:
  // |u_h| |d_h| cos(yaw + angle(u_h) - angle(d_h)) = u_B . t_B - u_z d_z.
  const Eigen::Matrix3d R_B_C = sensor.T_B_C.linear();
  const Vec3 u_B = R_B_C.col(0);
  const Vec3 w_B = R_B_C.col(2);
  const Vec3 t_B = sensor.T_B_C.translation();
  const Vec3 d = target_W - p_W;
  const double scale = std::hypot(u_B.x(), u_B.y()) * std::hypot(d.x(), d.y());
  if (scale < 1e-12) return std::nullopt;
  const double c = (u_B.dot(t_B) - u_B.z() * d.z()) / scale;
  if (std::abs(c) > 1) return std::nullopt;
  const double base = std::atan2(d.y(), d.x()) - std::atan2(u_B.y(), u_B.x());
  std::optional<double> best;
  double best_depth = 0;
  for (double sign : {1.0, -1.0}) {
    const double yaw = wrapAngle(base + sign * std::acos(c));
    const Vec3 d_B = Eigen::AngleAxisd(-yaw, Vec3::UnitZ()) * d;
    const double depth = w_B.dot(d_B - t_B);
    if (depth > best_depth) {
      best_depth = depth;
      best = yaw;
    }
  }
  return best;
}

}  // namespace surfscout
