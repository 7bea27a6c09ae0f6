#pragma once
// The robot: collision geometry and camera mount read from a URDF (urdfdom),
// kinematic limits from the config. urdfdom only logs a malformed collision
// element and carries on; loadRobot() turns every such case into an error.

#include <filesystem>
#include <stdexcept>
#include <string>

#include "surfscout/params.hpp"
#include "surfscout/types.hpp"

namespace surfscout {

class RobotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CollisionShape {
  enum class Kind { kBox, kCylinder, kSphere };
  Kind kind = Kind::kBox;
  Vec3 box_size_m = Vec3::Zero();           // kBox: full edge lengths
  double radius_m = 0;                      // kCylinder, kSphere
  double length_m = 0;                      // kCylinder, along the shape's z
  Transform T_B_S = Transform::Identity();  // shape frame in the body frame

  /// Radius of a sphere about the body origin enclosing the shape.
  double boundingRadius() const;
};

struct RobotModel {
  std::string name;
  CollisionShape collision;
  Transform T_B_C = Transform::Identity();  // camera optical frame (z forward) in B
  double max_speed_mps = 0.2;
  double max_yaw_rate_radps = 0.5;
};

/// Declarations of the `robot:` config section.
ParamSpecs robotParamSpecs();

/// Reads the URDF named by the section (the bundled Firefly when empty).
/// The base link must have exactly one collision element of a box, cylinder or
/// sphere; a link named `camera_optical_frame` (or `camera_link`, rotated to an
/// optical frame) fixes T_B_C. Throws RobotError naming the file and the rule.
RobotModel loadRobot(const ParamSet& robot_params);
RobotModel loadRobotUrdf(const std::filesystem::path& urdf);

}  // namespace surfscout
