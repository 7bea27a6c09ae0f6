// The surface_frontier analyzer, loaded as the run loop loads it: a hole in a
// plane is closed, the open side of a box is continued from its rims, a
// closed box has no frontier (its edges are convex, not gaps), and a gap
// wider than twice fill_distance_m is continued from its sides but not
// closed. The generic contract is checked by the conformance suite.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <vector>

#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/surface_analyzer.hpp"

namespace surfscout {
namespace {

constexpr double kModelVoxel_m = 0.03125;
constexpr double kSpacing_m = 0.03;
// Off the round numbers so that nothing lines up with the grid.
const Vec3 kOffset_W(0.213, -0.117, 0.071);

class SurfaceFrontierTest : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    host_ = new PluginHost;
    const auto path =
        std::filesystem::path(SURFSCOUT_PLUGIN_DIR) / "libsurfscout_surface_frontier.so";
    if (!host_->loadLibrary(path)) FAIL() << path << ": " << host_->errors().back().reason;
  }

  static SurfaceAnalysis analyze(const std::vector<SurfacePoint>& points, const Aabb& region_W) {
    auto analyzer = host_->registry().create<SurfaceAnalyzer>(
        defaultChoice(host_->registry(), SurfaceAnalyzer::kInterfaceName, "surface_frontier"));
    analyzer->setup();
    return analyzer->analyze(points, region_W, kModelVoxel_m);
  }

  // Never deleted: plugin libraries stay loaded for the whole process.
  static PluginHost* host_;
};

PluginHost* SurfaceFrontierTest::host_ = nullptr;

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

/// A cube of side 2 half_m centred on kOffset_W, outward normals, without the
/// faces `open` names (+x = 0, -x, +y, -y, +z, -z).
std::vector<SurfacePoint> cube(double half_m, std::vector<int> open) {
  const auto none = [](double, double) { return false; };
  const Vec3 x = Vec3::UnitX(), y = Vec3::UnitY(), z = Vec3::UnitZ();
  const Vec3 centres[] = {x, -x, y, -y, z, -z};
  const std::pair<Vec3, Vec3> spans[] = {{y, z}, {z, y}, {z, x}, {x, z}, {x, y}, {y, x}};
  std::vector<SurfacePoint> points;
  for (int face = 0; face < 6; ++face) {
    if (std::find(open.begin(), open.end(), face) != open.end()) continue;
    addSquare(points, kOffset_W + half_m * centres[face], spans[face].first, spans[face].second,
              half_m, none);
  }
  return points;
}

TEST_F(SurfaceFrontierTest, AHoleInAPlaneIsClosedAndUnobserved) {
  // A 6 x 6 m plane with a 2 x 2 m hole; the region ends at the plane's edge,
  // so only the hole is a gap to continue into.
  std::vector<SurfacePoint> points;
  addSquare(points, kOffset_W, Vec3::UnitX(), Vec3::UnitY(), 3.0,
            [](double a, double b) { return std::abs(a) < 1 && std::abs(b) < 1; });
  const Aabb region_W{kOffset_W - Vec3(3, 3, 1), kOffset_W + Vec3(3, 3, 1)};
  const SurfaceAnalysis analysis = analyze(points, region_W);
  ASSERT_EQ(analysis.status, SurfaceAnalysis::Status::kOk) << analysis.message;
  std::size_t in_hole = 0;
  for (const SurfacePoint& sample : analysis.tentative) {
    const Vec3 local = sample.p_W - kOffset_W;
    const double inside = std::max(std::abs(local.x()), std::abs(local.y()));
    EXPECT_NEAR(local.z(), 0.0, 0.05) << "the plane is continued flat";
    EXPECT_GT(sample.normal_W.z(), 0.99);
    if (inside < 0.7) {
      ++in_hole;
      EXPECT_EQ(sample.confidence, 0.0) << local.transpose();
    }
  }
  // The hole's middle 1.4 x 1.4 m holds about 31 cells of 0.25 m.
  EXPECT_GT(in_hole, 20u) << "the hole is not closed";
  for (const SurfacePoint& sample : analysis.low_confidence) {
    const Vec3 local = sample.p_W - kOffset_W;
    EXPECT_LT(std::max(std::abs(local.x()), std::abs(local.y())), 1.2)
        << "P_surf outside the hole at " << local.transpose();
  }
}

