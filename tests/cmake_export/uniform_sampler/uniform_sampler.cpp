// `uniform`: a tiny but real Sampler. Positions uniform in the region, yaw
// uniform; each accepted sample hangs off the nearest tree node it can reach
// by a free straight segment.
#include <cmath>
#include <numbers>

#include <surfscout/sdk/interfaces/collision_checker.hpp>
#include <surfscout/sdk/interfaces/sampler.hpp>
#include <surfscout/sdk/lifecycle.hpp>
#include <surfscout/sdk/plugin_api.hpp>
#include <surfscout/sdk/sample_request.hpp>

namespace {

using namespace surfscout;

class UniformSampler final : public Sampler {
 public:
  explicit UniformSampler(const ParamSet& params) : attempts_(params.getInt("attempts_per_node")) {}

  void setup(const CollisionChecker& checker, const Rng& rng) override {
    lifecycle_.requireNotSetUp("setup");
    checker_ = &checker;
    rng_ = rng;
    lifecycle_.markSetUp();
  }

  SampleTree grow(const SampleRequest& request) override {
    lifecycle_.requireSetUp("grow");
    SampleTree tree;
    if (auto rejection = sampleRequestRejection(request, *checker_)) {
      tree.message = *rejection;
      return tree;
    }
    const Aabb& region = request.region_W;
    tree.nodes.push_back(TreeNode{request.root, -1, 0});
    for (long long i = 0; i < attempts_ * request.max_nodes &&
                          static_cast<int>(tree.nodes.size()) < request.max_nodes;
         ++i) {
      Pose4 q;
      q.p_W = Vec3(rng_.uniform(region.min.x(), region.max.x()),
                   rng_.uniform(region.min.y(), region.max.y()),
                   rng_.uniform(region.min.z(), region.max.z()));
      q.yaw_rad = rng_.uniform(-std::numbers::pi, std::numbers::pi);
      std::size_t nearest = 0;
      for (std::size_t n = 1; n < tree.nodes.size(); ++n) {
        if ((tree.nodes[n].q.p_W - q.p_W).norm() < (tree.nodes[nearest].q.p_W - q.p_W).norm()) {
          nearest = n;
        }
      }
      if (!checker_->isSegmentFree(tree.nodes[nearest].q, q, request.unknown)) continue;
      tree.nodes.push_back(
          TreeNode{q, static_cast<int>(nearest),
                   tree.nodes[nearest].path_length_m + (q.p_W - tree.nodes[nearest].q.p_W).norm()});
    }
    tree.status = tree.nodes.size() > 1 ? SampleStatus::kOk : SampleStatus::kNoSample;
    if (tree.nodes.size() <= 1) tree.message = "no reachable free sample";
    return tree;
  }

 private:
  Lifecycle lifecycle_{"uniform"};
  long long attempts_;
  const CollisionChecker* checker_ = nullptr;  // not owned
  Rng rng_{0};
};

}  // namespace

SURFSCOUT_PLUGIN(registry) {
  ParamSpecs specs;
  specs.integer("attempts_per_node", 20, 1, 10000, "", "Samples tried per requested node");
  registry.add<Sampler>("uniform", "Uniform random samples joined to the nearest node", specs,
                        [](const ParamSet& p) { return std::make_unique<UniformSampler>(p); });
}
