// The `ompl_rrt` sampler loaded as the run loop loads it: what it adds to the
// conformance suite (both algorithms, edge length, unknown policy, kTimeout,
// RRT*'s shorter branches).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>

#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/collision_checker.hpp"
#include "surfscout/sdk/interfaces/sampler.hpp"
#include "surfscout/sdk/random.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {
namespace {

const Aabb kBox{Vec3(-5, -5, 0), Vec3(5, 5, 4)};
const Vec3 kRoot(-3, -3, 1.5);

/// Free: inside the box, outside a pillar of radius 1 m at the origin, and, when
/// unknown space is blocked, at x < 0 (the half x >= 0 plays the unknown part).
/// Segments are sampled every centimetre.
class PillarChecker final : public CollisionChecker {
 public:
  void setup(const RobotModel&, const VolumetricMap&) override {}
  bool isFree(const Pose4& q, UnknownPolicy unknown) const override {
    return kBox.contains(q.p_W) && q.p_W.head<2>().norm() > 1.0 &&
           (unknown == UnknownPolicy::kFree || q.p_W.x() < 0.0);
  }
  bool isSegmentFree(const Pose4& a, const Pose4& b, UnknownPolicy unknown) const override {
    const int steps = std::max(1, static_cast<int>(std::ceil((b.p_W - a.p_W).norm() / 0.01)));
    for (int i = 0; i <= steps; ++i) {
      Pose4 q = a;
      q.p_W = a.p_W + (b.p_W - a.p_W) * (static_cast<double>(i) / steps);
      if (!isFree(q, unknown)) return false;
    }
    return true;
  }
};

/// Nothing is free.
class BlockedChecker final : public CollisionChecker {
 public:
  void setup(const RobotModel&, const VolumetricMap&) override {}
  bool isFree(const Pose4&, UnknownPolicy) const override { return false; }
  bool isSegmentFree(const Pose4&, const Pose4&, UnknownPolicy) const override { return false; }
};

class OmplSampler : public testing::Test {
 protected:
  void SetUp() override {
    const auto path = std::filesystem::path(SURFSCOUT_PLUGIN_DIR) / "libsurfscout_ompl_rrt.so";
    ASSERT_TRUE(host_.loadLibrary(path))
        << path << ": " << (host_.errors().empty() ? "" : host_.errors().back().reason);
  }

  std::unique_ptr<Sampler> make(const CollisionChecker& checker, const std::string& algorithm,
                                std::uint64_t seed = 1, double edge_length_m = 1.0) {
    PluginChoice choice = defaultChoice(host_.registry(), Sampler::kInterfaceName, "ompl_rrt");
    auto params = std::make_shared<ParamSet>(*choice.params);
    params->values.at("algorithm") = algorithm;
    params->values.at("edge_length_m") = edge_length_m;
    choice.params = params;
    auto sampler = host_.registry().create<Sampler>(choice);
    sampler->setup(checker, Rng(seed));
    return sampler;
  }

  static SampleRequest request(int nodes, UnknownPolicy unknown = UnknownPolicy::kFree,
                               double budget_s = 10.0) {
    Pose4 root;
    root.p_W = kRoot;
    root.yaw_rad = 0.3;
    return SampleRequest{root, kBox, nodes, budget_s, unknown};
  }

