#pragma once
// SurfaceModel: the structure's surface reconstructed from depth frames, each
// point with a confidence in [0, 1].
//
// Lifecycle: construct(params) -> setup(box) -> integrate()/extract(); reset()
// returns to the empty-but-set-up state. Frames: W, metres.
// Thread safety: extract() and save() are const and may run concurrently with
// each other, never with integrate() or reset().

#include <filesystem>
#include <vector>

#include "surfscout/sdk/sensor_model.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

struct SurfacePoint {
  Vec3 p_W;
  Vec3 normal_W;      // unit, pointing out of the structure (towards free space)
  double confidence;  // in [0, 1]
};

class SurfaceModel {
 public:
  static constexpr const char* kInterfaceName = "surface_model";
  virtual ~SurfaceModel() = default;

  virtual void setup(const Aabb& box_W) = 0;
  /// Edge length of the model's cells (voxels), metres; valid after construction.
  /// Analyses scale their own grids from it.
  virtual double resolution() const = 0;
  virtual void integrate(const DepthImage& frame) = 0;
  /// Surface points inside region_W. Idempotent.
  virtual std::vector<SurfacePoint> extract(const Aabb& region_W) const = 0;
  /// Area of the reconstructed surface in the box, m^2: what the frames have
  /// modelled so far. The run loop attributes its growth to what the robot
  /// was doing (metrics.json "modes"), so it must be cheap to ask after every
  /// leg: keep it up to date from what integrate() changed, not by a rescan.
  virtual double surfaceAreaM2() const = 0;
  virtual void save(const std::filesystem::path& file) const = 0;
  virtual void reset() = 0;
};

}  // namespace surfscout
