#pragma once
// Sampler: grows a tree of collision-free configurations inside a region, the
// candidate set that planners score.
//
// Lifecycle: construct(params) -> setup(checker, rng) -> grow()*.
// Ownership: the checker is borrowed and must outlive the sampler; the rng is
// copied (each sampler owns its stream, derived from the run's seed).
// Contract: every node lies inside `region_W` and is free under the request's
// unknown policy; node 0 is the root; edges are free segments; the same seed
// and inputs give the same tree. An empty region or a blocked root returns
// kNoSample at once, never spinning.

#include <string>
#include <vector>

#include "surfscout/sdk/random.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

class CollisionChecker;
enum class UnknownPolicy;

struct TreeNode {
  Pose4 q;
  int parent = -1;           // index into nodes, -1 for the root
  double path_length_m = 0;  // along the tree from the root
};

struct SampleRequest {
  Pose4 root;
  Aabb region_W;
  int max_nodes = 50;
  double budget_s = 1.0;  // wall-clock limit
  UnknownPolicy unknown;
};

enum class SampleStatus { kOk, kNoSample, kTimeout };
const char* toString(SampleStatus status);

struct SampleTree {
  SampleStatus status = SampleStatus::kNoSample;
  std::string message;
  std::vector<TreeNode> nodes;
};

class Sampler {
 public:
  static constexpr const char* kInterfaceName = "sampler";
  virtual ~Sampler() = default;

  virtual void setup(const CollisionChecker& checker, const Rng& rng) = 0;
  virtual SampleTree grow(const SampleRequest& request) = 0;
};

}  // namespace surfscout
