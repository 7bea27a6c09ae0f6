// The frontier part of the local path (frontier_cover.hpp) and its shortening
// (path_shortening.hpp), on the hand-made worlds of toolkit_fixtures.hpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "frontier_cover.hpp"
#include "path_shortening.hpp"
#include "toolkit_fixtures.hpp"

namespace surfscout {
namespace {

using toolkit_testing::length;
using toolkit_testing::Room;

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
