// Sensor conformance: every Sensor plugin, built with its default parameters,
// must render planes placed in front of it at the analytic z-depth, return
// nothing outside its frustum and range, honour the lifecycle, and be
// reproducible. The scenes are built here, from a few large triangles placed in
// the camera frame, so the expected depth of every pixel is known exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>

#include "surfscout/sdk/interfaces/sensor.hpp"
#include "surfscout/sdk/lifecycle.hpp"
#include "surfscout/sdk/plugin_defaults.hpp"
#include "surfscout/testing/suites.hpp"

namespace surfscout::conformance {
namespace {

constexpr double kDepthToleranceM = 1e-4;
// Pixels whose analytic depth lies this close to a range limit may fall either
// side of it after float rounding; they are not checked.
constexpr double kRangeMarginM = 1e-3;

/// A camera pose that is neither axis-aligned nor at the origin, so a plugin
/// mixing up frames or dropping the translation fails.
Transform testPose() {
  Transform T_W_C = Transform::Identity();
  T_W_C.translation() = Vec3(1.5, -2.0, 1.25);
  T_W_C.linear() = Eigen::AngleAxisd(0.7, Vec3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  return T_W_C;
}

/// A depth well inside the sensor's range: 3 m unless the range is elsewhere.
double wallDepth(const SensorModel& model) {
  const double span = model.max_range_m - model.min_range_m;
  return std::clamp(3.0, model.min_range_m + 0.25 * span, model.min_range_m + 0.75 * span);
}

/// Adds the square centre_C +- a_C +- b_C (two triangles), given in C, to the mesh in W.
void addQuad(TriangleMesh& mesh_W, const Transform& T_W_C, const Vec3& centre_C, const Vec3& a_C,
             const Vec3& b_C) {
  const int first = static_cast<int>(mesh_W.vertices.size());
  const Vec3 corners_C[] = {centre_C - a_C - b_C, centre_C + a_C - b_C, centre_C + a_C + b_C,
                            centre_C - a_C + b_C};
  for (const Vec3& corner_C : corners_C) {
    mesh_W.vertices.push_back((T_W_C * corner_C).cast<float>());
  }
  mesh_W.triangles.emplace_back(first, first + 1, first + 2);
  mesh_W.triangles.emplace_back(first, first + 2, first + 3);
}

/// Half extents of a wall at depth z that covers the whole frustum with margin.
std::pair<double, double> coveringHalfExtents(const SensorModel& model, double z) {
  return {1.5 * z * std::tan(0.5 * model.fov_horizontal_rad) + 1.0,
          1.5 * z * std::tan(0.5 * model.fov_vertical_rad) + 1.0};
}

/// A wall facing the camera at depth z (in C), covering the frustum.
void addFrontalWall(TriangleMesh& mesh_W, const Transform& T_W_C, const SensorModel& model,
                    double z) {
  const auto [half_x, half_y] = coveringHalfExtents(model, z);
  addQuad(mesh_W, T_W_C, Vec3(0, 0, z), Vec3(half_x, 0, 0), Vec3(0, half_y, 0));
}

class SensorCase : public testing::Test {
 public:
  using Body = std::function<void(const Registry&, const std::string&)>;
  SensorCase(const Registry& registry, std::string plugin, Body body)
      : registry_(registry), plugin_(std::move(plugin)), body_(std::move(body)) {}
  void TestBody() override { body_(registry_, plugin_); }

 private:
  const Registry& registry_;
  std::string plugin_;
  Body body_;
};

std::unique_ptr<Sensor> makeSensor(const Registry& registry, const std::string& plugin) {
  return registry.create<Sensor>(defaultChoice(registry, Sensor::kInterfaceName, plugin));
}

/// Builds the plugin, sets it up on the scene from `build_mesh_W` (given the
/// plugin's model and the test pose) and captures one image from the test pose.
DepthImage captureOf(const Registry& registry, const std::string& plugin,
                     const std::function<void(TriangleMesh&, const SensorModel&)>& build_mesh_W) {
  auto sensor = makeSensor(registry, plugin);
  TriangleMesh mesh_W;
  build_mesh_W(mesh_W, sensor->model());
  sensor->setup(mesh_W, Rng(1));
  return sensor->capture(testPose(), 0.0);
}

int countReturns(const DepthImage& image) {
  return static_cast<int>(std::count_if(image.depth_m.begin(), image.depth_m.end(),
                                        [](float z) { return z != DepthImage::kNoReturn; }));
}

void captureBeforeSetupThrows(const Registry& registry, const std::string& plugin) {
  auto sensor = makeSensor(registry, plugin);
  EXPECT_THROW(sensor->capture(testPose(), 0.0), LifecycleError);
}

void setupTwiceThrows(const Registry& registry, const std::string& plugin) {
  auto sensor = makeSensor(registry, plugin);
  TriangleMesh mesh_W;
  addFrontalWall(mesh_W, testPose(), sensor->model(), wallDepth(sensor->model()));
  sensor->setup(mesh_W, Rng(1));
  EXPECT_THROW(sensor->setup(mesh_W, Rng(1)), LifecycleError);
}

void imageCarriesPoseStampAndModel(const Registry& registry, const std::string& plugin) {
  auto sensor = makeSensor(registry, plugin);
  const CameraIntrinsics K = sensor->intrinsics();
  const SensorModel model = sensor->model();
  TriangleMesh mesh_W;
  addFrontalWall(mesh_W, testPose(), model, wallDepth(model));
  sensor->setup(mesh_W, Rng(1));
  const DepthImage image = sensor->capture(testPose(), 12.5);

  EXPECT_TRUE(image.T_W_C.isApprox(testPose(), 0.0));
  EXPECT_EQ(image.stamp_s, 12.5);
  EXPECT_EQ(image.intrinsics.width, K.width);
  EXPECT_EQ(image.intrinsics.height, K.height);
  EXPECT_EQ(image.intrinsics.fx, K.fx);
  EXPECT_EQ(image.intrinsics.fy, K.fy);
  EXPECT_EQ(image.intrinsics.cx, K.cx);
  EXPECT_EQ(image.intrinsics.cy, K.cy);
  EXPECT_EQ(image.depth_m.size(), static_cast<std::size_t>(K.width) * K.height);
  EXPECT_EQ(image.min_range_m, model.min_range_m);
  EXPECT_EQ(image.max_range_m, model.max_range_m);
  EXPECT_GT(sensor->rateHz(), 0.0);
}

void intrinsicsAgreeWithModel(const Registry& registry, const std::string& plugin) {
  // Planners reason with model(); the image must cover that frustum and no more.
  auto sensor = makeSensor(registry, plugin);
  const CameraIntrinsics K = sensor->intrinsics();
  const SensorModel model = sensor->model();
  ASSERT_GT(K.width, 0);
  ASSERT_GT(K.height, 0);
  DepthImage image;
  image.intrinsics = K;
  const double tan_half_h = std::tan(0.5 * model.fov_horizontal_rad);
  const double tan_half_v = std::tan(0.5 * model.fov_vertical_rad);
  const Vec3 first = image.rayAtUnitDepth(0, 0);
  const Vec3 last = image.rayAtUnitDepth(K.width - 1, K.height - 1);
  for (const double x : {first.x(), last.x()}) {
    EXPECT_LE(std::abs(x), tan_half_h);
    EXPECT_GE(std::abs(x), tan_half_h - 1.0 / K.fx) << "image narrower than the model's fov";
  }
  for (const double y : {first.y(), last.y()}) {
    EXPECT_LE(std::abs(y), tan_half_v);
    EXPECT_GE(std::abs(y), tan_half_v - 1.0 / K.fy) << "image lower than the model's fov";
  }
  EXPECT_LT(model.min_range_m, model.max_range_m);
  EXPECT_GE(model.min_range_m, 0.0);
}

void frontalWallAtAnalyticDepth(const Registry& registry, const std::string& plugin) {
  double z_wall = 0;
  const DepthImage image =
      captureOf(registry, plugin, [&](TriangleMesh& mesh_W, const SensorModel& model) {
        z_wall = wallDepth(model);
        addFrontalWall(mesh_W, testPose(), model, z_wall);
      });
  int wrong = 0;
  for (int v = 0; v < image.intrinsics.height; ++v) {
    for (int u = 0; u < image.intrinsics.width; ++u) {
      if (std::abs(image.at(u, v) - z_wall) > kDepthToleranceM && ++wrong <= 5) {
        ADD_FAILURE() << "pixel (" << u << ", " << v << "): depth " << image.at(u, v)
                      << " m, expected " << z_wall << " m";
      }
    }
  }
  EXPECT_EQ(wrong, 0) << "pixels off the wall at " << z_wall << " m";
}

void tiltedPlaneAtAnalyticDepth(const Registry& registry, const std::string& plugin) {
  // Plane through (0, 0, d) in C, tilted about both image axes, large enough
  // to cover every point of the frustum up to max range. Pixels whose plane
  // point is nearer than min range or beyond max range must be empty.
  const Eigen::Matrix3d R_tilt =
      (Eigen::AngleAxisd(0.5, Vec3::UnitX()) * Eigen::AngleAxisd(-0.35, Vec3::UnitY()))
          .toRotationMatrix();
  const Vec3 normal_C = R_tilt * Vec3(0, 0, -1);
  Vec3 origin_C = Vec3::Zero();
  SensorModel model;
  const DepthImage image =
      captureOf(registry, plugin, [&](TriangleMesh& mesh_W, const SensorModel& sensor_model) {
        model = sensor_model;
        origin_C = Vec3(0, 0, wallDepth(model));
        const double reach = 2.0 * model.max_range_m *
                                 std::hypot(1.0, std::tan(0.5 * model.fov_horizontal_rad),
                                            std::tan(0.5 * model.fov_vertical_rad)) +
                             1.0;
        addQuad(mesh_W, testPose(), origin_C, reach * (R_tilt * Vec3::UnitX()),
                reach * (R_tilt * Vec3::UnitY()));
      });

  int checked_returns = 0, checked_empty = 0, wrong = 0;
  for (int v = 0; v < image.intrinsics.height; ++v) {
    for (int u = 0; u < image.intrinsics.width; ++u) {
      const Vec3 ray_C = image.rayAtUnitDepth(u, v);
      const double facing = normal_C.dot(ray_C);
      // Points of the plane seen through this pixel: z = (n . o) / (n . ray).
      const double z =
          facing < 0 ? normal_C.dot(origin_C) / facing : std::numeric_limits<double>::infinity();
      const float got = image.at(u, v);
      if (z >= model.min_range_m + kRangeMarginM && z <= model.max_range_m - kRangeMarginM) {
        ++checked_returns;
        if (std::abs(got - z) > kDepthToleranceM && ++wrong <= 5) {
          ADD_FAILURE() << "pixel (" << u << ", " << v << "): depth " << got << " m, expected " << z
                        << " m";
        }
      } else if (z < model.min_range_m - kRangeMarginM || z > model.max_range_m + kRangeMarginM) {
        ++checked_empty;
        if (got != DepthImage::kNoReturn && ++wrong <= 5) {
          ADD_FAILURE() << "pixel (" << u << ", " << v << "): depth " << got
                        << " m, expected no return (plane at " << z << " m)";
        }
      }
    }
  }
  EXPECT_EQ(wrong, 0);
  // The tilt must exercise both cases, or the test proves nothing.
  EXPECT_GT(checked_returns, 0);
  EXPECT_GT(checked_empty, 0);
}

void returnsLieInModelFrustum(const Registry& registry, const std::string& plugin) {
  SensorModel model;
  const DepthImage image =
      captureOf(registry, plugin, [&](TriangleMesh& mesh_W, const SensorModel& sensor_model) {
        model = sensor_model;
        addFrontalWall(mesh_W, testPose(), model, wallDepth(model));
      });
  ASSERT_GT(countReturns(image), 0);
  for (int v = 0; v < image.intrinsics.height; ++v) {
    for (int u = 0; u < image.intrinsics.width; ++u) {
      if (image.at(u, v) == DepthImage::kNoReturn) continue;
      const Vec3 p_C = image.at(u, v) * image.rayAtUnitDepth(u, v);
      ASSERT_TRUE(model.inFrustum(p_C)) << "pixel (" << u << ", " << v << ") sees "
                                        << p_C.transpose() << " outside the model's frustum";
    }
  }
}

void noReturnOutsideFrustum(const Registry& registry, const std::string& plugin) {
  const DepthImage image =
      captureOf(registry, plugin, [&](TriangleMesh& mesh_W, const SensorModel& model) {
        const double z = wallDepth(model);
        const auto [half_x, half_y] = coveringHalfExtents(model, z);
        // Behind the camera, facing it.
        addQuad(mesh_W, testPose(), Vec3(0, 0, -z), Vec3(half_x, 0, 0), Vec3(0, half_y, 0));
        // At the wall's depth but entirely beyond the right edge of the view.
        const double edge_x = 1.1 * z * std::tan(0.5 * model.fov_horizontal_rad) + 0.1;
        addQuad(mesh_W, testPose(), Vec3(edge_x + half_x, 0, z), Vec3(half_x, 0, 0),
                Vec3(0, half_y, 0));
        // Above the top edge of the view (y points down in C).
        const double edge_y = 1.1 * z * std::tan(0.5 * model.fov_vertical_rad) + 0.1;
        addQuad(mesh_W, testPose(), Vec3(0, -edge_y - half_y, z), Vec3(half_x, 0, 0),
                Vec3(0, half_y, 0));
      });
  EXPECT_EQ(countReturns(image), 0);
}

void noReturnBeyondMaxRange(const Registry& registry, const std::string& plugin) {
  const DepthImage image =
      captureOf(registry, plugin, [&](TriangleMesh& mesh_W, const SensorModel& model) {
        addFrontalWall(mesh_W, testPose(), model, 1.02 * model.max_range_m + 0.01);
      });
  EXPECT_EQ(countReturns(image), 0);
}

void wallJustInsideMaxRangeIsSeen(const Registry& registry, const std::string& plugin) {
  double z_wall = 0;
  const DepthImage image =
      captureOf(registry, plugin, [&](TriangleMesh& mesh_W, const SensorModel& model) {
        z_wall = model.max_range_m - 0.01;
        addFrontalWall(mesh_W, testPose(), model, z_wall);
      });
  EXPECT_EQ(countReturns(image), static_cast<int>(image.depth_m.size()))
      << "a wall at " << z_wall << " m is within max range";
}

void noReturnNearerThanMinRange(const Registry& registry, const std::string& plugin) {
  auto sensor = makeSensor(registry, plugin);
  const SensorModel model = sensor->model();
  if (model.min_range_m <= 0) GTEST_SKIP() << "the sensor has no minimum range";
  // A near wall hides the far one: the pixel sees the near wall, which is too
  // close to measure, not the far wall through it.
  TriangleMesh mesh_W;
  addFrontalWall(mesh_W, testPose(), model, 0.9 * model.min_range_m);
  addFrontalWall(mesh_W, testPose(), model, wallDepth(model));
  sensor->setup(mesh_W, Rng(1));
  EXPECT_EQ(countReturns(sensor->capture(testPose(), 0.0)), 0);
}

void sameSeedSameImages(const Registry& registry, const std::string& plugin) {
  Transform T_W_C_second = testPose();
  T_W_C_second.translation() += Vec3(0.2, 0.1, -0.1);
  std::vector<DepthImage> images[2];
  for (auto& run : images) {
    auto sensor = makeSensor(registry, plugin);
    TriangleMesh mesh_W;
    const SensorModel model = sensor->model();
    addQuad(mesh_W, testPose(), Vec3(0, 0, wallDepth(model)),
            (Eigen::AngleAxisd(0.4, Vec3::UnitY()) * Vec3::UnitX()) * 3.0, Vec3(0, 2.0, 0));
    sensor->setup(mesh_W, Rng(42));
    run.push_back(sensor->capture(testPose(), 0.0));
    run.push_back(sensor->capture(T_W_C_second, 1.0));
  }
  ASSERT_GT(countReturns(images[0][0]), 0);
  for (std::size_t frame = 0; frame < 2; ++frame) {
    EXPECT_EQ(images[0][frame].depth_m, images[1][frame].depth_m) << "frame " << frame;
  }
}

}  // namespace

void registerSensorSuite(const Registry& registry, const PluginInfo& info) {
  using Body = SensorCase::Body;
  const std::pair<const char*, Body> cases[] = {
      {"CaptureBeforeSetupThrows", captureBeforeSetupThrows},
      {"SetupTwiceThrows", setupTwiceThrows},
      {"ImageCarriesPoseStampAndModel", imageCarriesPoseStampAndModel},
      {"IntrinsicsAgreeWithModel", intrinsicsAgreeWithModel},
      {"FrontalWallAtAnalyticDepth", frontalWallAtAnalyticDepth},
      {"TiltedPlaneAtAnalyticDepth", tiltedPlaneAtAnalyticDepth},
      {"ReturnsLieInModelFrustum", returnsLieInModelFrustum},
      {"NoReturnOutsideFrustum", noReturnOutsideFrustum},
      {"NoReturnBeyondMaxRange", noReturnBeyondMaxRange},
      {"WallJustInsideMaxRangeIsSeen", wallJustInsideMaxRangeIsSeen},
      {"NoReturnNearerThanMinRange", noReturnNearerThanMinRange},
      {"SameSeedSameImages", sameSeedSameImages},
  };
  const std::string suite = "SensorConformance/" + info.name;
  for (const auto& [name, body] : cases) {
    testing::RegisterTest(suite.c_str(), name, nullptr, nullptr, __FILE__, __LINE__,
                          [&registry, plugin = info.name, body = body]() -> SensorCase* {
                            return new SensorCase(registry, plugin, body);
                          });
  }
}

}  // namespace surfscout::conformance
