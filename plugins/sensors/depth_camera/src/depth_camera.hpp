#pragma once
// Pinhole depth camera (stereo / RGB-D stand-in) ray traced with Embree 3.
//
// Conventions (docs/sensors.md):
// - Camera frame C is optical: z forward, x right, y down.
// - Pixel (u, v), u the column and v the row, both 0-based, looks through its
//   centre: ray_C = ((u - cx) / fx, (v - cy) / fy, 1) with cx = (w - 1) / 2,
//   cy = (h - 1) / 2, fx = (w / 2) / tan(fov_h / 2), fy = (h / 2) / tan(fov_v / 2),
//   so the outer pixel edges span exactly the configured fields of view.
// - Depth is the z coordinate in C. The range limits apply to z, as RGB-D data
//   sheets state them. A surface nearer than min_range_m occludes what lies
//   behind it and gives no return, as on a real camera.
// - Noise "gaussian_quadratic": z' = z + N(0, (s * z^2)^2) with s =
//   noise_stddev_at_1m_m per metre squared (the usual stereo / structured-light
//   model: disparity noise is constant, depth noise grows with z^2). A noisy
//   value outside the range limits becomes kNoReturn.

#include <embree3/rtcore.h>

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

#include "surfscout/sdk/interfaces/sensor.hpp"
#include "surfscout/sdk/lifecycle.hpp"
#include "surfscout/sdk/params.hpp"

namespace surfscout::sensors {

/// Thread safety: capture() from one thread at a time; it starts its own worker
/// thread for large images and joins it before returning.
class DepthCamera final : public Sensor {
 public:
  static ParamSpecs paramSpecs();

  /// `params` validated against paramSpecs(). Throws ParamError when
  /// min_range_m is not below max_range_m.
  explicit DepthCamera(const ParamSet& params);
  DepthCamera(const DepthCamera&) = delete;
  DepthCamera& operator=(const DepthCamera&) = delete;

  /// Copies mesh_W into an Embree scene. Throws SceneError on a triangle
  /// indexing a missing vertex and std::runtime_error when Embree fails.
  void setup(const TriangleMesh& mesh_W, const Rng& rng) override;
  SensorModel model() const override;
  CameraIntrinsics intrinsics() const override { return intrinsics_; }
  double rateHz() const override { return rate_hz_; }
  DepthImage capture(const Transform& T_W_C, double stamp_s) override;

 private:
  struct DeviceDeleter {
    void operator()(RTCDevice device) const { rtcReleaseDevice(device); }
  };
  struct SceneDeleter {
    void operator()(RTCScene scene) const { rtcReleaseScene(scene); }
  };

  /// The rays of one 4x4-pixel tile in C, laid out for one 16-ray Embree packet.
  struct alignas(64) TileRays {
    float x[16];  // ray at z = 1; lanes outside the image hold 0
    float y[16];
    int valid[16];  // -1 for pixels inside the image, 0 for lanes past its edge
    int pixel[16];  // index into DepthImage::depth_m
  };

  /// Traces tiles [tile_begin, tile_end) of tiles_.
  void traceTiles(std::size_t tile_begin, std::size_t tile_end, const Eigen::Matrix3f& R_W_C,
                  const Eigen::Vector3f& p_W_C, std::vector<float>& depth_m) const;
  void addNoise(std::vector<float>& depth_m);

  CameraIntrinsics intrinsics_;
  double fov_horizontal_rad_;
  double fov_vertical_rad_;
  double min_range_m_;
  double max_range_m_;
  double rate_hz_;
  bool noise_on_;
  double noise_stddev_at_1m_m_;
  std::vector<TileRays> tiles_;  // row-major over the tiles
  std::size_t tiles_per_row_;
  bool two_threads_;  // large enough an image, and a second core to trace it on
  Lifecycle lifecycle_;
  std::optional<Rng> noise_rng_;  // set in setup(); Rng has no empty state
  // Declared device first so the scene is released before the device.
  std::unique_ptr<RTCDeviceTy, DeviceDeleter> device_;
  std::unique_ptr<RTCSceneTy, SceneDeleter> scene_;
};

}  // namespace surfscout::sensors
