#include "depth_camera.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>

#include "surfscout/sdk/plugin_api.hpp"

namespace surfscout::sensors {
namespace {

constexpr int kTileSize = 4;  // 4x4 pixels = one 16-ray Embree packet
constexpr int kPacketSize = kTileSize * kTileSize;
// Starting a thread costs about 0.1 ms, which a second core repays from about
// this many pixels on (docs/sensors.md has the measurements).
constexpr int kMinPixelsForTwoThreads = 64 * 64;

std::string embreeErrorName(RTCError error) {
  switch (error) {
    case RTC_ERROR_NONE:
      return "none";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
    default:
      return "unknown error " + std::to_string(static_cast<int>(error));
  }
}

void throwOnEmbreeError(RTCDevice device, const char* step) {
  const RTCError error = rtcGetDeviceError(device);
  if (error != RTC_ERROR_NONE) {
    throw std::runtime_error(std::string("depth_camera: Embree failed to ") + step + ": " +
                             embreeErrorName(error));
  }
}

}  // namespace

ParamSpecs DepthCamera::paramSpecs() {
  ParamSpecs specs;
  specs.integer("width_px", 160, 8, 4096, "px", "image width")
      .integer("height_px", 120, 8, 4096, "px", "image height")
      .real("fov_horizontal_deg", 90.0, 1.0, 170.0, "deg",
            "horizontal field of view, spanned by the outer pixel edges")
      .real("fov_vertical_deg", 60.0, 1.0, 170.0, "deg",
            "vertical field of view, spanned by the outer pixel edges")
      .real("min_range_m", 0.3, 0.0, 1000.0, "m",
            "nearest depth (z in the camera frame) returned; nearer surfaces give no return")
      .real("max_range_m", 8.0, 0.01, 1000.0, "m", "farthest depth (z in the camera frame)")
      .real("rate_hz", 1.0, 0.01, 100.0, "Hz", "frames per simulated second while moving")
      .text("noise", "none", {"none", "gaussian_quadratic"},
            "depth noise model; gaussian_quadratic: sigma(z) = noise_stddev_at_1m_m * z^2")
      .real("noise_stddev_at_1m_m", 0.0015, 0.0, 1.0, "m",
            "standard deviation of the depth noise at 1 m (gaussian_quadratic)");
  return specs;
}

DepthCamera::DepthCamera(const ParamSet& params)
    : fov_horizontal_rad_(degToRad(params.getDouble("fov_horizontal_deg"))),
      fov_vertical_rad_(degToRad(params.getDouble("fov_vertical_deg"))),
      min_range_m_(params.getDouble("min_range_m")),
      max_range_m_(params.getDouble("max_range_m")),
      rate_hz_(params.getDouble("rate_hz")),
      noise_on_(params.getString("noise") == "gaussian_quadratic"),
      noise_stddev_at_1m_m_(params.getDouble("noise_stddev_at_1m_m")),
      lifecycle_("depth_camera") {
  if (min_range_m_ >= max_range_m_) {
    throw ParamError(params.owner + ".min_range_m = " + std::to_string(min_range_m_) +
                     ": must be below max_range_m = " + std::to_string(max_range_m_));
  }
  intrinsics_.width = static_cast<int>(params.getInt("width_px"));
  intrinsics_.height = static_cast<int>(params.getInt("height_px"));
  intrinsics_.fx = 0.5 * intrinsics_.width / std::tan(0.5 * fov_horizontal_rad_);
  intrinsics_.fy = 0.5 * intrinsics_.height / std::tan(0.5 * fov_vertical_rad_);
  intrinsics_.cx = 0.5 * (intrinsics_.width - 1);
  intrinsics_.cy = 0.5 * (intrinsics_.height - 1);

  // Precomputed once: per frame only the rotation into W is left to do.
  const int width = intrinsics_.width;
  const int height = intrinsics_.height;
  tiles_per_row_ = static_cast<std::size_t>((width + kTileSize - 1) / kTileSize);
  const std::size_t tile_rows = static_cast<std::size_t>((height + kTileSize - 1) / kTileSize);
  tiles_.resize(tiles_per_row_ * tile_rows);
  for (std::size_t tile = 0; tile < tiles_.size(); ++tile) {
    TileRays& rays = tiles_[tile];
    for (int lane = 0; lane < kPacketSize; ++lane) {
      const int u = static_cast<int>(tile % tiles_per_row_) * kTileSize + lane % kTileSize;
      const int v = static_cast<int>(tile / tiles_per_row_) * kTileSize + lane / kTileSize;
      const bool inside = u < width && v < height;
      rays.x[lane] = inside ? static_cast<float>((u - intrinsics_.cx) / intrinsics_.fx) : 0.0f;
      rays.y[lane] = inside ? static_cast<float>((v - intrinsics_.cy) / intrinsics_.fy) : 0.0f;
      rays.valid[lane] = inside ? -1 : 0;
      rays.pixel[lane] = inside ? v * width + u : 0;
    }
  }
  two_threads_ =
      width * height >= kMinPixelsForTwoThreads && std::thread::hardware_concurrency() >= 2;
}

void DepthCamera::setup(const TriangleMesh& mesh, const Rng& rng) {
  lifecycle_.requireNotSetUp("setup");
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int corner = 0; corner < 3; ++corner) {
      const int index = mesh.triangles[i][corner];
      if (index < 0 || static_cast<std::size_t>(index) >= mesh.vertices.size()) {
        throw SceneError("depth_camera: triangle " + std::to_string(i) + " references vertex " +
                         std::to_string(index) + " of " + std::to_string(mesh.vertices.size()));
      }
    }
  }

  device_.reset(rtcNewDevice(nullptr));
  if (!device_) {
    throw std::runtime_error("depth_camera: Embree failed to create a device: " +
                             embreeErrorName(rtcGetDeviceError(nullptr)));
  }
  scene_.reset(rtcNewScene(device_.get()));
  // Robust traversal keeps rays through shared triangle edges from slipping
  // through the crack between the two triangles.
  rtcSetSceneFlags(scene_.get(), RTC_SCENE_FLAG_ROBUST);
  if (!mesh.triangles.empty()) {
    RTCGeometry geometry = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), mesh.vertices.size()));
    auto* indices = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), mesh.triangles.size()));
    if (vertices == nullptr || indices == nullptr) {
      rtcReleaseGeometry(geometry);
      throwOnEmbreeError(device_.get(), "allocate the mesh buffers");
    }
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      for (int k = 0; k < 3; ++k) vertices[3 * i + k] = mesh.vertices[i][k];
    }
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
      for (int k = 0; k < 3; ++k) indices[3 * i + k] = static_cast<unsigned>(mesh.triangles[i][k]);
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene_.get(), geometry);
    rtcReleaseGeometry(geometry);  // the scene holds its own reference
  }
  rtcCommitScene(scene_.get());
  throwOnEmbreeError(device_.get(), "build the scene");

  noise_rng_.emplace(rng.derive("depth_camera_noise"));
  lifecycle_.markSetUp();
}

