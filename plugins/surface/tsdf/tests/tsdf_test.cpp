// What the tsdf plugin adds to the SurfaceModel contract (that part is the
// conformance suite's), checked against analytic ground truth: a sphere and a
// box seen from known poses, weights that count observations exactly, free
// space carving an outdated surface away, thread-count independence, its
// parameter rules and the optional mesh.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/surface_model.hpp"
#include "surfscout/sdk/memory_budget.hpp"
#include "surfscout/sdk/ply.hpp"

namespace surfscout {
namespace {

using testing::HasSubstr;

constexpr double kVoxel_m = 0.03125;  // the default
const Aabb kBox_W{Vec3(-6, -6, -4), Vec3(6, 6, 4)};

/// Ray parameter of the first hit of o + t d with the scene (t > 0), or inf.
using Scene = std::function<double(const Vec3& o_W, const Vec3& d_W)>;

class TsdfTest : public testing::Test {
 protected:
  void SetUp() override {
    const auto library = std::filesystem::path(SURFSCOUT_PLUGIN_DIR) / "libsurfscout_tsdf.so";
    ASSERT_TRUE(host_.loadLibrary(library))
        << library << ": " << (host_.errors().empty() ? "" : host_.errors().front().reason);
  }

  /// The default parameters with the given ones replaced.
  std::unique_ptr<SurfaceModel> create(
      const std::vector<std::pair<std::string, ParamValue>>& set = {}) {
    PluginChoice choice = defaultChoice(host_.registry(), SurfaceModel::kInterfaceName, "tsdf");
    auto params = std::make_shared<ParamSet>(*choice.params);
    for (const auto& [name, value] : set) params->values.at(name) = value;
    choice.params = params;
    return host_.registry().create<SurfaceModel>(choice);
  }

  std::unique_ptr<SurfaceModel> createSetUp(
      const std::vector<std::pair<std::string, ParamValue>>& set = {}) {
    auto model = create(set);
    model->setup(kBox_W);
    return model;
  }

  PluginHost host_;
};

/// A camera at p_W looking at target_W, z up in W (C: x right, y down, z forward),
/// 90 x 60 degrees, rendering `scene`.
DepthImage render(const Scene& scene, const Vec3& p_W, const Vec3& target_W, int width = 160,
                  int height = 120) {
  DepthImage image;
  image.intrinsics = CameraIntrinsics{width,
                                      height,
                                      0.5 * width / std::tan(std::numbers::pi / 4),
                                      0.5 * height / std::tan(std::numbers::pi / 6),
                                      0.5 * (width - 1),
                                      0.5 * (height - 1)};
  image.min_range_m = 0.3;
  image.max_range_m = 8.0;
  const Vec3 forward = (target_W - p_W).normalized();
  const Vec3 right = forward.cross(Vec3::UnitZ()).normalized();
  image.T_W_C.linear().col(0) = right;
  image.T_W_C.linear().col(1) = forward.cross(right);
  image.T_W_C.linear().col(2) = forward;
  image.T_W_C.translation() = p_W;
  image.depth_m.assign(static_cast<std::size_t>(width * height), DepthImage::kNoReturn);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      // ray_C has unit z, so the ray parameter is the depth.
      const double depth = scene(p_W, image.T_W_C.linear() * image.rayAtUnitDepth(u, v));
      if (depth >= image.min_range_m && depth <= image.max_range_m) {
        image.depth_m[static_cast<std::size_t>(v * width + u)] = static_cast<float>(depth);
      }
    }
  }
  return image;
}

const Vec3 kSphereCenter_W(0.31, 0.17, -0.09);
constexpr double kSphereRadius_m = 0.8;

double hitSphere(const Vec3& o, const Vec3& d) {
  const Vec3 oc = o - kSphereCenter_W;
  const double a = d.squaredNorm(), b = oc.dot(d),
               c = oc.squaredNorm() - kSphereRadius_m * kSphereRadius_m;
  const double disc = b * b - a * c;
  if (disc < 0) return kInf;
  const double t = (-b - std::sqrt(disc)) / a;
  return t > 0 ? t : kInf;
}

const Aabb kCuboid_W{Vec3(-0.52, -0.37, -0.33), Vec3(0.49, 0.41, 0.28)};

