#pragma once
// Sensor: produces depth images of the scene from a camera pose. The one kind
// of plugin that is given the structure's mesh: it renders what a real
// camera would see (planners only ever see the images, through their maps).
//
// Lifecycle: construct(params) -> setup(mesh_W, rng) -> capture()*.
// Frames: capture() takes T_W_C, the camera optical frame (z forward, x right,
// y down) in W; the returned image carries the same T_W_C.
// Ownership: setup() borrows the mesh only for its duration (implementations
// copy what they need). Thread safety: capture() may be called from one thread
// at a time.

#include "surfscout/sdk/random.hpp"
#include "surfscout/sdk/sensor_model.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

class Sensor {
 public:
  static constexpr const char* kInterfaceName = "sensor";
  virtual ~Sensor() = default;

  /// Takes the structure's triangles in W. Throws SceneError on a mesh it
  /// cannot render (a triangle naming a vertex that does not exist).
  virtual void setup(const TriangleMesh& mesh_W, const Rng& rng) = 0;
  /// Frustum, range and intrinsics; valid after construction.
  virtual SensorModel model() const = 0;
  virtual CameraIntrinsics intrinsics() const = 0;
  /// Frames per simulated second while moving.
  virtual double rateHz() const = 0;
  /// Renders one depth image. Throws LifecycleError before setup().
  virtual DepthImage capture(const Transform& T_W_C, double stamp_s) = 0;
};

}  // namespace surfscout
