// The inspection-path building blocks (surfscout/inspection.hpp) on small
// hand-made worlds with known answers: a dense GridMap double, a ball-shaped
// robot checked against it, and the tour solver plugins loaded as the run
// loop loads them.
#include "inspection.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>

#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/testing/grid_map_double.hpp"

namespace surfscout {
namespace {

using conformance::GridMap;

constexpr double kPi = std::numbers::pi;
constexpr double kBudgetS = 5.0;

double deg(double d) { return d * kPi / 180.0; }

/// A ball of radius_m probed at its centre and 26 points on its surface:
/// free when none is occupied (nor unknown when unknown blocks).
class BallChecker final : public CollisionChecker {
 public:
  explicit BallChecker(const VolumetricMap& map, double radius_m = 0.3)
      : map_(map), radius_m_(radius_m) {}

  void setup(const RobotModel&, const VolumetricMap&) override {}
  bool isFree(const Pose4& q, UnknownPolicy unknown) const override {
    ++free_calls;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          Vec3 offset(dx, dy, dz);
          if (offset.norm() > 0) offset = offset.normalized() * radius_m_;
          const CellState s = map_.state(q.p_W + offset);
          if (s == CellState::kOccupied) return false;
          if (s == CellState::kUnknown && unknown == UnknownPolicy::kBlocked) return false;
        }
      }
    }
    return true;
  }
  bool isSegmentFree(const Pose4& a, const Pose4& b, UnknownPolicy unknown) const override {
    ++segment_calls;
    const double length = (b.p_W - a.p_W).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(length / 0.05)));
    for (int i = 0; i <= steps; ++i) {
      if (!isFree(Pose4{a.p_W + (b.p_W - a.p_W) * (static_cast<double>(i) / steps), a.yaw_rad},
                  unknown)) {
        return false;
      }
    }
    return true;
  }

  mutable int free_calls = 0;
  mutable int segment_calls = 0;

 private:
  const VolumetricMap& map_;
  double radius_m_;
};

/// The Firefly's camera: 90 x 60 deg, 0.3-8 m, 0.15 m ahead and 0.05 m below
/// the body origin, looking along body x.
SensorModel fireflyCamera() {
  SensorModel sensor;
  sensor.fov_horizontal_rad = deg(90);
  sensor.fov_vertical_rad = deg(60);
  sensor.min_range_m = 0.3;
  sensor.max_range_m = 8.0;
  Eigen::Matrix3d R_B_C;
  R_B_C.col(0) = -Vec3::UnitY();  // image right
  R_B_C.col(1) = -Vec3::UnitZ();  // image down
  R_B_C.col(2) = Vec3::UnitX();   // optical axis
  sensor.T_B_C.linear() = R_B_C;
  sensor.T_B_C.translation() = Vec3(0.15, 0, -0.05);
  return sensor;
}

Vec3 inCamera(const Pose4& q, const SensorModel& sensor, const Vec3& p_W) {
  return (q.transform() * sensor.T_B_C).inverse() * p_W;
}

double length(const std::vector<Pose4>& path) {
  double total = 0;
  for (std::size_t k = 1; k < path.size(); ++k) total += (path[k].p_W - path[k - 1].p_W).norm();
  return total;
}

/// Tour solver plugin `name` with its defaults, from the build's plugin folder.
std::unique_ptr<TourSolver> loadSolver(PluginHost& host, const std::string& name) {
  for (const char* library : {"libsurfscout_two_opt.so", "libsurfscout_gtsp_two_opt.so",
                              "libsurfscout_nlopt_refined.so"}) {
    const auto path = std::filesystem::path(SURFSCOUT_PLUGIN_DIR) / library;
    if (!host.loadLibrary(path)) {
      ADD_FAILURE() << path << ": " << host.errors().back().reason;
      return nullptr;
    }
  }
  auto solver = host.registry().create<TourSolver>(
      defaultChoice(host.registry(), TourSolver::kInterfaceName, name));
  solver->setup(Rng(1));
  return solver;
}