TEST_F(SurfaceFrontierTest, AClosedBoxHasNoFrontier) {
  const SurfaceAnalysis analysis =
      analyze(cube(1.5, {}), Aabb{kOffset_W - Vec3::Constant(3), kOffset_W + Vec3::Constant(3)});
  ASSERT_EQ(analysis.status, SurfaceAnalysis::Status::kOk) << analysis.message;
  EXPECT_TRUE(analysis.low_confidence.empty())
      << analysis.low_confidence.size() << " P_surf samples, the first at "
      << analysis.low_confidence.front().p_W.transpose() << "; " << analysis.message;
}

TEST_F(SurfaceFrontierTest, TheOpenSideOfABoxIsContinuedFromItsRims) {
  // The +x face was never seen: the four faces around it go on past their
  // rims, and that continuation is all of P_surf.
  const SurfaceAnalysis analysis =
      analyze(cube(1.5, {0}), Aabb{kOffset_W - Vec3::Constant(4), kOffset_W + Vec3::Constant(4)});
  ASSERT_EQ(analysis.status, SurfaceAnalysis::Status::kOk) << analysis.message;
  ASSERT_FALSE(analysis.low_confidence.empty());
  for (const SurfacePoint& sample : analysis.low_confidence) {
    const double x = sample.p_W.x() - kOffset_W.x();
    EXPECT_GT(x, 1.2) << "P_surf away from the open side at " << sample.p_W.transpose();
    EXPECT_LT(x, 1.5 + 1.5 + 0.01) << "continued beyond fill_distance_m";
  }
}

TEST_F(SurfaceFrontierTest, AGapWiderThanTwiceTheFillDistanceStaysOpen) {
  // Two 4 x 4 m plates 4 m apart in one plane: each is continued 1.5 m
  // towards the other, leaving 1 m between the continuations unsampled.
  std::vector<SurfacePoint> points;
  for (const double side : {-4.0, 4.0})
    addSquare(points, kOffset_W + Vec3(side, 0, 0), Vec3::UnitX(), Vec3::UnitY(), 2.0,
              [](double, double) { return false; });
  const Aabb region_W{kOffset_W - Vec3(6, 2, 1), kOffset_W + Vec3(6, 2, 1)};
  const SurfaceAnalysis analysis = analyze(points, region_W);
  ASSERT_EQ(analysis.status, SurfaceAnalysis::Status::kOk) << analysis.message;
  std::size_t continued = 0;
  for (const SurfacePoint& sample : analysis.tentative) {
    const double x = std::abs(sample.p_W.x() - kOffset_W.x());
    EXPECT_FALSE(x < 0.4) << "sample in the middle of the gap at " << sample.p_W.transpose();
    if (x < 1.9) ++continued;
  }
  EXPECT_GT(continued, 0u);
}

TEST_F(SurfaceFrontierTest, PointsWithoutANormalOrAConfidenceAreLeftOut) {
  std::vector<SurfacePoint> points;
  addSquare(points, kOffset_W, Vec3::UnitX(), Vec3::UnitY(), 2.0,
            [](double, double) { return false; });
  const Aabb region_W{kOffset_W - Vec3(2, 2, 1), kOffset_W + Vec3(2, 2, 1)};
  const SurfaceAnalysis clean = analyze(points, region_W);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 100; ++k) {
    points.push_back({kOffset_W + Vec3(0.01 * k, 0, 0), Vec3(nan, 0, 1), 1.0});
    points.push_back({kOffset_W + Vec3(0, 0.01 * k, 0), Vec3::UnitZ(), nan});
  }
  const SurfaceAnalysis dirty = analyze(points, region_W);
  ASSERT_EQ(dirty.status, SurfaceAnalysis::Status::kOk) << dirty.message;
  ASSERT_EQ(dirty.tentative.size(), clean.tentative.size());
  for (std::size_t k = 0; k < clean.tentative.size(); ++k) {
    EXPECT_EQ(dirty.tentative[k].p_W, clean.tentative[k].p_W);
    EXPECT_EQ(dirty.tentative[k].confidence, clean.tentative[k].confidence);
  }
}

}  // namespace
}  // namespace surfscout
