// The poisson surface analyzer, loaded as the run loop loads it: holes in a
// plane and a missing face of a box become P_surf, the downsampling grid is
// the one asked for, and surfaces whose normals cancel on that grid are
// reported. The generic contract is checked by the conformance suite.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <vector>

#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/surface_analyzer.hpp"

namespace surfscout {
namespace {

using testing::HasSubstr;

constexpr double kModelVoxel_m = 0.03125;
constexpr double kSpacing_m = 0.03;
// Off the round numbers so that nothing lines up with the downsampling grid.
const Vec3 kOffset_W(0.213, -0.117, 0.071);

class PoissonAnalyzerTest : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    // libgomp (through Open3D) is loaded with the plugin and reads this then.
    setenv("OMP_WAIT_POLICY", "PASSIVE", 0);
    host_ = new PluginHost;
    const auto path = std::filesystem::path(SURFSCOUT_PLUGIN_DIR) / "libsurfscout_poisson.so";
    if (!host_->loadLibrary(path)) {
      FAIL() << path << ": " << host_->errors().back().reason;
    }
  }

  /// The analyzer with its defaults, `downsample_factor` overridden when > 0.
  static std::unique_ptr<SurfaceAnalyzer> make(long long downsample_factor = 0) {
    PluginChoice choice =
        defaultChoice(host_->registry(), SurfaceAnalyzer::kInterfaceName, "poisson");
    if (downsample_factor > 0) {
      auto params = std::make_shared<ParamSet>(*choice.params);
      params->values.at("downsample_factor") = downsample_factor;
      choice.params = params;
    }
    auto analyzer = host_->registry().create<SurfaceAnalyzer>(choice);
    analyzer->setup();
    return analyzer;
  }

  // Never deleted: plugin libraries stay loaded for the whole process.
  static PluginHost* host_;
};

PluginHost* PoissonAnalyzerTest::host_ = nullptr;

/// Points kSpacing_m apart on the square [-half, half]^2 of the plane through
/// `origin_W` spanned by u and v, normal u x v, except where `skip` says.
template <class Skip>
void addSquare(std::vector<SurfacePoint>& points, const Vec3& origin_W, const Vec3& u,
               const Vec3& v, double half_m, Skip skip) {
  const int n = static_cast<int>(std::floor(2 * half_m / kSpacing_m + 1e-9));
  const Vec3 normal = u.cross(v).normalized();
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const double a = -half_m + i * kSpacing_m, b = -half_m + j * kSpacing_m;
      if (!skip(a, b)) points.push_back({origin_W + a * u + b * v, normal, 1.0});
    }
  }
}

TEST_F(PoissonAnalyzerTest, HoleInAPlaneHasZeroConfidence) {
  // An 8 x 8 m plane z = const with a 2 x 2 m hole in its middle.
  std::vector<SurfacePoint> points;
  addSquare(points, kOffset_W, Vec3::UnitX(), Vec3::UnitY(), 4.0,
            [](double a, double b) { return std::abs(a) < 1 && std::abs(b) < 1; });
  const Aabb region_W{kOffset_W - Vec3(5, 5, 2), kOffset_W + Vec3(5, 5, 2)};
  const SurfaceAnalysis analysis = make()->analyze(points, region_W, kModelVoxel_m);
  ASSERT_EQ(analysis.status, SurfaceAnalysis::Status::kOk) << analysis.message;

  // conf_radius_m is 0.25 m: samples more than that inside the hole see no point.
  std::size_t in_hole = 0, on_plane = 0;
  for (const SurfacePoint& sample : analysis.tentative) {
    const Vec3 local = sample.p_W - kOffset_W;
    const double inside = std::max(std::abs(local.x()), std::abs(local.y()));
    if (inside < 0.7) {
      ++in_hole;
      EXPECT_NEAR(local.z(), 0.0, 0.1) << "the hole is filled flat";
      EXPECT_EQ(sample.confidence, 0.0) << local.transpose();
    } else if (inside > 1.3 && inside < 3.5) {
      ++on_plane;
      EXPECT_EQ(sample.confidence, 1.0) << local.transpose();
      EXPECT_GT(sample.normal_W.z(), 0.9) << "normals agree with the points'";
    }
  }
  // 1.4 x 1.4 m of the hole and 45 m^2 of plane at one sample per 0.2 x 0.2 m.
  EXPECT_GT(in_hole, 35u);
  EXPECT_GT(on_plane, 900u);
  // Beyond the plane's edges the surface goes on for crop_margin_m: unobserved too.
  std::size_t low_in_hole = 0;
  for (const SurfacePoint& sample : analysis.low_confidence) {
    const Vec3 local = sample.p_W - kOffset_W;
    const double inside = std::max(std::abs(local.x()), std::abs(local.y()));
    EXPECT_FALSE(inside > 1.3 && inside < 3.5)
        << "a sample of the observed plane at " << local.transpose() << " is in P_surf";
    if (inside < 0.7) ++low_in_hole;
  }
  EXPECT_EQ(low_in_hole, in_hole);
}

