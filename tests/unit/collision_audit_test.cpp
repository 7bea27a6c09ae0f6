#include "surfscout/sim/collision_audit.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>

namespace surfscout {
namespace {

/// The closed surface of the cube [lo, hi]^3, 12 triangles.
TriangleMesh cube(float lo, float hi) {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back(i & 1 ? hi : lo, i & 2 ? hi : lo, i & 4 ? hi : lo);
  }
  mesh.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return mesh;
}

CollisionShape firefly() {
  CollisionShape shape;
  shape.kind = CollisionShape::Kind::kCylinder;
  shape.radius_m = 0.35;
  shape.length_m = 0.2;
  return shape;
}

/// A 3 m bar along body x, to see yaw.
CollisionShape bar() {
  CollisionShape shape;
  shape.kind = CollisionShape::Kind::kBox;
  shape.box_size_m = Vec3(3.0, 0.2, 0.2);
  return shape;
}

Pose4 at(double x, double y, double z, double yaw = 0) { return Pose4{Vec3(x, y, z), yaw}; }

TEST(CollisionAuditTest, PosesTouchingTheCubeCollide) {
  const CollisionAudit audit(cube(0, 1), firefly());
  EXPECT_TRUE(audit.collides(at(1.2, 0.5, 0.5))) << "rim reaches 0.15 m into the cube";
  EXPECT_TRUE(audit.collides(at(0.5, 0.5, 1.05))) << "straddles the top face";
  EXPECT_FALSE(audit.collides(at(1.4, 0.5, 0.5))) << "0.05 m clear of the +x face";
  EXPECT_FALSE(audit.collides(at(0.5, 0.5, 1.15))) << "0.05 m above the top face";
  EXPECT_FALSE(audit.collides(at(5, 5, 5)));
}

TEST(CollisionAuditTest, ShapeOffsetInTheBodyFrameIsHonoured) {
  CollisionShape shifted = firefly();
  shifted.T_B_S.translation() = Vec3(1.0, 0, 0);
  const CollisionAudit audit(cube(0, 1), shifted);
  // The shape sits 1 m ahead of the body origin: behind it when facing away.
  EXPECT_TRUE(audit.collides(at(2.2, 0.5, 0.5, std::numbers::pi)));
  EXPECT_FALSE(audit.collides(at(2.2, 0.5, 0.5, 0)));
  EXPECT_FALSE(audit.collides(at(2.2, 0.5, 0.5, std::numbers::pi / 2)));
}

TEST(CollisionAuditTest, SegmentsThroughTheCubeCollide) {
  const CollisionAudit audit(cube(0, 1), firefly());
  const Pose4 left = at(-2, 0.5, 0.5);
  const Pose4 right = at(3, 0.5, 0.5);
  ASSERT_FALSE(audit.collides(left));
  ASSERT_FALSE(audit.collides(right));
  EXPECT_TRUE(audit.segmentCollides(left, right, 0.15));
  EXPECT_TRUE(audit.segmentCollides(right, left, 0.15));
  EXPECT_FALSE(audit.segmentCollides(at(-2, 2, 0.5), at(3, 2, 0.5), 0.15)) << "passes beside";
  EXPECT_TRUE(audit.segmentCollides(left, at(1.2, 0.5, 0.5), 0.15)) << "ends in contact";
}

TEST(CollisionAuditTest, TurningInPlaceSweepsTheShape) {
  const CollisionAudit audit(cube(0, 1), bar());
  // The cube's corner region at 45 degrees is 0.64 m from the pose: clear of
  // the bar along y (yaw pi/2) and along x (yaw pi), hit while it turns.
  const Pose4 along_y = at(-0.45, 1.45, 0.5, std::numbers::pi / 2);
  const Pose4 along_x = at(-0.45, 1.45, 0.5, std::numbers::pi);
  ASSERT_FALSE(audit.collides(along_y));
  ASSERT_FALSE(audit.collides(along_x));
  EXPECT_TRUE(audit.segmentCollides(along_y, along_x, 0.1));
}

TEST(CollisionAuditTest, EmptyMeshNeverCollides) {
  const CollisionAudit audit(TriangleMesh{}, firefly());
  EXPECT_FALSE(audit.collides(at(0, 0, 0)));
  EXPECT_FALSE(audit.segmentCollides(at(0, 0, 0), at(1, 0, 0), 0.1));
}

TEST(CollisionAuditTest, StepMustBePositive) {
  const CollisionAudit audit(cube(0, 1), firefly());
  EXPECT_THROW(audit.segmentCollides(at(-2, 0, 0), at(3, 0, 0), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace surfscout