double hitCuboid(const Vec3& o, const Vec3& d) {
  double t_near = 0, t_far = kInf;
  for (int a = 0; a < 3; ++a) {
    const double t1 = (kCuboid_W.min[a] - o[a]) / d[a];
    const double t2 = (kCuboid_W.max[a] - o[a]) / d[a];
    t_near = std::max(t_near, std::min(t1, t2));
    t_far = std::min(t_far, std::max(t1, t2));
  }
  return t_near <= t_far ? t_near : kInf;
}

/// Distance of p to the cuboid's surface, and the outward normal of its nearest face.
double cuboidDistance(const Vec3& p, Vec3* face_normal = nullptr) {
  const Vec3 outside = (p - kCuboid_W.max).cwiseMax(kCuboid_W.min - p).cwiseMax(0.0);
  double best = kInf;
  for (int a = 0; a < 3; ++a) {
    for (int side = 0; side < 2; ++side) {
      const double plane = side ? kCuboid_W.max[a] : kCuboid_W.min[a];
      const double distance = std::abs(p[a] - plane);
      if (distance < best) {
        best = distance;
        if (face_normal) *face_normal = Vec3::Unit(a) * (side ? 1.0 : -1.0);
      }
    }
  }
  return outside.norm() > 0 ? std::max(best, outside.norm()) : best;
}

/// Six views from around and above, 2.5 m from the centre.
std::vector<DepthImage> viewsAround(const Scene& scene, const Vec3& center_W) {
  std::vector<DepthImage> frames;
  for (int k = 0; k < 6; ++k) {
    const double yaw = k * std::numbers::pi / 3 + 0.1;
    const double elevation = (k % 2 ? 0.5 : -0.3);
    const Vec3 p_W =
        center_W + 2.5 * Vec3(std::cos(yaw) * std::cos(elevation),
                              std::sin(yaw) * std::cos(elevation), std::sin(elevation));
    frames.push_back(render(scene, p_W, center_W));
  }
  return frames;
}

double rms(const std::vector<double>& errors) {
  double sum = 0;
  for (double e : errors) sum += e * e;
  return std::sqrt(sum / static_cast<double>(errors.size()));
}

TEST_F(TsdfTest, SphereZeroCrossingsLieOnTheSphere) {
  auto model = createSetUp();
  for (const DepthImage& frame : viewsAround(&hitSphere, kSphereCenter_W)) model->integrate(frame);
  const std::vector<SurfacePoint> points = model->extract(kBox_W);
  // One point per voxel face of the sphere, at least, where seen.
  ASSERT_GT(points.size(),
            4 * std::numbers::pi * kSphereRadius_m * kSphereRadius_m / (kVoxel_m * kVoxel_m) / 2);
  std::vector<double> errors;
  std::size_t inward = 0, off_by_30_degrees = 0;
  for (const SurfacePoint& point : points) {
    const Vec3 radial = point.p_W - kSphereCenter_W;
    errors.push_back(radial.norm() - kSphereRadius_m);
    const double cosine = point.normal_W.dot(radial.normalized());
    if (cosine <= 0) ++inward;
    if (cosine < std::cos(std::numbers::pi / 6)) ++off_by_30_degrees;
  }
  EXPECT_LT(rms(errors), 0.5 * kVoxel_m);
  EXPECT_EQ(inward, 0u) << "normals pointing into the sphere";
  // Where the views graze the sphere only part of a point's neighbourhood is seen.
  EXPECT_LT(off_by_30_degrees, points.size() / 100) << "normals more than 30 degrees off";
}

double areaFromScratch(const std::vector<SurfacePoint>& points) {
  double area_m2 = 0;
  for (const SurfacePoint& p : points) area_m2 += kVoxel_m * kVoxel_m / p.normal_W.lpNorm<1>();
  return area_m2;
}

TEST_F(TsdfTest, AreaKeptFrameByFrameEqualsACountFromScratch) {
  // surfaceAreaM2() recounts only the blocks frames changed; asked between
  // frames and at the end, it must equal a count over every point, and the
  // sphere seen all round must come out near its true area.
  auto model = createSetUp();
  const std::vector<DepthImage> frames = viewsAround(&hitSphere, kSphereCenter_W);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    model->integrate(frames[i]);
    if (i % 2 == 0) {
      EXPECT_NEAR(model->surfaceAreaM2(), areaFromScratch(model->extract(kBox_W)), 1e-9)
          << "after frame " << i;
    }
  }
  const double area_m2 = model->surfaceAreaM2();
  EXPECT_NEAR(area_m2, areaFromScratch(model->extract(kBox_W)), 1e-9);
  const double sphere_m2 = 4 * std::numbers::pi * kSphereRadius_m * kSphereRadius_m;
  EXPECT_GT(area_m2, 0.8 * sphere_m2) << "six views see most of the sphere";
  EXPECT_LT(area_m2, 1.05 * sphere_m2);
}

