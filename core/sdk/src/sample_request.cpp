#include "surfscout/sdk/sample_request.hpp"

#include <stdexcept>

namespace surfscout {

std::optional<std::string> sampleRequestRejection(const SampleRequest& request,
                                                  const CollisionChecker& checker) {
  const Aabb& region = request.region_W;
  if (region.empty() || region.volume() <= 0) return "empty region";
  if (!region.contains(request.root.p_W)) return "root outside the region";
  if (!checker.isFree(request.root, request.unknown)) return "root configuration is not free";
  return std::nullopt;
}

void checkSampleTree(const SampleTree& tree, const std::string& sampler) {
  // A kTimeout tree is partial, yet planners walk it as they walk a kOk one.
  if (tree.status == SampleStatus::kNoSample) return;
  const auto fail = [&sampler](const std::string& what) {
    throw std::logic_error("sampler '" + sampler +
                           "' returned a tree that breaks the Sampler "
                           "contract: " +
                           what);
  };
  if (tree.nodes.empty()) {
    fail(std::string("status ") + toString(tree.status) +
         " without nodes (node 0 must be the root)");
  }
  if (tree.nodes[0].parent != -1)
    fail("node 0 has parent " + std::to_string(tree.nodes[0].parent) + ", not -1");
  for (std::size_t i = 1; i < tree.nodes.size(); ++i) {
    const int parent = tree.nodes[i].parent;
    if (parent < 0 || static_cast<std::size_t>(parent) >= i) {
      fail("node " + std::to_string(i) + " has parent " + std::to_string(parent) +
           "; parents come before children");
    }
  }
}

}  // namespace surfscout
