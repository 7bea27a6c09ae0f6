#pragma once
// Sensor: produces depth images of the scene from a camera pose.
//
// Lifecycle: construct(params) -> setup(scene, rng) -> capture()*.
// Frames: capture() takes T_W_C, the camera optical frame (z forward, x right,
// y down) in W; the returned image carries the same T_W_C.
// Ownership: setup() borrows the scene only for its duration (implementations
// copy what they need). Thread safety: capture() may be called from one thread
// at a time.

#include "surfscout/random.hpp"
#include "surfscout/scene.hpp"
#include "surfscout/sensor_model.hpp"

namespace surfscout {

class Sensor {
 public:
  static constexpr const char* kInterfaceName = "sensor";
  virtual ~Sensor() = default;

  virtual void setup(const Scene& scene, const Rng& rng) = 0;
  /// Frustum, range and intrinsics; valid after construction.
  virtual SensorModel model() const = 0;
  virtual CameraIntrinsics intrinsics() const = 0;
  /// Frames per simulated second while moving.
  virtual double rateHz() const = 0;
  /// Renders one depth image. Throws LifecycleError before setup().
  virtual DepthImage capture(const Transform& T_W_C, double stamp_s) = 0;
};

}  // namespace surfscout
