// What a configuration sees (visibility.hpp), the greedy clusters of
// low-confidence points (clustering.hpp) and the dual sampling of their cover
// regions (dual_sampling.hpp), on the hand-made worlds of toolkit_fixtures.hpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "clustering.hpp"
#include "dual_sampling.hpp"
#include "toolkit_fixtures.hpp"
#include "visibility.hpp"

namespace surfscout {
namespace {

using toolkit_testing::fireflyCamera;
using toolkit_testing::inCamera;
using toolkit_testing::Room;
using toolkit_testing::WallFace;

// ---------------------------------------------------------------- visibility

TEST(YawCentering, TurnsTheOpticalAxisTowardsTheTarget) {
  const SensorModel sensor = fireflyCamera();
  const Vec3 p_W(1, 2, 3);
  const Vec3 target_W(4, 6, 4);
  const auto yaw = yawCentering(p_W, target_W, sensor);
  ASSERT_TRUE(yaw);
  EXPECT_NEAR(*yaw, std::atan2(4.0, 3.0), 1e-12);
  const Vec3 p_C = inCamera(Pose4{p_W, *yaw}, sensor, target_W);
  EXPECT_NEAR(p_C.x(), 0, 1e-12);
  EXPECT_GT(p_C.z(), 0);
}

TEST(YawCentering, AccountsForASidewaysMount) {
  SensorModel sensor = fireflyCamera();
  sensor.T_B_C.translation() = Vec3(0.1, 0.4, 0);
  const Vec3 p_W(0, 0, 1);
  const Vec3 target_W(-2, 3, 0);
  const auto yaw = yawCentering(p_W, target_W, sensor);
  ASSERT_TRUE(yaw);
  const Vec3 p_C = inCamera(Pose4{p_W, *yaw}, sensor, target_W);
  EXPECT_NEAR(p_C.x(), 0, 1e-9);
  EXPECT_GT(p_C.z(), 0);
}

TEST(YawCentering, NoYawForATargetStraightAboveOrWithinTheMount) {
  const SensorModel sensor = fireflyCamera();
  EXPECT_FALSE(yawCentering(Vec3(1, 1, 1), Vec3(1, 1, 5), sensor));
  EXPECT_FALSE(yawCentering(Vec3(0, 0, 0), Vec3(0.1, 0, 0), sensor));
}

TEST_F(Room, LineOfSightIsBlockedOnlyByOccupiedCells) {
  const Vec3 from(1.05, 3.05, 1.05);
  const Vec3 to(4.05, 3.05, 1.05);
  EXPECT_TRUE(lineOfSightFree(map_, from, to));
  map_.setState(to, CellState::kOccupied);  // the target's own cell
  EXPECT_TRUE(lineOfSightFree(map_, from, to));
  map_.setState(Vec3(2.5, 3.05, 1.05), CellState::kUnknown);
  EXPECT_TRUE(lineOfSightFree(map_, from, to));
  map_.setState(Vec3(2.5, 3.05, 1.05), CellState::kOccupied);
  EXPECT_FALSE(lineOfSightFree(map_, from, to));
}

TEST_F(Room, TentativePointsInKnownFreeSpaceAreTheOnesOffTheStructure) {
  buildWall(false);  // its west face at x = 5.7, on a cell boundary
  const Vec3 west = -Vec3::UnitX();
  // On the face, in the free cell beside it: the wall is half a cell behind.
  EXPECT_FALSE(inKnownFreeSpace({Vec3(5.69, 3.05, 1.05), west, 0.0}, map_));
  EXPECT_FALSE(inKnownFreeSpace({Vec3(5.75, 3.05, 1.05), west, 0.0}, map_));
  // A bulge 0.4 m out in the free room, facing either way.
  EXPECT_TRUE(inKnownFreeSpace({Vec3(5.3, 3.05, 1.05), west, 0.0}, map_));
  EXPECT_TRUE(inKnownFreeSpace({Vec3(5.3, 3.05, 1.05), -west, 0.0}, map_));
  // A hole filled in unknown space may be a surface never seen yet.
  map_.fill(Aabb{Vec3(2.1, 2.1, 0.3), Vec3(3.0, 3.0, 1.2)}, CellState::kUnknown);
  EXPECT_FALSE(inKnownFreeSpace({Vec3(2.55, 2.55, 0.75), west, 0.0}, map_));
  EXPECT_FALSE(inKnownFreeSpace({Vec3(3.05, 2.55, 0.75), -west, 0.0}, map_));  // unknown behind
}

// ------------------------------------------------------- 1. greedy clusters

std::vector<SurfacePoint> patch(const Vec3& center_W, const Vec3& normal_W, double spacing_m) {
  std::vector<SurfacePoint> points;
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j) {
      points.push_back({center_W + Vec3(i * spacing_m, j * spacing_m, 0), normal_W, 0.1});
    }
  }
  return points;
}