/// A known-free box, 12 x 6 x 3 m at 0.3 m.
class Room : public testing::Test {
 protected:
  Room() : map_(0.3), checker_(map_) {
    map_.setup(box_);
    map_.fill(box_, CellState::kFree);
  }

  std::unique_ptr<TourSolver> solver(const std::string& name) { return loadSolver(host_, name); }

  /// Occupied slab x in [5.7, 6.3] across the room, with a door 1.2 m wide
  /// from y = door_y_m, z in [0.6, 2.4] unless closed.
  void buildWall(bool with_door, double door_y_m = 2.4) {
    map_.fill(Aabb{Vec3(5.7, 0, 0), Vec3(6.3, 6, 3)}, CellState::kOccupied);
    if (with_door) {
      map_.fill(Aabb{Vec3(5.7, door_y_m, 0.6), Vec3(6.3, door_y_m + 1.2, 2.4)}, CellState::kFree);
    }
  }

  Aabb box_{Vec3(0, 0, 0), Vec3(12, 6, 3)};
  GridMap map_;
  BallChecker checker_;
  SensorModel sensor_ = fireflyCamera();
  PluginHost host_;
};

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
  const Vec3 tilted20(std::sin(deg(20)), 0, std::cos(deg(20)));
  const Vec3 tilted60(-std::sin(deg(60)), 0, std::cos(deg(60)));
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

/// A free 20 x 20 x 10 m box with an occupied wall at x in [12, 12.6]; the
/// cluster sits on its face, normal -x.
class WallFace : public testing::Test {
 protected:
  WallFace() : map_(0.3), checker_(map_) {
    map_.setup(box_);
    map_.fill(box_, CellState::kFree);
    map_.fill(Aabb{Vec3(12, 0, 0), Vec3(12.6, 20, 10)}, CellState::kOccupied);
    cluster_.p_W = Vec3(12.0, 10.0, 5.0);
    cluster_.normal_W = -Vec3::UnitX();
  }

  std::vector<Pose4> sample(const Aabb& r_search, std::uint64_t seed = 1) {
    Rng rng(seed);
    return sampleCoverRegion(cluster_, DualSamplingOptions{}, map_, checker_, sensor_, q_curr_,
                             q_goal_, r_search, rng);
  }

  void expectValid(const std::vector<Pose4>& samples, const Aabb& r_search) {
    const double direct = (q_goal_.p_W - q_curr_.p_W).norm();
    for (const Pose4& q : samples) {
      EXPECT_TRUE(r_search.contains(q.p_W));
      EXPECT_LE((q.p_W - q_curr_.p_W).norm() + (q_goal_.p_W - q.p_W).norm(), 1.5 * direct + 1e-9);
      EXPECT_TRUE(checker_.isFree(q, UnknownPolicy::kBlocked));
      EXPECT_TRUE(seesPoint(q, cluster_.p_W, sensor_, map_));
      const Vec3 camera_W = (q.transform() * sensor_.T_B_C).translation();
      EXPECT_LT(std::acos((camera_W - cluster_.p_W).normalized().dot(cluster_.normal_W)), deg(60));
      EXPECT_NEAR(inCamera(q, sensor_, cluster_.p_W).x(), 0, 1e-9);  // centred horizontally
    }
  }

  Aabb box_{Vec3(0, 0, 0), Vec3(20, 20, 10)};
  GridMap map_;
  BallChecker checker_;
  SensorModel sensor_ = fireflyCamera();
  SurfaceCluster cluster_;
  Pose4 q_curr_{Vec3(5, 6, 5), 0.0};
  Pose4 q_goal_{Vec3(5, 14, 5), 0.0};
};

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

TEST_F(WallFace, SameSeedSameSamples) {
  const auto a = sample(box_, 9);
  const auto b = sample(box_, 9);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].p_W, b[k].p_W);
    EXPECT_EQ(a[k].yaw_rad, b[k].yaw_rad);
  }
}

