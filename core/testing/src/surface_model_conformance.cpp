// Conformance suite for SurfaceModel plugins. Every case builds the plugin with
// its default parameters and feeds it depth frames rendered analytically (one
// ray-plane intersection per pixel): a 160x120 camera with the sensor's
// 90 x 60 degree field of view at kOrigin_W looking along +x of W, at a plane
// tilted 30 degrees about z whose nearest point is kPlaneDistance_m ahead.
// Tolerances are half a voxel: the plugin's `voxel_size_m` when it declares
// one, else the paper's 0.03125 m (Table I). When the plugin declares
// `max_weight` (w_max), confidences must be exactly min(k, w_max) / w_max
// after k identical frames; otherwise they must rise from one frame to two
// and stay in [0, 1]. surfaceAreaM2() must match the plane's area in view
// (the sum of the pixels' footprints) within 10 %.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "surfscout/sdk/interfaces/surface_model.hpp"
#include "surfscout/sdk/lifecycle.hpp"
#include "surfscout/sdk/plugin_defaults.hpp"
#include "surfscout/sdk/ply.hpp"
#include "surfscout/testing/suites.hpp"

namespace surfscout::conformance {
namespace {

// Off the round numbers so that the plane does not line up with a voxel grid
// anchored at the origin.
const Vec3 kOrigin_W(0.113, -0.071, 0.047);
constexpr double kPlaneDistance_m = 2.5;
constexpr double kPlaneTilt_rad = std::numbers::pi / 6;
constexpr int kWidth = 160;
constexpr int kHeight = 120;
constexpr double kMinRange_m = 0.3;
constexpr double kMaxRange_m = 8.0;
constexpr double kPaperVoxel_m = 0.03125;

/// Holds everything the camera sees.
Aabb modelBox() { return Aabb{Vec3(-10, -10, -6), Vec3(10, 10, 6)}; }

/// Unit normal of the plane, facing the camera.
Vec3 planeNormal() { return -Vec3(std::cos(kPlaneTilt_rad), std::sin(kPlaneTilt_rad), 0); }

/// Signed distance of p_W to the plane, positive on the camera's side.
double planeDistance(const Vec3& p_W) {
  return planeNormal().dot(p_W - kOrigin_W) + kPlaneDistance_m;
}

/// Camera optical axes (z forward, x right, y down) for a camera facing +x of W.
Eigen::Matrix3d forwardRotation() {
  Eigen::Matrix3d R_W_C;
  R_W_C << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return R_W_C;
}

DepthImage emptyFrame() {
  DepthImage image;
  image.intrinsics = CameraIntrinsics{kWidth,
                                      kHeight,
                                      0.5 * kWidth / std::tan(std::numbers::pi / 4),
                                      0.5 * kHeight / std::tan(std::numbers::pi / 6),
                                      0.5 * (kWidth - 1),
                                      0.5 * (kHeight - 1)};
  image.min_range_m = kMinRange_m;
  image.max_range_m = kMaxRange_m;
  image.T_W_C = Transform::Identity();
  image.T_W_C.linear() = forwardRotation();
  image.T_W_C.translation() = kOrigin_W;
  image.depth_m.assign(static_cast<std::size_t>(kWidth * kHeight), DepthImage::kNoReturn);
  return image;
}

/// The plane seen through every pixel (ray_C has unit z, so the ray parameter
/// is the depth).
DepthImage planeFrame() {
  DepthImage image = emptyFrame();
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const Vec3 d_W = image.T_W_C.linear() * image.rayAtUnitDepth(u, v);
      const double depth = -planeDistance(kOrigin_W) / planeNormal().dot(d_W);
      if (depth >= kMinRange_m && depth <= kMaxRange_m) {
        image.depth_m[static_cast<std::size_t>(v * kWidth + u)] = static_cast<float>(depth);
      }
    }
  }
  return image;
}

std::optional<double> declaredDouble(const Registry& registry, const std::string& plugin,
                                     const std::string& name) {
  const PluginChoice choice = defaultChoice(registry, SurfaceModel::kInterfaceName, plugin);
  const auto it = choice.params->values.find(name);
  if (it == choice.params->values.end()) return std::nullopt;
  if (const double* value = std::get_if<double>(&it->second)) return *value;
  if (const long long* value = std::get_if<long long>(&it->second)) {
    return static_cast<double>(*value);
  }
  return std::nullopt;
}

