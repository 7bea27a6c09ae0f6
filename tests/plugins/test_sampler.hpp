#pragma once
// A minimal Sampler for the host tests: returns the root only.
#include "surfscout/sdk/interfaces/sampler.hpp"

namespace surfscout::test {

class RootOnlySampler : public Sampler {
 public:
  void setup(const CollisionChecker&, const Rng&) override {}
  SampleTree grow(const SampleRequest& request) override {
    SampleTree tree;
    tree.status = SampleStatus::kOk;
    tree.nodes.push_back(TreeNode{request.root, -1, 0});
    return tree;
  }
};

inline ParamSpecs testSamplerSpecs() {
  ParamSpecs specs;
  specs.real("step_m", 1.0, 0.1, 10.0, "m", "Step length")
      .integer("count", 5, 1, 100, "", "How many")
      .boolean("enabled", true, "Switch")
      .text("mode", "fast", {"fast", "slow"}, "Mode")
      .list("offset_m", {0, 0, 0}, 3, -10, 10, "m", "Offset");
  return specs;
}

}  // namespace surfscout::test