SensorModel DepthCamera::model() const {
  SensorModel model;
  model.fov_horizontal_rad = fov_horizontal_rad_;
  model.fov_vertical_rad = fov_vertical_rad_;
  model.min_range_m = min_range_m_;
  model.max_range_m = max_range_m_;
  return model;
}

DepthImage DepthCamera::capture(const Transform& T_W_C, double stamp_s) {
  lifecycle_.requireSetUp("capture");
  DepthImage image;
  image.intrinsics = intrinsics_;
  image.min_range_m = min_range_m_;
  image.max_range_m = max_range_m_;
  image.T_W_C = T_W_C;
  image.stamp_s = stamp_s;
  image.depth_m.resize(static_cast<std::size_t>(intrinsics_.width) * intrinsics_.height);

  const Eigen::Matrix3f R_W_C = T_W_C.rotation().cast<float>();
  const Eigen::Vector3f p_W_C = T_W_C.translation().cast<float>();
  if (!two_threads_) {
    traceTiles(0, tiles_.size(), R_W_C, p_W_C, image.depth_m);
  } else {
    // Each thread writes the pixels of its own tile rows of the same vector.
    const std::size_t split = tiles_.size() / tiles_per_row_ / 2 * tiles_per_row_;
    std::jthread worker([&] { traceTiles(split, tiles_.size(), R_W_C, p_W_C, image.depth_m); });
    traceTiles(0, split, R_W_C, p_W_C, image.depth_m);
  }
  if (noise_on_) addNoise(image.depth_m);
  return image;
}

