// Conformance of Sampler plugins: the contract in interfaces/sampler.hpp.
#include <gtest/gtest.h>

#include <chrono>
#include <iterator>

#include "surfscout/sdk/interfaces/sampler.hpp"
#include "surfscout/sdk/lifecycle.hpp"
#include "surfscout/sdk/plugin_defaults.hpp"
#include "surfscout/sdk/sample_request.hpp"
#include "surfscout/testing/checker_double.hpp"
#include "surfscout/testing/suites.hpp"

namespace surfscout::conformance {
namespace {

const Aabb kBox{Vec3(-5, -5, 0), Vec3(5, 5, 4)};

// Free space: the box minus a pillar of radius 1 m at the origin.
bool outsidePillar(const Vec3& p) { return p.head<2>().norm() > 1.0; }

class SamplerSuite : public testing::Test {
 public:
  SamplerSuite(const Registry& registry, std::string name)
      : registry_(registry), name_(std::move(name)) {}

 protected:
  std::unique_ptr<Sampler> make(const CollisionChecker& checker, std::uint64_t seed) const {
    auto sampler = registry_.create<Sampler>(defaultChoice(registry_, "sampler", name_));
    sampler->setup(checker, Rng(seed));
    return sampler;
  }

  static SampleRequest request(const Aabb& region, int nodes) {
    Pose4 root;
    root.p_W = Vec3(-3, -3, 1.5);
    return SampleRequest{root, region, nodes, 10.0, UnknownPolicy::kBlocked};
  }

