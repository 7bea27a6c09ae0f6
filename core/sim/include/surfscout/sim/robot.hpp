#pragma once
// The robot: collision geometry and camera mount read from a URDF (urdfdom),
// kinematic limits from the config. urdfdom only logs a malformed collision
// element and carries on; loadRobot() turns every such case into an error.

#include <filesystem>
#include <stdexcept>
#include <string>

#include "surfscout/sdk/errors.hpp"
#include "surfscout/sdk/params.hpp"
#include "surfscout/sdk/robot_model.hpp"

namespace surfscout {

class RobotError : public InputError {
 public:
  explicit RobotError(const std::string& message) : InputError("robot error", message) {}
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