  PluginHost host_;
};

class EitherAlgorithm : public OmplSampler, public testing::WithParamInterface<std::string> {};

/// Mean ratio of tree path length to straight-line distance from the root.
double meanDetour(const SampleTree& tree) {
  double sum = 0;
  for (std::size_t i = 1; i < tree.nodes.size(); ++i) {
    sum += tree.nodes[i].path_length_m / (tree.nodes[i].q.p_W - kRoot).norm();
  }
  return sum / static_cast<double>(tree.nodes.size() - 1);
}

TEST_P(EitherAlgorithm, TreeIsFreeInsideTheRegionWithShortEdges) {
  PillarChecker checker;
  const double edge_length_m = 0.7;
  const SampleTree tree = make(checker, GetParam(), 3, edge_length_m)->grow(request(150));
  ASSERT_EQ(tree.status, SampleStatus::kOk) << tree.message;
  ASSERT_EQ(tree.nodes.size(), 150u) << "a free region fills the node budget exactly";
  EXPECT_EQ(tree.nodes[0].parent, -1);
  EXPECT_EQ(tree.nodes[0].q.p_W, kRoot);
  EXPECT_EQ(tree.nodes[0].q.yaw_rad, 0.3);
  for (std::size_t i = 1; i < tree.nodes.size(); ++i) {
    const TreeNode& node = tree.nodes[i];
    EXPECT_TRUE(checker.isFree(node.q, UnknownPolicy::kFree)) << "node " << i;
    EXPECT_GE(node.q.yaw_rad, -std::numbers::pi) << "node " << i;
    EXPECT_LE(node.q.yaw_rad, std::numbers::pi) << "node " << i;
    ASSERT_GE(node.parent, 0);
    ASSERT_LT(node.parent, static_cast<int>(i)) << "parents come before children";
    const TreeNode& parent = tree.nodes[node.parent];
    EXPECT_TRUE(checker.isSegmentFree(parent.q, node.q, UnknownPolicy::kFree)) << "edge " << i;
    const double edge_m = (node.q.p_W - parent.q.p_W).norm();
    EXPECT_LE(edge_m, edge_length_m + 1e-9) << "edge " << i;
    EXPECT_NEAR(node.path_length_m, parent.path_length_m + edge_m, 1e-9);
  }
}

TEST_P(EitherAlgorithm, NodesTakeTheirSamplesYaw) {
  PillarChecker checker;
  const SampleTree tree = make(checker, GetParam(), 4)->grow(request(60));
  ASSERT_EQ(tree.status, SampleStatus::kOk) << tree.message;
  // Independent uniform yaws differ from their parent's by pi/2 on average;
  // yaws interpolated from the parent by the fraction the position moved, less.
  double turn_rad = 0;
  for (std::size_t i = 1; i < tree.nodes.size(); ++i) {
    turn_rad +=
        std::abs(wrapAngle(tree.nodes[i].q.yaw_rad - tree.nodes[tree.nodes[i].parent].q.yaw_rad));
  }
  turn_rad /= static_cast<double>(tree.nodes.size() - 1);
  EXPECT_GT(turn_rad, 1.3);
  EXPECT_LT(turn_rad, 1.9);
}

TEST_P(EitherAlgorithm, UnknownPolicyReachesTheChecker) {
  PillarChecker checker;
  const SampleTree blocked = make(checker, GetParam())->grow(request(80, UnknownPolicy::kBlocked));
  ASSERT_EQ(blocked.status, SampleStatus::kOk) << blocked.message;
  for (const TreeNode& node : blocked.nodes) EXPECT_LT(node.q.p_W.x(), 0.0);
  const SampleTree free = make(checker, GetParam())->grow(request(80, UnknownPolicy::kFree));
  ASSERT_EQ(free.status, SampleStatus::kOk) << free.message;
  EXPECT_TRUE(std::any_of(free.nodes.begin(), free.nodes.end(),
                          [](const TreeNode& node) { return node.q.p_W.x() > 0.0; }));
}

TEST_P(EitherAlgorithm, SeedDecidesTheTree) {
  PillarChecker checker;
  const SampleTree a = make(checker, GetParam(), 5)->grow(request(60));
  const SampleTree b = make(checker, GetParam(), 5)->grow(request(60));
  const SampleTree c = make(checker, GetParam(), 6)->grow(request(60));
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    EXPECT_EQ(a.nodes[i].q.p_W, b.nodes[i].q.p_W) << "node " << i;
    EXPECT_EQ(a.nodes[i].q.yaw_rad, b.nodes[i].q.yaw_rad) << "node " << i;
    EXPECT_EQ(a.nodes[i].parent, b.nodes[i].parent) << "node " << i;
  }
  ASSERT_GE(c.nodes.size(), 2u);
  EXPECT_NE(a.nodes[1].q.p_W, c.nodes[1].q.p_W) << "another seed, another tree";
}

TEST_P(EitherAlgorithm, BlockedRootSaysNoSample) {
  BlockedChecker checker;
  const SampleTree tree = make(checker, GetParam())->grow(request(50));
  EXPECT_EQ(tree.status, SampleStatus::kNoSample);
  EXPECT_TRUE(tree.nodes.empty());
  EXPECT_FALSE(tree.message.empty());
}

TEST_P(EitherAlgorithm, WallClockBudgetEndsAHugeTree) {
  PillarChecker checker;
  const auto start = std::chrono::steady_clock::now();
  const SampleTree tree =
      make(checker, GetParam())->grow(request(1'000'000, UnknownPolicy::kFree, 0.3));
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(tree.status, SampleStatus::kTimeout) << tree.message;
  EXPECT_GT(tree.nodes.size(), 1u) << "the tree grown so far is returned";
  // Generous: the budget is 0.3 s, the margin absorbs a loaded machine.
  EXPECT_LT(elapsed_s, 3.0);
}

INSTANTIATE_TEST_SUITE_P(Algorithms, EitherAlgorithm, testing::Values("rrt", "rrtstar"));

TEST_F(OmplSampler, RrtStarStraightensTheBranches) {
  PillarChecker checker;
  const SampleTree rrt = make(checker, "rrt", 9)->grow(request(200));
  const SampleTree rrt_star = make(checker, "rrtstar", 9)->grow(request(200));
  ASSERT_EQ(rrt.status, SampleStatus::kOk) << rrt.message;
  ASSERT_EQ(rrt_star.status, SampleStatus::kOk) << rrt_star.message;
  // Rewiring shortens the tree paths towards the straight lines.
  EXPECT_LT(meanDetour(rrt_star), meanDetour(rrt) - 0.05)
      << "rrt " << meanDetour(rrt) << ", rrtstar " << meanDetour(rrt_star);
}

}  // namespace
}  // namespace surfscout
