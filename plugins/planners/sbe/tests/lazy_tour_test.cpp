// Travel costs by lazy A* (path_cost.hpp) and the tours built on them
// (lazy_tour.hpp), with the tour solver plugins, on the hand-made worlds of
// toolkit_fixtures.hpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "dual_sampling.hpp"
#include "lazy_tour.hpp"
#include "path_cost.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "toolkit_fixtures.hpp"
#include "visibility.hpp"

namespace surfscout {
namespace {

using toolkit_testing::kBudgetS;
using toolkit_testing::length;
using toolkit_testing::loadSolver;
using toolkit_testing::Room;
using toolkit_testing::WallFace;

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

}  // namespace
}  // namespace surfscout