TEST(ClusterSurfacePoints, SeparatesByDistanceAndNormalAndDropsTinyClusters) {
  const Vec3 tilted20(std::sin(degToRad(20)), 0, std::cos(degToRad(20)));
  const Vec3 tilted60(-std::sin(degToRad(60)), 0, std::cos(degToRad(60)));
  std::vector<SurfacePoint> points = patch(Vec3(0, 0, 0), Vec3::UnitZ(), 0.2);            // 0-8
  for (SurfacePoint& p : patch(Vec3(0.05, 0.05, 0), tilted20, 0.2)) points.push_back(p);  // 9-17
  for (SurfacePoint& p : patch(Vec3(0, 0, 0.1), tilted60, 0.2)) points.push_back(p);      // 18-26
  for (SurfacePoint& p : patch(Vec3(5, 0, 0), Vec3::UnitX(), 0.2)) points.push_back(p);   // 27-35
  points.push_back({Vec3(10, 10, 10), Vec3::UnitZ(), 0.0});                               // 36

  for (std::uint64_t seed : {1, 2, 3, 4, 5}) {
    Rng rng(seed);
    auto clusters = clusterSurfacePoints(points, ClusteringOptions{1.0, 30.0, 2}, rng);
    ASSERT_EQ(clusters.size(), 3u) << "seed " << seed;
    std::sort(clusters.begin(), clusters.end(),
              [](const auto& a, const auto& b) { return a.members.front() < b.members.front(); });
    std::vector<int> first18(18);
    for (int i = 0; i < 18; ++i) first18[i] = i;
    EXPECT_EQ(clusters[0].members, first18);
    EXPECT_EQ(clusters[1].members.front(), 18);
    EXPECT_EQ(clusters[1].members.size(), 9u);
    EXPECT_EQ(clusters[2].members.front(), 27);
    EXPECT_EQ(clusters[2].members.size(), 9u);

    EXPECT_TRUE(clusters[0].p_W.isApprox(Vec3(0.025, 0.025, 0), 1e-12));
    EXPECT_TRUE(clusters[0].normal_W.isApprox((Vec3::UnitZ() + tilted20).normalized(), 1e-12));
    EXPECT_TRUE(clusters[1].p_W.isApprox(Vec3(0, 0, 0.1), 1e-12));
    EXPECT_TRUE(clusters[1].normal_W.isApprox(tilted60, 1e-12));
    EXPECT_TRUE(clusters[2].p_W.isApprox(Vec3(5, 0, 0), 1e-12));
    EXPECT_TRUE(clusters[2].normal_W.isApprox(Vec3::UnitX(), 1e-12));
  }
}

TEST(ClusterSurfacePoints, AbsorbsAroundTheSeedOnlyNotTransitively) {
  // A chain 3 m long with 0.6 m steps: one transitive cluster would span it all.
  std::vector<SurfacePoint> chain;
  for (int i = 0; i < 6; ++i) chain.push_back({Vec3(0.6 * i, 0, 0), Vec3::UnitZ(), 0.0});
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Rng rng(seed);
    const auto clusters = clusterSurfacePoints(chain, ClusteringOptions{1.0, 30.0, 1}, rng);
    ASSERT_GE(clusters.size(), 2u);
    std::size_t total = 0;
    for (const SurfaceCluster& c : clusters) {
      total += c.members.size();
      EXPECT_LE(c.members.size(), 3u);
      EXPECT_LE(chain[c.members.back()].p_W.x() - chain[c.members.front()].p_W.x(), 2.0 + 1e-9);
    }
    EXPECT_EQ(total, chain.size());  // every point in exactly one cluster
  }
}

TEST(ClusterSurfacePoints, NeighboursAcrossHashCellsAndNegativeCoordinates) {
  const std::vector<SurfacePoint> points{{Vec3(-0.01, -0.01, -0.01), Vec3::UnitZ(), 0.0},
                                         {Vec3(0.01, 0.01, 0.01), Vec3::UnitZ(), 0.0},
                                         {Vec3(-0.9, 0.3, 0.2), Vec3::UnitZ(), 0.0}};
  Rng rng(7);
  const auto clusters = clusterSurfacePoints(points, ClusteringOptions{1.0, 30.0, 1}, rng);
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0].members, (std::vector<int>{0, 1, 2}));
}

TEST(ClusterSurfacePoints, SameSeedSameClusters) {
  std::vector<SurfacePoint> points;
  Rng layout(11);
  for (int i = 0; i < 300; ++i) {
    const Vec3 n = Vec3::Unit(static_cast<Eigen::Index>(layout.index(3)));
    points.push_back(
        {Vec3(layout.uniform(0, 5), layout.uniform(0, 5), layout.uniform(0, 2)), n, 0});
  }
  Rng a(3);
  Rng b(3);
  const auto first = clusterSurfacePoints(points, ClusteringOptions{}, a);
  const auto second = clusterSurfacePoints(points, ClusteringOptions{}, b);
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t k = 0; k < first.size(); ++k) {
    EXPECT_EQ(first[k].members, second[k].members);
    EXPECT_GE(first[k].members.size(), 5u);
  }
}