double halfVoxel(const Registry& registry, const std::string& plugin) {
  return 0.5 * declaredDouble(registry, plugin, "voxel_size_m").value_or(kPaperVoxel_m);
}

std::unique_ptr<SurfaceModel> create(const Registry& registry, const std::string& plugin) {
  return registry.create<SurfaceModel>(
      defaultChoice(registry, SurfaceModel::kInterfaceName, plugin));
}

std::unique_ptr<SurfaceModel> createSetUp(const Registry& registry, const std::string& plugin,
                                          const Aabb& box_W = modelBox()) {
  auto model = create(registry, plugin);
  model->setup(box_W);
  return model;
}

/// Enough points to cover the part of the plane in view at one per voxel face,
/// with a generous allowance for the frustum's border.
std::size_t minimumPoints(double half_voxel_m) {
  const double far_m = kPlaneDistance_m / std::cos(kPlaneTilt_rad);  // about the view's extent
  const double area_m2 = 0.25 * (2 * far_m) * (2 * far_m * std::tan(std::numbers::pi / 6));
  return static_cast<std::size_t>(area_m2 / std::pow(2 * half_voxel_m, 2));
}

void pointsLieOnThePlane(const Registry& registry, const std::string& plugin) {
  auto model = createSetUp(registry, plugin);
  model->integrate(planeFrame());
  const std::vector<SurfacePoint> points = model->extract(modelBox());
  const double half_voxel = halfVoxel(registry, plugin);
  ASSERT_GE(points.size(), minimumPoints(half_voxel));
  double sum_sq = 0;
  std::size_t facing_away = 0, off_by_30_degrees = 0;
  for (const SurfacePoint& point : points) {
    sum_sq += std::pow(planeDistance(point.p_W), 2);
    EXPECT_NEAR(point.normal_W.norm(), 1.0, 1e-6) << "normal at " << point.p_W.transpose();
    const double cosine = point.normal_W.dot(planeNormal());
    if (cosine <= 0) ++facing_away;
    if (cosine < std::cos(std::numbers::pi / 6)) ++off_by_30_degrees;
  }
  const double rmse = std::sqrt(sum_sq / static_cast<double>(points.size()));
  EXPECT_LT(rmse, half_voxel) << "RMS distance of " << points.size() << " points to the plane";
  EXPECT_EQ(facing_away, 0u) << "normals pointing away from the camera's side of the plane";
  // Where the view ends, a model sees only one side of a voxel's neighbourhood.
  EXPECT_LT(off_by_30_degrees, points.size() / 100)
      << "normals more than 30 degrees off the plane's normal";
}

void confidenceCountsObservations(const Registry& registry, const std::string& plugin) {
  auto model = createSetUp(registry, plugin);
  const std::optional<double> w_max = declaredDouble(registry, plugin, "max_weight");
  const DepthImage frame = planeFrame();
  double previous_median = -1;
  const int frames = w_max ? static_cast<int>(std::min(*w_max, 50.0)) + 2 : 3;
  for (int k = 1; k <= frames; ++k) {
    model->integrate(frame);
    std::vector<SurfacePoint> points = model->extract(modelBox());
    ASSERT_FALSE(points.empty()) << "after " << k << " frames";
    for (const SurfacePoint& point : points) {
      ASSERT_GE(point.confidence, 0.0) << "after " << k << " frames at " << point.p_W.transpose();
      ASSERT_LE(point.confidence, 1.0) << "after " << k << " frames at " << point.p_W.transpose();
      if (w_max) {
        ASSERT_NEAR(point.confidence, std::min(k, static_cast<int>(*w_max)) / *w_max, 1e-5)
            << "after " << k << " identical frames with max_weight " << *w_max << ", at "
            << point.p_W.transpose();
      }
    }
    std::nth_element(
        points.begin(), points.begin() + points.size() / 2, points.end(),
        [](const SurfacePoint& a, const SurfacePoint& b) { return a.confidence < b.confidence; });
    const double median = points[points.size() / 2].confidence;
    if (k == 2) {
      EXPECT_GT(median, previous_median) << "median confidence from one frame to two";
    }
    previous_median = median;
  }
}

