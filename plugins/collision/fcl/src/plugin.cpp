#include "fcl_collision_checker.hpp"
#include "surfscout/sdk/plugin_api.hpp"

SURFSCOUT_PLUGIN(registry) {
  registry.add<surfscout::CollisionChecker>(
      "fcl",
      "FCL: the URDF collision shape, grown by a safety margin, against the map's occupied "
      "(and, when blocked, unknown and outside-the-box) cells as boxes",
      surfscout::FclCollisionChecker::paramSpecs(),
      [](const surfscout::ParamSet& params) -> std::unique_ptr<surfscout::CollisionChecker> {
        return std::make_unique<surfscout::FclCollisionChecker>(params);
      });
}