/// Five clusters along the wall face between q_curr (5, 2, 5) and q_goal
/// (5, 18, 5), alternately low and high, with their sample sets.
class WallTour : public WallFace {
 protected:
  WallTour() {
    q_curr_ = Pose4{Vec3(5, 2, 5), 0.0};
    q_goal_ = Pose4{Vec3(5, 18, 5), 0.0};
    constraints_.sensor = sensor_;
    constraints_.r_search_W = box_;
    for (int k = 0; k < 5; ++k) {
      SurfaceCluster cluster;
      cluster.p_W = Vec3(12, 4 + 3 * k, k % 2 == 0 ? 4 : 7);
      cluster.normal_W = -Vec3::UnitX();
      Rng rng(k + 1);
      sets_.push_back(sampleCoverRegion(cluster, constraints_.options, map_, checker_, sensor_,
                                        q_curr_, q_goal_, box_, rng));
      constraints_.clusters.push_back(cluster);
    }
  }

  CoverConstraints constraints_;
  std::vector<std::vector<Pose4>> sets_;
  PluginHost host_;
};

TEST_F(WallTour, RefinedViewsShortenTheTourAndStillCoverTheirClusters) {
  auto gtsp = loadSolver(host_, "gtsp_two_opt");
  auto refining = loadSolver(host_, "nlopt_refined");
  ASSERT_TRUE(gtsp && refining);
  PathCost plain_cost(map_, checker_);
  const InspectionTour plain =
      planSurfaceTour(q_curr_, q_goal_, sets_, *gtsp, plain_cost, kBudgetS);
  PathCost refined_cost(map_, checker_);
  const InspectionTour refined =
      planSurfaceTour(q_curr_, q_goal_, sets_, constraints_, *refining, refined_cost, kBudgetS);
  ASSERT_NE(plain.status, TourStatus::kInvalid) << plain.message;
  ASSERT_NE(refined.status, TourStatus::kInvalid) << refined.message;
  EXPECT_EQ(refined.view_sources, plain.view_sources);
  EXPECT_LT(refined.cost_m, 0.95 * plain.cost_m) << refined.message;
  EXPECT_NEAR(length(refined.waypoints), refined.cost_m, 1e-9);
  EXPECT_EQ(refined.waypoints.front().p_W, q_curr_.p_W);
  EXPECT_EQ(refined.waypoints.back().p_W, q_goal_.p_W);
  for (std::size_t k = 1; k < refined.waypoints.size(); ++k) {
    EXPECT_TRUE(checker_.isSegmentFree(refined.waypoints[k - 1], refined.waypoints[k],
                                       UnknownPolicy::kBlocked));
  }
  ASSERT_EQ(refined.views.size(), 5u);
  for (std::size_t k = 0; k < refined.views.size(); ++k) {
    const Pose4& q = refined.views[k];
    const SurfaceCluster& cluster = constraints_.clusters[refined.view_sources[k]];
    const auto view = coverView(q.p_W, cluster, constraints_.options, map_, checker_, sensor_,
                                q_curr_, q_goal_, box_);
    ASSERT_TRUE(view) << "view " << k << " left its cover region";
    EXPECT_EQ(view->yaw_rad, q.yaw_rad);
    EXPECT_TRUE(seesPoint(q, cluster.p_W, sensor_, map_));
  }
}