  const Registry& registry_;
  std::string name_;
};

class NodesStayInRegionAndFree : public SamplerSuite {
 public:
  using SamplerSuite::SamplerSuite;
  void TestBody() override {
    PredicateChecker checker(kBox, outsidePillar);
    const Aabb region{Vec3(-4, -4, 0.5), Vec3(4, 4, 3)};
    auto tree = make(checker, 7)->grow(request(region, 60));
    ASSERT_EQ(tree.status, SampleStatus::kOk) << tree.message;
    ASSERT_GE(tree.nodes.size(), 2u);
    EXPECT_EQ(tree.nodes[0].parent, -1);
    EXPECT_TRUE(tree.nodes[0].q.p_W.isApprox(Vec3(-3, -3, 1.5)));
    EXPECT_LE(tree.nodes.size(), 60u);
    for (std::size_t i = 1; i < tree.nodes.size(); ++i) {
      const TreeNode& node = tree.nodes[i];
      EXPECT_TRUE(region.contains(node.q.p_W)) << "node " << i << " outside the region";
      EXPECT_TRUE(outsidePillar(node.q.p_W)) << "node " << i << " in the obstacle";
      ASSERT_GE(node.parent, 0);
      ASSERT_LT(static_cast<std::size_t>(node.parent), i) << "parents come before children";
      const TreeNode& parent = tree.nodes[node.parent];
      EXPECT_TRUE(checker.isSegmentFree(parent.q, node.q, UnknownPolicy::kBlocked))
          << "edge to node " << i << " is not free";
      EXPECT_NEAR(node.path_length_m, parent.path_length_m + (node.q.p_W - parent.q.p_W).norm(),
                  1e-9);
    }
  }
};

class SameSeedSameTree : public SamplerSuite {
 public:
  using SamplerSuite::SamplerSuite;
  void TestBody() override {
    PredicateChecker checker(kBox, outsidePillar);
    auto a = make(checker, 42)->grow(request(kBox, 40));
    auto b = make(checker, 42)->grow(request(kBox, 40));
    ASSERT_EQ(a.nodes.size(), b.nodes.size());
    for (std::size_t i = 0; i < a.nodes.size(); ++i) {
      EXPECT_EQ(a.nodes[i].q.p_W, b.nodes[i].q.p_W);
      EXPECT_EQ(a.nodes[i].q.yaw_rad, b.nodes[i].q.yaw_rad);
      EXPECT_EQ(a.nodes[i].parent, b.nodes[i].parent);
    }
  }
};

class BlockedRegionSaysNoSample : public SamplerSuite {
 public:
  using SamplerSuite::SamplerSuite;
  void TestBody() override {
    const Vec3 root(-3, -3, 1.5);
    // Only the root itself is free: nothing can be added, and that must end quickly.
    PredicateChecker checker(kBox, [&](const Vec3& p) { return (p - root).norm() < 1e-9; });
    const auto start = std::chrono::steady_clock::now();
    auto tree = make(checker, 1)->grow(request(kBox, 50));
    EXPECT_EQ(tree.status, SampleStatus::kNoSample) << toString(tree.status);
    EXPECT_FALSE(tree.message.empty());
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(9))
        << "a blocked region must not run into the wall-clock budget";
  }
};

class BlockedRootSaysNoSample : public SamplerSuite {
 public:
  using SamplerSuite::SamplerSuite;
  void TestBody() override {
    PredicateChecker checker(kBox, [](const Vec3&) { return false; });
    auto tree = make(checker, 1)->grow(request(kBox, 50));
    EXPECT_EQ(tree.status, SampleStatus::kNoSample);
    EXPECT_FALSE(tree.message.empty());
  }
};

class EmptyRegionSaysNoSample : public SamplerSuite {
 public:
  using SamplerSuite::SamplerSuite;
  void TestBody() override {
    PredicateChecker checker(kBox, outsidePillar);
    const Aabb empty{Vec3(1, 1, 1), Vec3(0, 0, 0)};
    auto tree = make(checker, 1)->grow(request(empty, 50));
    EXPECT_EQ(tree.status, SampleStatus::kNoSample);
    EXPECT_FALSE(tree.message.empty());
  }
};

// Planners call grow() again and again on one instance, with new roots and
// regions and after a kNoSample.
class GrowsAgainOnOneInstance : public SamplerSuite {
 public:
  using SamplerSuite::SamplerSuite;
  void TestBody() override {
    PredicateChecker checker(kBox, outsidePillar);
    auto sampler = make(checker, 3);
    const Aabb empty{Vec3(1, 1, 1), Vec3(0, 0, 0)};
    const Aabb regions[] = {kBox, empty, Aabb{Vec3(-4, -4, 0.5), Vec3(0, 0, 3)}, kBox};
    for (std::size_t round = 0; round < std::size(regions); ++round) {
      const Aabb& region = regions[round];
      SampleRequest req = request(region, 30);
      if (round == 3) req.root.p_W = Vec3(3, 3, 2);
      const SampleTree tree = sampler->grow(req);
      if (region.empty()) {
        EXPECT_EQ(tree.status, SampleStatus::kNoSample) << "round " << round;
        continue;
      }
      ASSERT_EQ(tree.status, SampleStatus::kOk) << "round " << round << ": " << tree.message;
      EXPECT_NO_THROW(checkSampleTree(tree, name_)) << "round " << round;
      ASSERT_FALSE(tree.nodes.empty());
      EXPECT_TRUE(tree.nodes[0].q.p_W.isApprox(req.root.p_W)) << "round " << round;
      for (const TreeNode& node : tree.nodes) {
        EXPECT_TRUE(region.contains(node.q.p_W)) << "round " << round;
      }
    }
  }
};

class GrowBeforeSetupThrows : public SamplerSuite {
 public:
  using SamplerSuite::SamplerSuite;
  void TestBody() override {
    auto sampler = registry_.create<Sampler>(defaultChoice(registry_, "sampler", name_));
    EXPECT_THROW(sampler->grow(request(kBox, 10)), LifecycleError);
  }
};

template <class T>
void add(const Registry& registry, const std::string& name, const char* test) {
  const std::string suite = "SamplerConformance/" + name;
  testing::RegisterTest(suite.c_str(), test, nullptr, nullptr, __FILE__, __LINE__,
                        [&registry, name]() -> testing::Test* { return new T(registry, name); });
}

}  // namespace

void registerSamplerSuite(const Registry& registry, const PluginInfo& info) {
  add<NodesStayInRegionAndFree>(registry, info.name, "NodesStayInRegionAndFree");
  add<SameSeedSameTree>(registry, info.name, "SameSeedSameTree");
  add<BlockedRegionSaysNoSample>(registry, info.name, "BlockedRegionSaysNoSample");
  add<BlockedRootSaysNoSample>(registry, info.name, "BlockedRootSaysNoSample");
  add<EmptyRegionSaysNoSample>(registry, info.name, "EmptyRegionSaysNoSample");
  add<GrowsAgainOnOneInstance>(registry, info.name, "GrowsAgainOnOneInstance");
  add<GrowBeforeSetupThrows>(registry, info.name, "GrowBeforeSetupThrows");
}

}  // namespace surfscout::conformance
