// A plugin's own unit test, written against the installed SDK and testing
// library alone: the plugin's registration fills a registry, its declared
// defaults build it, and the testing library's checker double stands in for a
// map (surfscout::testing, as the in-tree tests use it).
#include <gtest/gtest.h>

#include <surfscout/sdk/interfaces/sampler.hpp>
#include <surfscout/sdk/plugin_api.hpp>
#include <surfscout/sdk/plugin_defaults.hpp>
#include <surfscout/testing/checker_double.hpp>

extern "C" void surfscout_register_plugins(surfscout::Registry& registry);

namespace {

using namespace surfscout;

TEST(UniformSampler, GrowsAFreeTreeInsideTheRegion) {
  Registry registry;
  surfscout_register_plugins(registry);
  auto sampler = registry.create<Sampler>(defaultChoice(registry, "sampler", "uniform"));
  const Aabb box{Vec3::Zero(), Vec3(10, 10, 4)};
  // A wall across the box at x in [4, 5], open above z = 3.
  const conformance::PredicateChecker checker(
      box, [](const Vec3& p) { return p.x() < 4 || p.x() > 5 || p.z() > 3; });
  sampler->setup(checker, Rng(7));
  SampleRequest request;
  request.root = Pose4{Vec3(2, 5, 1), 0};
  request.region_W = Aabb{Vec3(0, 0, 0), Vec3(8, 10, 4)};
  request.max_nodes = 40;
  request.unknown = UnknownPolicy::kBlocked;
  const SampleTree tree = sampler->grow(request);
  ASSERT_EQ(tree.status, SampleStatus::kOk) << tree.message;
  ASSERT_GT(tree.nodes.size(), 1u);
  EXPECT_EQ(tree.nodes.front().parent, -1);
  for (std::size_t i = 1; i < tree.nodes.size(); ++i) {
    const TreeNode& node = tree.nodes[i];
    EXPECT_TRUE(request.region_W.contains(node.q.p_W));
    ASSERT_GE(node.parent, 0);
    ASSERT_LT(static_cast<std::size_t>(node.parent), i);  // parents before children
    EXPECT_TRUE(checker.isSegmentFree(tree.nodes[node.parent].q, node.q, UnknownPolicy::kBlocked));
  }
}

}  // namespace
