#pragma once
// Procedural scenes shipped with the core (selected by "builtin:NAME").

#include <optional>
#include <string>

#include "surfscout/sdk/types.hpp"

namespace surfscout {

struct BuiltinScene {
  TriangleMesh mesh;  // Z-up, metres, outward-facing, standing on z = 0 without ground faces
  Aabb box_W;
  Pose4 start;
};

/// The scene called `name`, or nothing when no builtin has that name.
/// Deterministic: the same call always gives the same mesh.
std::optional<BuiltinScene> makeBuiltinScene(const std::string& name);

}  // namespace surfscout
