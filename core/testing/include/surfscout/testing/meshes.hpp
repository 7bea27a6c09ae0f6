#pragma once
// Small meshes for tests, built from exact corners so that expected areas,
// volumes and voxel counts can be written down by hand.

#include "surfscout/sdk/types.hpp"

namespace surfscout::conformance {

/// Appends the closed surface of the axis-aligned box [min, max]: 12
/// triangles, facing outward (or inward when `inward`: the inside faces of a
/// hollow box).
void addCube(TriangleMesh& mesh, const Vec3& min, const Vec3& max, bool inward = false);

}  // namespace surfscout::conformance