TEST(ClusterSurfacePoints, RejectsOptionsOutOfRange) {
  Rng rng(1);
  EXPECT_THROW(clusterSurfacePoints({}, ClusteringOptions{0.0, 30.0, 5}, rng),
               std::invalid_argument);
  EXPECT_THROW(clusterSurfacePoints({}, ClusteringOptions{1.0, 0.0, 5}, rng),
               std::invalid_argument);
  EXPECT_THROW(clusterSurfacePoints({}, ClusteringOptions{1.0, 30.0, 0}, rng),
               std::invalid_argument);
}

// ---------------------------------------------------------- 2. dual sampling

TEST_F(WallFace, SamplesSeeTheClusterFromInsideTheCoverRegion) {
  const auto samples = sample(box_);
  EXPECT_EQ(samples.size(), 10u);
  expectValid(samples, box_);
}

TEST_F(WallFace, OccludedViewsAreRejected) {
  // A screen 2.85 m in front of the wall hides much of the cone.
  map_.fill(Aabb{Vec3(9.0, 8.5, 2.0), Vec3(9.3, 11.5, 8.0)}, CellState::kOccupied);
  for (std::uint64_t seed : {1, 2, 3}) {
    const auto samples = sample(box_, seed);
    EXPECT_FALSE(samples.empty());
    expectValid(samples, box_);
    for (const Pose4& q : samples) {
      const Vec3 camera_W = (q.transform() * sensor_.T_B_C).translation();
      EXPECT_TRUE(lineOfSightFree(map_, camera_W, cluster_.p_W));
    }
  }
}

TEST_F(WallFace, NothingOutsideTheSearchRegionOrTheDetourBound) {
  // Every view is within 8 m of the wall, so x >= 4 m.
  EXPECT_TRUE(sample(Aabb{Vec3(0, 0, 0), Vec3(3, 20, 10)}).empty());
  q_goal_ = q_curr_;  // no detour allowed at all
  EXPECT_TRUE(sample(box_).empty());
}

TEST_F(WallFace, CoverViewAcceptsTheSamplesAndNothingTheyAvoid) {
  const auto samples = sample(box_);
  ASSERT_FALSE(samples.empty());
  const DualSamplingOptions options;
  for (const Pose4& q : samples) {
    const auto view =
        coverView(q.p_W, cluster_, options, map_, checker_, sensor_, q_curr_, q_goal_, box_);
    ASSERT_TRUE(view);
    EXPECT_EQ(view->yaw_rad, q.yaw_rad);
  }
  const Vec3 in_front(9, 10, 5);
  EXPECT_TRUE(
      coverView(in_front, cluster_, options, map_, checker_, sensor_, q_curr_, q_goal_, box_));
  // Behind the wall, outside the search region, beyond the range.
  EXPECT_FALSE(coverView(Vec3(14, 10, 5), cluster_, options, map_, checker_, sensor_, q_curr_,
                         q_goal_, box_));
  EXPECT_FALSE(coverView(in_front, cluster_, options, map_, checker_, sensor_, q_curr_, q_goal_,
                         Aabb{Vec3(0, 0, 0), Vec3(8, 20, 10)}));
  EXPECT_FALSE(coverView(Vec3(3.5, 10, 5), cluster_, options, map_, checker_, sensor_, q_curr_,
                         q_goal_, box_));
  // At 76 deg incidence, with ends far apart so the detour bound allows it.
  const Pose4 q_a{Vec3(11, 2, 5), 0.0};
  const Pose4 q_b{Vec3(11, 18, 5), 0.0};
  EXPECT_TRUE(
      coverView(Vec3(11, 8.5, 5), cluster_, options, map_, checker_, sensor_, q_a, q_b, box_));
  EXPECT_FALSE(
      coverView(Vec3(11, 6, 5), cluster_, options, map_, checker_, sensor_, q_a, q_b, box_));
}

TEST_F(WallFace, ViewsKeepTheirMinimumDistance) {
  DualSamplingOptions options;
  options.min_view_distance_m = 5.0;
  const auto samples = sample(box_, 1, options);
  ASSERT_FALSE(samples.empty());
  expectValid(samples, box_);
  for (const Pose4& q : samples) EXPECT_GE((q.p_W - cluster_.p_W).norm(), 5.0);
  // The defaults draw nearer views too, so the bound is what keeps them out.
  const auto near = sample(box_, 1);
  EXPECT_TRUE(std::any_of(near.begin(), near.end(),
                          [&](const Pose4& q) { return (q.p_W - cluster_.p_W).norm() < 5.0; }));
  const Vec3 in_front(9, 10, 5);  // 3 m from the cluster
  EXPECT_FALSE(
      coverView(in_front, cluster_, options, map_, checker_, sensor_, q_curr_, q_goal_, box_));
  options.min_view_distance_m = -1;
  EXPECT_THROW(sample(box_, 1, options), std::invalid_argument);
}

TEST_F(WallFace, SameSeedSameSamples) {
  const auto a = sample(box_, 9);
  const auto b = sample(box_, 9);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].p_W, b[k].p_W);
    EXPECT_EQ(a[k].yaw_rad, b[k].yaw_rad);
  }
}

}  // namespace
}  // namespace surfscout