bool samePoints(const std::vector<SurfacePoint>& a, const std::vector<SurfacePoint>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].p_W != b[i].p_W || a[i].normal_W != b[i].normal_W ||
        a[i].confidence != b[i].confidence) {
      return false;
    }
  }
  return true;
}

void extractIsIdempotent(const Registry& registry, const std::string& plugin) {
  auto model = createSetUp(registry, plugin);
  model->integrate(planeFrame());
  const std::vector<SurfacePoint> first = model->extract(modelBox());
  const std::vector<SurfacePoint> second = model->extract(modelBox());
  ASSERT_FALSE(first.empty());
  EXPECT_TRUE(samePoints(first, second)) << "two extract() calls in a row differ";
}

void extractStaysInTheRegion(const Registry& registry, const std::string& plugin) {
  auto model = createSetUp(registry, plugin);
  model->integrate(planeFrame());
  const std::vector<SurfacePoint> all = model->extract(modelBox());
  // The upper half of the view's right half.
  const Aabb region_W{Vec3(0, -10, kOrigin_W.z()), Vec3(10, kOrigin_W.y(), 10)};
  const std::vector<SurfacePoint> inside = model->extract(region_W);
  ASSERT_FALSE(inside.empty());
  for (const SurfacePoint& point : inside) {
    EXPECT_TRUE(region_W.contains(point.p_W)) << "point at " << point.p_W.transpose();
  }
  const auto expected = std::count_if(all.begin(), all.end(), [&](const SurfacePoint& point) {
    return region_W.contains(point.p_W);
  });
  EXPECT_EQ(static_cast<std::ptrdiff_t>(inside.size()), expected)
      << "extract(region) should hold exactly the model's points inside the region";
  EXPECT_LT(inside.size(), all.size());
  EXPECT_TRUE(model->extract(Aabb{Vec3(20, 20, 20), Vec3(21, 21, 21)}).empty())
      << "a region with no surface";
}

void nothingOutsideTheBox(const Registry& registry, const std::string& plugin) {
  // The plane crosses this box's +y face: only its part inside may appear.
  const Aabb box_W{Vec3(0, -10, -6), Vec3(10, kOrigin_W.y(), 6)};
  auto model = createSetUp(registry, plugin, box_W);
  model->integrate(planeFrame());
  const std::vector<SurfacePoint> points = model->extract(modelBox());
  ASSERT_FALSE(points.empty());
  for (const SurfacePoint& point : points) {
    EXPECT_TRUE(box_W.contains(point.p_W)) << "point at " << point.p_W.transpose();
  }
}

/// The area of the plane the frame sees: per pixel of ray r = (x, y, 1) at
/// depth z, a footprint of z^2 / (fx fy |n . r|).
double planeAreaInView(const DepthImage& frame) {
  const Vec3 n_C = frame.T_W_C.linear().transpose() * planeNormal();
  double area_m2 = 0;
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const double z = frame.depth_m[static_cast<std::size_t>(v * kWidth + u)];
      if (!(z > 0)) continue;
      area_m2 += z * z /
                 (frame.intrinsics.fx * frame.intrinsics.fy *
                  std::abs(n_C.dot(frame.rayAtUnitDepth(u, v))));
    }
  }
  return area_m2;
}

void areaIsThePlaneInView(const Registry& registry, const std::string& plugin) {
  auto model = createSetUp(registry, plugin);
  EXPECT_EQ(model->surfaceAreaM2(), 0.0) << "before any frame";
  model->integrate(emptyFrame());
  EXPECT_EQ(model->surfaceAreaM2(), 0.0) << "after a frame without returns";
  // Within 4 m the plane is seen at less than 55 degrees from its normal:
  // grazing views leave gaps between rays that no model is asked to fill.
  DepthImage frame = planeFrame();
  for (float& depth : frame.depth_m) {
    if (depth > 4.0f) depth = DepthImage::kNoReturn;
  }
  model->integrate(frame);
  const double expected_m2 = planeAreaInView(frame);
  const double first_m2 = model->surfaceAreaM2();
  EXPECT_NEAR(first_m2, expected_m2, 0.1 * expected_m2) << "after one frame of the plane";
  EXPECT_EQ(model->surfaceAreaM2(), first_m2) << "asked twice";
  model->integrate(frame);
  EXPECT_NEAR(model->surfaceAreaM2(), first_m2, 0.01 * first_m2)
      << "the same frame again adds confidence, not area";
  model->reset();
  EXPECT_EQ(model->surfaceAreaM2(), 0.0) << "after reset()";
}