void DepthCamera::traceTiles(std::size_t tile_begin, std::size_t tile_end,
                             const Eigen::Matrix3f& R_W_C, const Eigen::Vector3f& p_W_C,
                             std::vector<float>& depth_m) const {
  const auto min_range = static_cast<float>(min_range_m_);
  const auto max_range = static_cast<float>(max_range_m_);

  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  // Embree only writes tfar and the hit, so the other fields are set once.
  RTCRayHit16 packet;
  for (int lane = 0; lane < kPacketSize; ++lane) {
    packet.ray.org_x[lane] = p_W_C.x();
    packet.ray.org_y[lane] = p_W_C.y();
    packet.ray.org_z[lane] = p_W_C.z();
    // tnear is 0, not min_range_m: a surface nearer than the minimum range
    // must hide what lies behind it.
    packet.ray.tnear[lane] = 0.0f;
    packet.ray.time[lane] = 0.0f;
    // Debian's Embree is built with ray masks: a zero mask hits nothing.
    packet.ray.mask[lane] = 0xFFFFFFFFu;
    packet.ray.id[lane] = static_cast<unsigned>(lane);
    packet.ray.flags[lane] = 0;
    packet.hit.instID[0][lane] = RTC_INVALID_GEOMETRY_ID;
  }

  for (std::size_t tile = tile_begin; tile < tile_end; ++tile) {
    const TileRays& rays = tiles_[tile];
    for (int lane = 0; lane < kPacketSize; ++lane) {
      // The direction keeps z = 1 in C, so the hit distance t is the depth z
      // itself and tfar = max_range_m bounds z, not the Euclidean range.
      packet.ray.dir_x[lane] =
          R_W_C(0, 0) * rays.x[lane] + R_W_C(0, 1) * rays.y[lane] + R_W_C(0, 2);
      packet.ray.dir_y[lane] =
          R_W_C(1, 0) * rays.x[lane] + R_W_C(1, 1) * rays.y[lane] + R_W_C(1, 2);
      packet.ray.dir_z[lane] =
          R_W_C(2, 0) * rays.x[lane] + R_W_C(2, 1) * rays.y[lane] + R_W_C(2, 2);
      packet.ray.tfar[lane] = max_range;
      packet.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(rays.valid, scene_.get(), &context, &packet);
    for (int lane = 0; lane < kPacketSize; ++lane) {
      if (rays.valid[lane] == 0) continue;
      const float z = packet.ray.tfar[lane];
      const bool hit = packet.hit.geomID[lane] != RTC_INVALID_GEOMETRY_ID && z >= min_range;
      depth_m[static_cast<std::size_t>(rays.pixel[lane])] = hit ? z : DepthImage::kNoReturn;
    }
  }
}

void DepthCamera::addNoise(std::vector<float>& depth_m) {
  // Drawn in pixel order on the calling thread, so a given seed and sequence of
  // captures gives the same noise whatever the threading.
  for (float& z : depth_m) {
    if (z == DepthImage::kNoReturn) continue;
    const double sigma_m = noise_stddev_at_1m_m_ * static_cast<double>(z) * z;
    const double noisy_m = z + sigma_m * noise_rng_->normal();
    z = (noisy_m >= min_range_m_ && noisy_m <= max_range_m_) ? static_cast<float>(noisy_m)
                                                             : DepthImage::kNoReturn;
  }
}

}  // namespace surfscout::sensors

SURFSCOUT_PLUGIN(registry) {
  using surfscout::sensors::DepthCamera;
  registry.add<surfscout::Sensor>(
      "depth_camera",
      "pinhole depth camera (stereo / RGB-D) ray traced with Embree; optional z^2 Gaussian noise",
      DepthCamera::paramSpecs(),
      [](const surfscout::ParamSet& params) -> std::unique_ptr<surfscout::Sensor> {
        return std::make_unique<DepthCamera>(params);
      });
}