TEST_F(PoissonAnalyzerTest, UnobservedFaceOfABoxIsLowConfidence) {
  // A 3 m cube with outward normals; its +x face was never observed.
  constexpr double kHalf = 1.5;
  const auto none = [](double, double) { return false; };
  std::vector<SurfacePoint> points;
  const Vec3 x = Vec3::UnitX(), y = Vec3::UnitY(), z = Vec3::UnitZ();
  addSquare(points, kOffset_W - kHalf * x, z, y, kHalf, none);
  addSquare(points, kOffset_W + kHalf * y, z, x, kHalf, none);
  addSquare(points, kOffset_W - kHalf * y, x, z, kHalf, none);
  addSquare(points, kOffset_W + kHalf * z, x, y, kHalf, none);
  addSquare(points, kOffset_W - kHalf * z, y, x, kHalf, none);
  const Aabb region_W{kOffset_W - Vec3::Constant(3), kOffset_W + Vec3::Constant(3)};
  const SurfaceAnalysis analysis = make()->analyze(points, region_W, kModelVoxel_m);
  ASSERT_EQ(analysis.status, SurfaceAnalysis::Status::kOk) << analysis.message;

  // Poisson closes the open face with a dome standing out of it; its samples
  // more than conf_radius_m (0.25 m) from the observed faces see no point.
  std::size_t on_missing = 0, on_seen = 0;
  for (const SurfacePoint& sample : analysis.tentative) {
    const Vec3 local = sample.p_W - kOffset_W;
    if (local.x() > kHalf - 0.3 && std::abs(local.y()) < kHalf - 0.3 &&
        std::abs(local.z()) < kHalf - 0.3) {
      ++on_missing;
      EXPECT_LT(sample.confidence, 0.4) << local.transpose();
      EXPECT_GT(sample.normal_W.x(), 0.0) << "the filled face points out of the box";
    } else if (local.x() < kHalf - 0.3) {
      ++on_seen;
      EXPECT_EQ(sample.confidence, 1.0) << local.transpose();
    }
  }
  // The missing face's inner 2.4 x 2.4 m hold about 144 samples.
  EXPECT_GT(on_missing, 100u) << "the unobserved face is not closed";
  EXPECT_GT(on_seen, 800u);
  for (const SurfacePoint& sample : analysis.low_confidence) {
    EXPECT_GT(sample.p_W.x() - kOffset_W.x(), kHalf - 0.3)
        << "a sample of an observed face is in P_surf";
  }
}

TEST_F(PoissonAnalyzerTest, DownsamplingGridIsFactorTimesModelVoxel) {
  // The number of points the reconstruction ran on is the number of occupied
  // cells of the factor x 0.03125 m grid: on an L x L plane between (L/v)^2
  // and (L/v + 2)^2 (partial cells at the edges).
  constexpr double kHalf = 2.0;
  std::vector<SurfacePoint> points;
  addSquare(points, kOffset_W, Vec3::UnitX(), Vec3::UnitY(), kHalf,
            [](double, double) { return false; });
  const Aabb region_W{kOffset_W - Vec3(5, 5, 2), kOffset_W + Vec3(5, 5, 2)};
  for (const long long factor : {3, 8}) {
    const SurfaceAnalysis analysis = make(factor)->analyze(points, region_W, kModelVoxel_m);
    ASSERT_EQ(analysis.status, SurfaceAnalysis::Status::kOk) << analysis.message;
    const double cells = 2 * kHalf / (static_cast<double>(factor) * kModelVoxel_m);
    EXPECT_GE(static_cast<double>(analysis.reconstruction_points), cells * cells)
        << "factor " << factor;
    EXPECT_LE(static_cast<double>(analysis.reconstruction_points), (cells + 2) * (cells + 2))
        << "factor " << factor;
  }
}

TEST_F(PoissonAnalyzerTest, NormalsCancellingOnTheGridAreReported) {
  // A sheet 1 cm thick seen from both sides: every 0.125 m cell holds as many
  // points facing up as down.
  std::vector<SurfacePoint> points;
  for (const double side : {-1.0, 1.0}) {
    for (int i = 0; i < 60; ++i) {
      for (int j = 0; j < 60; ++j) {
        points.push_back({kOffset_W + Vec3(i * kSpacing_m, j * kSpacing_m, 0.005 * side),
                          side * Vec3::UnitZ(), 1.0});
      }
    }
  }
  const Aabb region_W{kOffset_W - Vec3::Constant(1), kOffset_W + Vec3::Constant(3)};
  const SurfaceAnalysis analysis = make()->analyze(points, region_W, kModelVoxel_m);
  EXPECT_EQ(analysis.status, SurfaceAnalysis::Status::kFailed);
  EXPECT_THAT(analysis.message, HasSubstr("cancel"));
  EXPECT_TRUE(analysis.tentative.empty());
}

TEST_F(PoissonAnalyzerTest, NonPositiveModelVoxelIsReported) {
  std::vector<SurfacePoint> points;
  addSquare(points, kOffset_W, Vec3::UnitX(), Vec3::UnitY(), 1.0,
            [](double, double) { return false; });
  const Aabb region_W{kOffset_W - Vec3::Constant(2), kOffset_W + Vec3::Constant(2)};
  const SurfaceAnalysis analysis = make()->analyze(points, region_W, 0.0);
  EXPECT_EQ(analysis.status, SurfaceAnalysis::Status::kFailed);
  EXPECT_THAT(analysis.message, HasSubstr("model_voxel_m"));
}

}  // namespace
}  // namespace surfscout
