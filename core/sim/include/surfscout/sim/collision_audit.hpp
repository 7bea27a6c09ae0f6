#pragma once
// The referee's collision check: executed motions against the ground-truth mesh,
// independent of the planner's map and of the collision checker plugin, so a
// plugin bug shows up as a counted collision instead of going unnoticed.

#include <memory>

#include "surfscout/sdk/types.hpp"
#include "surfscout/sim/robot.hpp"

namespace surfscout {

/// Checks the robot's collision shape (as written in the URDF, no safety margin)
/// against the triangles of the mesh with FCL (an OBBRSS bounding volume
/// hierarchy of the mesh). Only the surface counts: a shape entirely inside a
/// closed structure without touching a triangle is not a collision, which is
/// enough for motions that start outside and are checked in small steps.
/// Thread safety: queries are const and only read the hierarchy; they may run
/// concurrently.
class CollisionAudit {
 public:
  /// Copies what it needs from both; O(n log n) in the triangles.
  CollisionAudit(const TriangleMesh& mesh_W, const CollisionShape& shape);
  ~CollisionAudit();
  CollisionAudit(const CollisionAudit&) = delete;
  CollisionAudit& operator=(const CollisionAudit&) = delete;

  /// True when the shape at configuration q touches the mesh.
  bool collides(const Pose4& q) const;
  /// True when the shape touches the mesh anywhere on the straight motion a->b:
  /// positions linear, yaw along the shorter way round, sampled so that no
  /// point of the shape moves more than step_m (> 0) between samples; both
  /// endpoints included.
  bool segmentCollides(const Pose4& a, const Pose4& b, double step_m) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace surfscout