TEST_F(TsdfTest, CuboidSeenFromKnownPosesIsReconstructedOnItsFaces) {
  auto model = createSetUp();
  for (const DepthImage& frame : viewsAround(&hitCuboid, kCuboid_W.center())) {
    model->integrate(frame);
  }
  const std::vector<SurfacePoint> points = model->extract(kBox_W);
  ASSERT_GT(points.size(), 1000u);
  std::vector<double> errors;
  std::size_t face_points = 0, misoriented = 0;
  for (const SurfacePoint& point : points) {
    Vec3 face_normal = Vec3::Zero();
    errors.push_back(cuboidDistance(point.p_W, &face_normal));
    // Away from the edges a face's normal is exact; the corners round off.
    const Vec3 inset = (point.p_W - kCuboid_W.center()).cwiseAbs() -
                       (0.5 * kCuboid_W.size() - Vec3::Constant(3 * kVoxel_m));
    if ((inset.array() > 0).count() == 1) {
      ++face_points;
      if (point.normal_W.dot(face_normal) < std::cos(std::numbers::pi / 12)) ++misoriented;
    }
  }
  EXPECT_LT(rms(errors), 0.5 * kVoxel_m);
  EXPECT_GT(face_points, points.size() / 2);
  EXPECT_EQ(misoriented, 0u) << "face points whose normal is more than 15 degrees off";
}

/// A wall facing the camera at `distance_m` along +x from the origin.
Scene wallAt(double distance_m) {
  return [distance_m](const Vec3& o, const Vec3& d) {
    const double t = (distance_m - o.x()) / d.x();
    return t > 0 ? t : kInf;
  };
}

TEST_F(TsdfTest, WeightsCountObservationsUpToMaxWeight) {
  auto model = createSetUp({{"max_weight", 3.0}});
  const DepthImage frame = render(wallAt(2.0), Vec3(0.013, 0.021, 0.017), Vec3(5, 0.3, 0.2));
  for (int k = 1; k <= 5; ++k) {
    model->integrate(frame);
    const std::vector<SurfacePoint> points = model->extract(kBox_W);
    ASSERT_FALSE(points.empty());
    for (const SurfacePoint& point : points) {
      ASSERT_DOUBLE_EQ(point.confidence, std::min(k, 3) / 3.0) << "after " << k << " frames";
    }
  }
}

TEST_F(TsdfTest, FreeSpaceCarvesAnOutdatedSurfaceAway) {
  auto model = createSetUp();
  const Vec3 camera_W(0.013, 0.021, 0.017), target_W(5, 0.3, 0.2);
  model->integrate(render(wallAt(2.0), camera_W, target_W));
  // The wall moved back by more than the truncation: the ray now passes where it was.
  for (int k = 0; k < 2; ++k) model->integrate(render(wallAt(2.3), camera_W, target_W));
  const std::vector<SurfacePoint> points = model->extract(kBox_W);
  ASSERT_FALSE(points.empty());
  for (const SurfacePoint& point : points) {
    ASSERT_NEAR(point.p_W.x(), 2.3, 0.5 * kVoxel_m) << "a point of the old wall survived";
  }
}

TEST_F(TsdfTest, PixelsBeyondTheIntegrationRangeAreIgnored) {
  const DepthImage frame = render(wallAt(3.0), Vec3(0.013, 0.021, 0.017), Vec3(5, 0.0, 0.0));
  auto near_only = createSetUp({{"max_integration_range_m", 2.5}});
  near_only->integrate(frame);
  EXPECT_TRUE(near_only->extract(kBox_W).empty());
  auto model = createSetUp();
  model->integrate(frame);
  EXPECT_FALSE(model->extract(kBox_W).empty());
}

TEST_F(TsdfTest, OneAndTwoThreadsGiveIdenticalOutput) {
  auto one = createSetUp({{"threads", 1LL}});
  auto two = createSetUp({{"threads", 2LL}});
  for (const DepthImage& frame : viewsAround(&hitSphere, kSphereCenter_W)) {
    one->integrate(frame);
    two->integrate(frame);
  }
  const std::vector<SurfacePoint> a = one->extract(kBox_W);
  const std::vector<SurfacePoint> b = two->extract(kBox_W);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].p_W, b[i].p_W) << "point " << i;
    ASSERT_EQ(a[i].normal_W, b[i].normal_W) << "point " << i;
    ASSERT_EQ(a[i].confidence, b[i].confidence) << "point " << i;
  }
}