TEST_F(WallTour, ConstraintsChangeNothingForASolverThatDoesNotRefine) {
  auto gtsp = loadSolver(host_, "gtsp_two_opt");
  ASSERT_TRUE(gtsp);
  PathCost plain_cost(map_, checker_);
  const InspectionTour plain =
      planSurfaceTour(q_curr_, q_goal_, sets_, *gtsp, plain_cost, kBudgetS);
  PathCost constrained_cost(map_, checker_);
  const InspectionTour constrained =
      planSurfaceTour(q_curr_, q_goal_, sets_, constraints_, *gtsp, constrained_cost, kBudgetS);
  ASSERT_NE(constrained.status, TourStatus::kInvalid) << constrained.message;
  EXPECT_EQ(constrained.view_sources, plain.view_sources);
  EXPECT_EQ(constrained.cost_m, plain.cost_m);
  ASSERT_EQ(constrained.views.size(), plain.views.size());
  for (std::size_t k = 0; k < plain.views.size(); ++k) {
    EXPECT_EQ(constrained.views[k].p_W, plain.views[k].p_W);
  }
  constraints_.clusters.pop_back();
  EXPECT_THROW(
      planSurfaceTour(q_curr_, q_goal_, sets_, constraints_, *gtsp, constrained_cost, kBudgetS),
      std::invalid_argument);
}

// ------------------------------------------------------------- path costs

TEST_F(Room, PathCostIsTheStraightLengthWhenFree) {
  PathCost cost(map_, checker_);
  const int a = cost.addNode(Pose4{Vec3(1, 1, 1), 0.3});
  const int b = cost.addNode(Pose4{Vec3(4, 5, 2), -1.0});
  EXPECT_DOUBLE_EQ(cost.cost(a, b), std::sqrt(9.0 + 16.0 + 1.0));
  EXPECT_EQ(cost.path(a, b).size(), 2u);
  EXPECT_EQ(cost.cost(a, a), 0.0);
  EXPECT_THROW(cost.node(2), std::out_of_range);
}

TEST_F(Room, PathCostGoesThroughTheDoor) {
  buildWall(true);
  PathCost cost(map_, checker_);
  const int a = cost.addNode(Pose4{Vec3(3, 1, 1.5), 0.0});
  const int b = cost.addNode(Pose4{Vec3(9, 1, 1.5), 0.5});
  const double c = cost.cost(a, b);
  // The robot centre must pass y in [2.7, 3.3] at the wall: at least the
  // polyline through (6, 2.7), at most a little over the one through the door centre.
  EXPECT_GE(c, 2 * std::hypot(3.0, 1.7) - 1e-9);
  EXPECT_LE(c, 2 * std::hypot(3.0, 2.0) + 0.6);
  const std::vector<Pose4> path = cost.path(a, b);
  ASSERT_GE(path.size(), 3u);
  EXPECT_EQ(path.front().p_W, Vec3(3, 1, 1.5));
  EXPECT_EQ(path.back().p_W, Vec3(9, 1, 1.5));
  EXPECT_EQ(path.back().yaw_rad, 0.5);
  EXPECT_NEAR(length(path), c, 1e-9);
  for (std::size_t k = 1; k < path.size(); ++k) {
    EXPECT_TRUE(checker_.isSegmentFree(path[k - 1], path[k], UnknownPolicy::kBlocked));
  }
}

TEST_F(Room, PathCostWidensTheSearchForLongDetours) {
  buildWall(true, 4.2);  // the robot passes at y in [4.5, 5.1]
  const Pose4 a{Vec3(3, 1, 1.5), 0.0};
  const Pose4 b{Vec3(9, 1, 1.5), 0.0};
  PathCost fixed(map_, checker_, PathCostOptions{2.0, 2.0, 300000});
  EXPECT_EQ(fixed.cost(fixed.addNode(a), fixed.addNode(b)),
            std::numeric_limits<double>::infinity());
  PathCost widening(map_, checker_, PathCostOptions{2.0, 16.0, 300000});
  const int ia = widening.addNode(a);
  const int ib = widening.addNode(b);
  EXPECT_GE(widening.cost(ia, ib), 2 * std::hypot(3.0, 3.5) - 1e-9);
  const auto path = widening.path(ia, ib);
  ASSERT_GE(path.size(), 3u);
  EXPECT_TRUE(
      std::any_of(path.begin(), path.end(), [](const Pose4& q) { return q.p_W.y() > 4.4; }));
}