void noReturnsAddNoSurface(const Registry& registry, const std::string& plugin) {
  auto model = createSetUp(registry, plugin);
  model->integrate(emptyFrame());
  EXPECT_TRUE(model->extract(modelBox()).empty());
}

void resetEmptiesTheModel(const Registry& registry, const std::string& plugin) {
  auto model = createSetUp(registry, plugin);
  model->integrate(planeFrame());
  const std::vector<SurfacePoint> before = model->extract(modelBox());
  ASSERT_FALSE(before.empty());
  model->reset();
  EXPECT_TRUE(model->extract(modelBox()).empty());
  model->integrate(planeFrame());
  EXPECT_TRUE(samePoints(before, model->extract(modelBox())))
      << "the first frame after reset() should give what it gave a fresh model";
}

void callsBeforeSetupThrow(const Registry& registry, const std::string& plugin) {
  auto model = create(registry, plugin);
  const auto path = std::filesystem::path(testing::TempDir()) / "never_written_surface.ply";
  std::filesystem::remove(path);
  EXPECT_THROW(model->integrate(planeFrame()), LifecycleError);
  EXPECT_THROW(model->extract(modelBox()), LifecycleError);
  EXPECT_THROW(model->surfaceAreaM2(), LifecycleError);
  EXPECT_THROW(model->save(path), LifecycleError);
  EXPECT_THROW(model->reset(), LifecycleError);
  EXPECT_FALSE(std::filesystem::exists(path));

  model->setup(modelBox());
  EXPECT_THROW(model->setup(modelBox()), LifecycleError) << "a second setup()";
}

void saveWritesAReadablePly(const Registry& registry, const std::string& plugin) {
  auto model = createSetUp(registry, plugin);
  model->integrate(planeFrame());
  const std::vector<SurfacePoint> points = model->extract(modelBox());
  const auto path =
      std::filesystem::path(testing::TempDir()) / ("surface_model_" + plugin + ".ply");
  std::filesystem::remove(path);
  model->save(path);
  const std::vector<SurfacePoint> read = readSurfacePly(path);
  ASSERT_EQ(read.size(), points.size());
  for (std::size_t i = 0; i < read.size(); i += std::max<std::size_t>(1, read.size() / 100)) {
    EXPECT_LT((read[i].p_W - points[i].p_W).norm(), 1e-5) << "point " << i;
  }
  std::filesystem::remove(path);
}

using Body = void (*)(const Registry&, const std::string&);

class SurfaceModelCase : public testing::Test {
 public:
  SurfaceModelCase(const Registry& registry, std::string plugin, Body body)
      : registry_(registry), plugin_(std::move(plugin)), body_(body) {}
  void TestBody() override { body_(registry_, plugin_); }

 private:
  const Registry& registry_;  // not owned; outlives the test run
  std::string plugin_;
  Body body_;
};

}  // namespace

void registerSurfaceModelSuite(const Registry& registry, const PluginInfo& info) {
  const std::string suite = "SurfaceModelConformance/" + info.name;
  const std::pair<const char*, Body> cases[] = {
      {"PointsLieOnThePlane", &pointsLieOnThePlane},
      {"ConfidenceCountsObservations", &confidenceCountsObservations},
      {"ExtractIsIdempotent", &extractIsIdempotent},
      {"ExtractStaysInTheRegion", &extractStaysInTheRegion},
      {"NothingOutsideTheBox", &nothingOutsideTheBox},
      {"NoReturnsAddNoSurface", &noReturnsAddNoSurface},
      {"AreaIsThePlaneInView", &areaIsThePlaneInView},
      {"ResetEmptiesTheModel", &resetEmptiesTheModel},
      {"CallsBeforeSetupThrow", &callsBeforeSetupThrow},
      {"SaveWritesAReadablePly", &saveWritesAReadablePly},
  };
  for (const auto& [test, body] : cases) {
    testing::RegisterTest(suite.c_str(), test, nullptr, nullptr, __FILE__, __LINE__,
                          [&registry, plugin = info.name, body = body]() -> SurfaceModelCase* {
                            return new SurfaceModelCase(registry, plugin, body);
                          });
  }
}

}  // namespace surfscout::conformance
