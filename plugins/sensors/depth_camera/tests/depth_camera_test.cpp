// The depth_camera plugin beyond the Sensor conformance suite: its noise
// model, image sizes that do not fill whole 4x4 packets, and its own parameter
// and scene checks. The plugin is loaded from the build's plugin folder, as the
// run loop loads it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <utility>

#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/sensor.hpp"
#include "surfscout/sim/scene.hpp"

namespace surfscout {
namespace {

class DepthCameraTest : public testing::Test {
 protected:
  void SetUp() override {
    const auto library =
        std::filesystem::path(SURFSCOUT_PLUGIN_DIR) / "libsurfscout_depth_camera.so";
    ASSERT_TRUE(host_.loadLibrary(library))
        << library << ": " << (host_.errors().empty() ? "" : host_.errors().back().reason);
  }

  /// The plugin with its defaults except `overrides`.
  std::unique_ptr<Sensor> camera(const std::map<std::string, ParamValue>& overrides = {}) const {
    PluginChoice choice = defaultChoice(host_.registry(), Sensor::kInterfaceName, "depth_camera");
    ParamSet params = *choice.params;
    for (const auto& [key, value] : overrides) params.values[key] = value;
    choice.params = std::make_shared<const ParamSet>(std::move(params));
    return host_.registry().create<Sensor>(choice);
  }

  PluginHost host_;
};

/// A 100 m square wall facing a camera at the origin looking along +z of W
/// (identity pose), at depth z_m.
Scene wallScene(double z_m) {
  Scene scene;
  scene.name = "wall";
  scene.mesh_W.vertices = {{-50, -50, static_cast<float>(z_m)},
                           {50, -50, static_cast<float>(z_m)},
                           {50, 50, static_cast<float>(z_m)},
                           {-50, 50, static_cast<float>(z_m)}};
  scene.mesh_W.triangles = {{0, 1, 2}, {0, 2, 3}};
  scene.box_W = Aabb{Vec3(-51, -51, -1), Vec3(51, 51, z_m + 1)};
  return scene;
}

TEST_F(DepthCameraTest, GaussianNoiseGrowsWithDepthSquared) {
  for (const double z_m : {2.5, 5.0}) {
    auto sensor = camera({{"noise", std::string("gaussian_quadratic")}});
    sensor->setup(wallScene(z_m).mesh_W, Rng(3));
    const DepthImage image = sensor->capture(Transform::Identity(), 0.0);
    double sum = 0, sum_sq = 0;
    for (const float z : image.depth_m) {
      ASSERT_NE(z, DepthImage::kNoReturn);
      sum += z - z_m;
      sum_sq += (z - z_m) * (z - z_m);
    }
    const double n = static_cast<double>(image.depth_m.size());
    const double mean = sum / n;
    const double stddev = std::sqrt(sum_sq / n - mean * mean);
    const double expected_stddev = 0.0015 * z_m * z_m;
    // Five standard errors of the mean and of the standard deviation.
    EXPECT_NEAR(mean, 0.0, 5.0 * expected_stddev / std::sqrt(n)) << "wall at " << z_m << " m";
    EXPECT_NEAR(stddev, expected_stddev, 5.0 * expected_stddev / std::sqrt(2.0 * n))
        << "wall at " << z_m << " m";
  }
}

TEST_F(DepthCameraTest, NoiseChangesEveryFrameAndFollowsTheSeed) {
  const std::map<std::string, ParamValue> noisy{{"noise", std::string("gaussian_quadratic")}};
  auto first = camera(noisy);
  auto same_seed = camera(noisy);
  auto other_seed = camera(noisy);
  first->setup(wallScene(3.0).mesh_W, Rng(11));
  same_seed->setup(wallScene(3.0).mesh_W, Rng(11));
  other_seed->setup(wallScene(3.0).mesh_W, Rng(12));

  const DepthImage frame0 = first->capture(Transform::Identity(), 0.0);
  const DepthImage frame1 = first->capture(Transform::Identity(), 1.0);
  EXPECT_NE(frame0.depth_m, frame1.depth_m);
  EXPECT_EQ(same_seed->capture(Transform::Identity(), 0.0).depth_m, frame0.depth_m);
  EXPECT_EQ(same_seed->capture(Transform::Identity(), 1.0).depth_m, frame1.depth_m);
  EXPECT_NE(other_seed->capture(Transform::Identity(), 0.0).depth_m, frame0.depth_m);
}

TEST_F(DepthCameraTest, NoisyDepthsOutsideTheRangeAreDropped) {
  // A wall just inside max range: about half the noisy values fall beyond it.
  auto sensor = camera({{"noise", std::string("gaussian_quadratic")}});
  sensor->setup(wallScene(7.99).mesh_W, Rng(5));
  const DepthImage image = sensor->capture(Transform::Identity(), 0.0);
  std::size_t returns = 0;
  for (const float z : image.depth_m) {
    if (z == DepthImage::kNoReturn) continue;
    ++returns;
    EXPECT_LE(z, 8.0f);
  }
  EXPECT_GT(returns, image.depth_m.size() / 4);
  EXPECT_LT(returns, 3 * image.depth_m.size() / 4);
}

TEST_F(DepthCameraTest, ImageSizesOffThePacketGridAreFilled) {
  // 37 x 23 leaves partial 4x4 tiles on the right and bottom edges and is
  // small enough to be traced on one thread; 640 x 480 uses two.
  for (const auto& [width, height] : {std::pair{37LL, 23LL}, std::pair{640LL, 480LL}}) {
    auto sensor = camera({{"width_px", width}, {"height_px", height}});
    sensor->setup(wallScene(4.0).mesh_W, Rng(1));
    const DepthImage image = sensor->capture(Transform::Identity(), 0.0);
    ASSERT_EQ(image.depth_m.size(), static_cast<std::size_t>(width * height));
    for (std::size_t i = 0; i < image.depth_m.size(); ++i) {
      ASSERT_NEAR(image.depth_m[i], 4.0, 1e-4) << "pixel " << i % width << ", " << i / width;
    }
  }
}

TEST_F(DepthCameraTest, IntrinsicsFollowTheFieldOfView) {
  auto sensor = camera({{"width_px", 200LL}, {"height_px", 100LL}});
  const CameraIntrinsics K = sensor->intrinsics();
  EXPECT_NEAR(K.fx, 100.0, 1e-9);                                    // 90 deg over 200 px
  EXPECT_NEAR(K.fy, 50.0 / std::tan(std::numbers::pi / 6.0), 1e-9);  // 60 deg over 100 px
  EXPECT_DOUBLE_EQ(K.cx, 99.5);
  EXPECT_DOUBLE_EQ(K.cy, 49.5);
  EXPECT_DOUBLE_EQ(sensor->rateHz(), 1.0);
}

TEST_F(DepthCameraTest, MinRangeNotBelowMaxRangeIsRejected) {
  EXPECT_THROW(camera({{"min_range_m", 8.0}}), ParamError);
}

TEST_F(DepthCameraTest, TriangleIndexingAMissingVertexIsRejected) {
  Scene scene = wallScene(3.0);
  scene.mesh_W.triangles.emplace_back(0, 2, 4);
  auto sensor = camera();
  EXPECT_THROW(sensor->setup(scene.mesh_W, Rng(1)), SceneError);
}

}  // namespace
}  // namespace surfscout