TEST_F(Room, PathCostIsInfiniteWithoutAPathAndCaches) {
  buildWall(false);
  PathCost cost(map_, checker_);
  const int a = cost.addNode(Pose4{Vec3(3, 1, 1.5), 0.0});
  const int b = cost.addNode(Pose4{Vec3(9, 1, 1.5), 0.0});
  EXPECT_EQ(cost.cost(a, b), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(cost.path(a, b).empty());
  const int free_calls = checker_.free_calls;
  const int segment_calls = checker_.segment_calls;
  EXPECT_EQ(cost.cost(a, b), std::numeric_limits<double>::infinity());
  EXPECT_EQ(checker_.free_calls, free_calls);
  EXPECT_EQ(checker_.segment_calls, segment_calls);
}

// ------------------------------------------------------------------ tours

TEST_F(Room, SurfaceTourTakesOneSamplePerClusterOnTheShortestRoute) {
  auto gtsp = solver("gtsp_two_opt");
  ASSERT_TRUE(gtsp);
  PathCost cost(map_, checker_);
  const Pose4 q_curr{Vec3(1, 3, 1.5), 0.0};
  const Pose4 q_goal{Vec3(11, 3, 1.5), 0.0};
  map_.fill(Aabb{Vec3(9, 0, 0), Vec3(10.5, 1.5, 3)}, CellState::kOccupied);
  const std::vector<std::vector<Pose4>> sets{
      {Pose4{Vec3(7, 5, 1.5), 0.0}, Pose4{Vec3(7, 3, 1.5), 1.0}},
      {Pose4{Vec3(3, 3, 1.5), 2.0}, Pose4{Vec3(3, 1, 1.5), 0.0}},
      {Pose4{Vec3(5, 1, 2.0), 0.0}, Pose4{Vec3(5, 3, 1.5), 3.0}},
      {Pose4{Vec3(9.75, 0.75, 1.5), 0.0}},  // inside the occupied block
  };
  const InspectionTour tour = planSurfaceTour(q_curr, q_goal, sets, *gtsp, cost, kBudgetS);
  ASSERT_NE(tour.status, TourStatus::kInvalid) << tour.message;
  EXPECT_EQ(tour.dropped, (std::vector<int>{3}));
  EXPECT_EQ(tour.view_sources, (std::vector<int>{1, 2, 0}));
  ASSERT_EQ(tour.views.size(), 3u);
  EXPECT_EQ(tour.views[0].yaw_rad, 2.0);
  EXPECT_EQ(tour.views[1].yaw_rad, 3.0);
  EXPECT_EQ(tour.views[2].yaw_rad, 1.0);
  EXPECT_NEAR(tour.cost_m, 10.0, 1e-9);
  ASSERT_EQ(tour.waypoints.size(), 5u);
  EXPECT_EQ(tour.waypoints.front().p_W, q_curr.p_W);
  EXPECT_EQ(tour.waypoints.back().p_W, q_goal.p_W);
}

TEST_F(Room, SurfaceTourReSolvesWhenTheStraightLineLied) {
  // Straight-line costs favour the sample behind the wall (4.1 m against
  // 6.2 m); its true cost goes round through the door at y = 4.8 (> 14 m).
  buildWall(true, 4.2);
  auto gtsp = solver("gtsp_two_opt");
  ASSERT_TRUE(gtsp);
  PathCost cost(map_, checker_);
  const std::vector<std::vector<Pose4>> sets{
      {Pose4{Vec3(7, 1.5, 1.5), 0.0}, Pose4{Vec3(2, 1, 1.5), 0.0}}};
  const InspectionTour tour = planSurfaceTour(
      Pose4{Vec3(5, 1, 1.5), 0.0}, Pose4{Vec3(5, 2, 1.5), 0.0}, sets, *gtsp, cost, kBudgetS);
  ASSERT_NE(tour.status, TourStatus::kInvalid) << tour.message;
  ASSERT_EQ(tour.views.size(), 1u);
  EXPECT_EQ(tour.views[0].p_W, Vec3(2, 1, 1.5));
  EXPECT_NEAR(tour.cost_m, 3.0 + std::hypot(3.0, 1.0), 1e-9);
}

TEST_F(Room, SurfaceTourExpandsDetoursIntoFlyableWaypoints) {
  buildWall(true);
  auto gtsp = solver("gtsp_two_opt");
  ASSERT_TRUE(gtsp);
  PathCost cost(map_, checker_);
  const Pose4 q_curr{Vec3(2, 1, 1.5), 0.0};
  const Pose4 q_goal{Vec3(10, 1, 1.5), 0.0};
  const std::vector<std::vector<Pose4>> sets{{Pose4{Vec3(8, 5, 1.5), 0.0}},
                                             {Pose4{Vec3(4, 5, 1.5), 0.0}}};
  const InspectionTour tour = planSurfaceTour(q_curr, q_goal, sets, *gtsp, cost, kBudgetS);
  ASSERT_NE(tour.status, TourStatus::kInvalid) << tour.message;
  EXPECT_EQ(tour.view_sources, (std::vector<int>{1, 0}));
  EXPECT_GT(tour.waypoints.size(), 4u);  // the leg through the door has corners
  EXPECT_NEAR(length(tour.waypoints), tour.cost_m, 1e-9);
  for (std::size_t k = 1; k < tour.waypoints.size(); ++k) {
    EXPECT_TRUE(
        checker_.isSegmentFree(tour.waypoints[k - 1], tour.waypoints[k], UnknownPolicy::kBlocked));
  }
}

TEST_F(Room, SurfaceTourWithoutSamplesIsTheDirectLegAndUnreachableGoalIsInvalid) {
  auto gtsp = solver("gtsp_two_opt");
  ASSERT_TRUE(gtsp);
  PathCost cost(map_, checker_);
  const InspectionTour direct = planSurfaceTour(Pose4{Vec3(1, 3, 1.5), 0.0},
                                                Pose4{Vec3(4, 3, 1.5), 0.0}, {}, *gtsp, cost, 1.0);
  ASSERT_NE(direct.status, TourStatus::kInvalid) << direct.message;
  EXPECT_EQ(direct.waypoints.size(), 2u);
  EXPECT_NEAR(direct.cost_m, 3.0, 1e-12);

  buildWall(false);
  PathCost walled(map_, checker_);
  const InspectionTour blocked = planSurfaceTour(
      Pose4{Vec3(1, 3, 1.5), 0.0}, Pose4{Vec3(11, 3, 1.5), 0.0}, {}, *gtsp, walled, 1.0);
  EXPECT_EQ(blocked.status, TourStatus::kInvalid);
  EXPECT_TRUE(blocked.waypoints.empty());
  EXPECT_FALSE(blocked.message.empty());
}

TEST_F(Room, OrderViewsWorksWithATspOnlySolver) {
  auto tsp = solver("two_opt");
  ASSERT_TRUE(tsp);
  PathCost cost(map_, checker_);
  const std::vector<Pose4> views{Pose4{Vec3(8, 3, 1.5), 0.0}, Pose4{Vec3(2, 3, 1.5), 0.0},
                                 Pose4{Vec3(6, 3, 1.5), 0.0}, Pose4{Vec3(4, 3, 1.5), 0.0}};
  const InspectionTour tour = orderViews(Pose4{Vec3(1, 3, 1.5), 0.0}, Pose4{Vec3(11, 3, 1.5), 0.0},
                                         views, *tsp, cost, kBudgetS);
  ASSERT_NE(tour.status, TourStatus::kInvalid) << tour.message;
  EXPECT_EQ(tour.view_sources, (std::vector<int>{1, 3, 2, 0}));
  EXPECT_NEAR(tour.cost_m, 10.0, 1e-9);
  EXPECT_TRUE(tour.dropped.empty());
}

// ----------------------------------------------------------- frontier part

TEST_F(Room, FrontiersSeenFromAViewAreDropped) {
  map_.fill(Aabb{Vec3(3.9, 2.7, 1.2), Vec3(4.2, 3.3, 1.8)}, CellState::kOccupied);
  const Pose4 view{Vec3(2, 3, 1.5), 0.0};
  const std::vector<Vec3> frontiers{Vec3(6, 4.5, 1.5), Vec3(6, 3, 1.5), Vec3(1, 3, 1.5)};
  const auto remaining = dropCoveredFrontiers(frontiers, {view}, sensor_, map_);
  ASSERT_EQ(remaining.size(), 2u);
  EXPECT_EQ(remaining[0], Vec3(6, 3, 1.5));  // behind the occupied cell
  EXPECT_EQ(remaining[1], Vec3(1, 3, 1.5));  // behind the camera
  EXPECT_EQ(dropCoveredFrontiers(frontiers, {}, sensor_, map_).size(), 3u);
}

TEST(StreamingSetCover, ChoosesNewCoverageAndMergesRedundantSets) {
  StreamingSetCover cover(4);
  EXPECT_EQ(cover.numUncovered(), 4);
  EXPECT_TRUE(cover.offer({0, 1}));  // offer 0
  EXPECT_FALSE(cover.offer({1}));    // offer 1: nothing new, replaces nobody
  EXPECT_TRUE(cover.offer({2}));     // offer 2
  EXPECT_TRUE(cover.offer({3, 1}));  // offer 3: new 3, takes 1 from offer 0
  EXPECT_EQ(cover.numUncovered(), 0);
  EXPECT_EQ(cover.cover(), (std::vector<int>{0, 2, 3}));
  EXPECT_FALSE(cover.offer({0, 1}));  // empties offer 0 only: no gain
  EXPECT_TRUE(cover.offer({0, 2}));   // offer 5: owns all of offers 0 and 2
  EXPECT_EQ(cover.cover(), (std::vector<int>{3, 5}));
  EXPECT_TRUE(cover.offer({0, 1, 2, 3}));  // offer 6 replaces both
  EXPECT_EQ(cover.cover(), (std::vector<int>{6}));
  EXPECT_TRUE(cover.covered(2));
  EXPECT_THROW(cover.offer({4}), std::out_of_range);
}

TEST_F(Room, PrimalSamplesCoverEveryReachableFrontierNearThePath) {
  const std::vector<Pose4> path{Pose4{Vec3(1, 3, 1.5), 0.0}, Pose4{Vec3(6, 3, 1.5), 0.0},
                                Pose4{Vec3(11, 3, 1.5), 0.0}};
  const std::vector<Vec3> frontiers{Vec3(3, 0.5, 1.5),  Vec3(6, 5.5, 1.5), Vec3(9, 0.5, 1.5),
                                    Vec3(11.5, 3, 2.5), Vec3(0.5, 3, 0.5), Vec3(6, 0.3, 0.3),
                                    Vec3(6, 25, 1.5)};  // out of reach of the whole path
  const PrimalSamplingOptions options;
  Rng rng(5);
  const auto views =
      primalSampleCover(frontiers, path, options, map_, checker_, sensor_, box_, rng);
  EXPECT_GE(views.size(), 1u);
  EXPECT_LE(views.size(), 6u);
  for (const Pose4& q : views) {
    EXPECT_TRUE(box_.contains(q.p_W));
    EXPECT_TRUE(checker_.isFree(q, UnknownPolicy::kBlocked));
    double d = 1e9;
    for (std::size_t k = 1; k < path.size(); ++k) {
      const Vec3 a = path[k - 1].p_W;
      const Vec3 ab = path[k].p_W - a;
      const double t = std::clamp((q.p_W - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      d = std::min(d, (q.p_W - (a + t * ab)).norm());
    }
    EXPECT_LE(d, options.sample_distance_m + 1e-9);
  }
  const auto uncovered = dropCoveredFrontiers(frontiers, views, sensor_, map_);
  ASSERT_EQ(uncovered.size(), 1u);
  EXPECT_EQ(uncovered[0], Vec3(6, 25, 1.5));
}

TEST_F(Room, PrimalSamplingRespectsItsBudgetAndIsDeterministic) {
  const std::vector<Pose4> path{Pose4{Vec3(6, 3, 1.5), 0.0}};  // a single pose
  const std::vector<Vec3> frontiers{Vec3(2, 1, 1), Vec3(10, 5, 2), Vec3(6, 0.5, 2.5)};
  Rng none(1);
  EXPECT_TRUE(primalSampleCover(frontiers, path, PrimalSamplingOptions{1.5, 0, 0.5}, map_, checker_,
                                sensor_, box_, none)
                  .empty());
  Rng a(2);
  Rng b(2);
  const auto first =
      primalSampleCover(frontiers, path, PrimalSamplingOptions{}, map_, checker_, sensor_, box_, a);
  const auto second =
      primalSampleCover(frontiers, path, PrimalSamplingOptions{}, map_, checker_, sensor_, box_, b);
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t k = 0; k < first.size(); ++k) EXPECT_EQ(first[k].p_W, second[k].p_W);
  EXPECT_TRUE(dropCoveredFrontiers(frontiers, first, sensor_, map_).empty());
  Rng c(3);
  EXPECT_THROW(
      primalSampleCover(frontiers, {}, PrimalSamplingOptions{}, map_, checker_, sensor_, box_, c),
      std::invalid_argument);
}

TEST_F(Room, ShortenPathKeepsTheWaypointsCoverageNeeds) {
  const std::vector<Pose4> zigzag{Pose4{Vec3(1, 1, 1), 0.0}, Pose4{Vec3(2, 4, 1), 0.0},
                                  Pose4{Vec3(3, 1, 1), 0.0}, Pose4{Vec3(4, 4, 1), 0.0},
                                  Pose4{Vec3(5, 1, 1), 0.0}};
  const auto needs_third = [](const std::vector<Pose4>& path) {
    return std::any_of(path.begin(), path.end(),
                       [](const Pose4& q) { return q.p_W == Vec3(3, 1, 1); });
  };
  const auto shortened = shortenPath(zigzag, needs_third, checker_);
  ASSERT_EQ(shortened.size(), 3u);
  EXPECT_EQ(shortened[0].p_W, Vec3(1, 1, 1));
  EXPECT_EQ(shortened[1].p_W, Vec3(3, 1, 1));
  EXPECT_EQ(shortened[2].p_W, Vec3(5, 1, 1));
  const auto anything = [](const std::vector<Pose4>&) { return true; };
  EXPECT_EQ(shortenPath(zigzag, anything, checker_).size(), 2u);
}

TEST_F(Room, ShortenPathNeverCutsThroughObstacles) {
  map_.fill(Aabb{Vec3(2.7, 0, 0), Vec3(3.3, 2, 3)}, CellState::kOccupied);
  const std::vector<Pose4> around{Pose4{Vec3(1, 1, 1), 0.0}, Pose4{Vec3(2, 5, 1), 0.0},
                                  Pose4{Vec3(4, 5, 1), 0.0}, Pose4{Vec3(5, 1, 1), 0.0}};
  const auto anything = [](const std::vector<Pose4>&) { return true; };
  const auto shortened = shortenPath(around, anything, checker_);
  ASSERT_EQ(shortened.size(), 3u);
  EXPECT_EQ(shortened[1].p_W, Vec3(4, 5, 1));
  EXPECT_LT(length(shortened), length(around));
  for (std::size_t k = 1; k < shortened.size(); ++k) {
    EXPECT_TRUE(checker_.isSegmentFree(shortened[k - 1], shortened[k], UnknownPolicy::kBlocked));
  }
}

}  // namespace
}  // namespace surfscout
