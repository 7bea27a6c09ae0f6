#pragma once
// A CollisionChecker test double for suites of plugins that need one (samplers,
// planners): configurations are free where a predicate on the position says so
// and the position lies in the box. Segments are sampled every 2 cm.

#include <functional>

#include "surfscout/sdk/interfaces/collision_checker.hpp"

namespace surfscout::conformance {

class PredicateChecker final : public CollisionChecker {
 public:
  PredicateChecker(Aabb box_W, std::function<bool(const Vec3&)> is_free)
      : box_W_(std::move(box_W)), is_free_(std::move(is_free)) {}

  void setup(const RobotModel&, const VolumetricMap&) override {}
  bool isFree(const Pose4& q, UnknownPolicy) const override {
    return box_W_.contains(q.p_W) && is_free_(q.p_W);
  }
  bool isSegmentFree(const Pose4& a, const Pose4& b, UnknownPolicy unknown) const override {
    const double length = (b.p_W - a.p_W).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(length / 0.02)));
    for (int i = 0; i <= steps; ++i) {
      Pose4 q = a;
      q.p_W = a.p_W + (b.p_W - a.p_W) * (static_cast<double>(i) / steps);
      if (!isFree(q, unknown)) return false;
    }
    return true;
  }

 private:
  Aabb box_W_;
  std::function<bool(const Vec3&)> is_free_;
};

}  // namespace surfscout::conformance
