#include "surfscout/sim/collision_audit.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace surfscout {

struct CollisionAudit::Impl {
  std::unique_ptr<fcl::CollisionGeometryd> shape;
  Transform T_B_S;
  double bounding_radius_m = 0;
  std::unique_ptr<fcl::BVHModel<fcl::OBBRSSd>> mesh;  // null for a mesh without triangles
};

namespace {

std::unique_ptr<fcl::CollisionGeometryd> makeShape(const CollisionShape& shape) {
  switch (shape.kind) {
    case CollisionShape::Kind::kBox:
      return std::make_unique<fcl::Boxd>(shape.box_size_m);
    case CollisionShape::Kind::kCylinder:
      return std::make_unique<fcl::Cylinderd>(shape.radius_m, shape.length_m);
    case CollisionShape::Kind::kSphere:
      return std::make_unique<fcl::Sphered>(shape.radius_m);
  }
  throw std::invalid_argument("CollisionAudit: unknown collision shape kind");
}

}  // namespace

CollisionAudit::CollisionAudit(const TriangleMesh& mesh_W, const CollisionShape& shape)
    : impl_(std::make_unique<Impl>()) {
  impl_->shape = makeShape(shape);
  impl_->T_B_S = shape.T_B_S;
  impl_->bounding_radius_m = shape.boundingRadius();
  if (mesh_W.triangles.empty()) return;
  std::vector<fcl::Vector3d> vertices;
  vertices.reserve(mesh_W.vertices.size());
  for (const auto& v : mesh_W.vertices) vertices.push_back(v.cast<double>());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh_W.triangles.size());
  for (const auto& t : mesh_W.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  impl_->mesh = std::make_unique<fcl::BVHModel<fcl::OBBRSSd>>();
  if (impl_->mesh->beginModel(static_cast<int>(triangles.size()),
                              static_cast<int>(vertices.size())) != fcl::BVH_OK ||
      impl_->mesh->addSubModel(vertices, triangles) != fcl::BVH_OK ||
      impl_->mesh->endModel() != fcl::BVH_OK) {
    throw std::runtime_error("CollisionAudit: FCL could not build the BVH of a mesh of " +
                             std::to_string(triangles.size()) + " triangles");
  }
}

CollisionAudit::~CollisionAudit() = default;

bool CollisionAudit::collides(const Pose4& q) const {
  if (!impl_->mesh) return false;
  const fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  const Transform T_W_S = q.transform() * impl_->T_B_S;
  fcl::collide(impl_->shape.get(), T_W_S, impl_->mesh.get(), Transform::Identity(), request,
               result);
  return result.isCollision();
}

bool CollisionAudit::segmentCollides(const Pose4& a, const Pose4& b, double step_m) const {
  if (!(step_m > 0)) {
    throw std::invalid_argument(
        "CollisionAudit::segmentCollides: step_m = " + std::to_string(step_m) + " must be > 0");
  }
  const Vec3 delta = b.p_W - a.p_W;
  const double dyaw = wrapAngle(b.yaw_rad - a.yaw_rad);
  // No point of the shape moves further than the translation plus the arc at
  // the bounding radius.
  const double travel_m = delta.norm() + impl_->bounding_radius_m * std::abs(dyaw);
  const int intervals = std::max(1, static_cast<int>(std::ceil(travel_m / step_m)));
  for (int i = 0; i <= intervals; ++i) {
    const double s = static_cast<double>(i) / intervals;
    if (collides(Pose4{a.p_W + s * delta, a.yaw_rad + s * dyaw})) return true;
  }
  return false;
}

}  // namespace surfscout