// Voxels of a millimetre inside the documented range would fill the memory
// as the camera sweeps the structure: refused at setup, naming the key.
TEST_F(TsdfTest, ABandBeyondTheMemoryBudgetIsRefusedAtSetup) {
  auto model =
      create({{"voxel_size_m", 0.001}, {"truncation_m", 0.004}, {"truncation_behind_m", 0.002}});
  try {
    model->setup(Aabb{Vec3(-50, -50, 0), Vec3(50, 50, 20)});
    FAIL() << "expected MemoryBudgetError";
  } catch (const MemoryBudgetError& e) {
    EXPECT_THAT(e.what(), HasSubstr(".voxel_size_m = 0.001 would need about"));
    EXPECT_THAT(e.what(), HasSubstr("more than the memory budget"));
  }
  EXPECT_NO_THROW(createSetUp());  // the defaults on the test's box
}

TEST_F(TsdfTest, TruncationBelowTwoVoxelsIsRejectedWithContext) {
  try {
    create({{"truncation_m", 0.05}});
    FAIL() << "expected ParamError";
  } catch (const ParamError& e) {
    EXPECT_THAT(e.what(), HasSubstr("truncation_m = 0.05"));
    EXPECT_THAT(e.what(), HasSubstr("2 x voxel_size_m (0.0625)"));
  }
}

TEST_F(TsdfTest, BehindBandOutsideOneVoxelToTheTruncationIsRejectedWithContext) {
  for (const auto& [behind, written] : {std::pair{0.02, "0.02"}, std::pair{0.2, "0.2"}}) {
    try {
      create({{"truncation_behind_m", behind}});
      FAIL() << "expected ParamError for " << behind;
    } catch (const ParamError& e) {
      EXPECT_THAT(e.what(), HasSubstr(std::string("truncation_behind_m = ") + written + ":"));
      EXPECT_THAT(e.what(), HasSubstr("[voxel_size_m, truncation_m] = [0.03125, 0.125]"));
    }
  }
}

TEST_F(TsdfTest, BoxWithoutAVoxelCentreIsRejected) {
  auto model = create();
  EXPECT_THROW(model->setup(Aabb{Vec3(0.001, 0, 0), Vec3(0.002, 1, 1)}), std::invalid_argument);
}

TEST_F(TsdfTest, FrameWithTheWrongPixelCountIsRejected) {
  auto model = createSetUp();
  DepthImage frame = render(wallAt(2.0), Vec3::Zero(), Vec3(5, 0, 0));
  frame.depth_m.pop_back();
  EXPECT_THROW(model->integrate(frame), std::invalid_argument);
}

TEST_F(TsdfTest, SaveMeshWritesAColouredMeshOnTheSurface) {
  const auto dir = std::filesystem::path(testing::TempDir()) / "tsdf_test_mesh";
  std::filesystem::create_directories(dir);
  std::filesystem::remove(dir / "surface_mesh.ply");

  auto plain = createSetUp();
  plain->integrate(render(&hitSphere, kSphereCenter_W + Vec3(2.5, 0, 0), kSphereCenter_W));
  plain->save(dir / "surface.ply");
  EXPECT_FALSE(std::filesystem::exists(dir / "surface_mesh.ply")) << "save_mesh is off by default";

  auto model = createSetUp({{"save_mesh", true}});
  for (const DepthImage& frame : viewsAround(&hitSphere, kSphereCenter_W)) model->integrate(frame);
  model->save(dir / "surface.ply");
  ASSERT_TRUE(std::filesystem::exists(dir / "surface_mesh.ply"));
  const std::vector<SurfacePoint> vertices = readSurfacePly(dir / "surface_mesh.ply");
  ASSERT_GT(vertices.size(), 1000u);
  std::vector<double> errors;
  for (const SurfacePoint& vertex : vertices) {
    errors.push_back((vertex.p_W - kSphereCenter_W).norm() - kSphereRadius_m);
  }
  EXPECT_LT(rms(errors), 0.5 * kVoxel_m);

  std::ifstream in(dir / "surface_mesh.ply", std::ios::binary);
  std::string header, line;
  while (std::getline(in, line) && line != "end_header") header += line + "\n";
  EXPECT_THAT(header, HasSubstr("property uchar red"));
  EXPECT_THAT(header, HasSubstr("property list uchar int vertex_indices"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace surfscout
