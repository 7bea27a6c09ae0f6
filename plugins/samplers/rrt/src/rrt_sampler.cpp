// `rrt`: the custom 4D RRT of RH-NBV (Bircher et al. 2016): uniform samples in
// the region, steered from the nearest node by at most one edge length.
// Nearest neighbours by linear scan: trees here hold tens to a few hundred
// nodes, where a k-d tree's rebuilds cost more than the scan.
#include <chrono>
#include <cmath>
#include <numbers>

#include "surfscout/sdk/interfaces/collision_checker.hpp"
#include "surfscout/sdk/interfaces/sampler.hpp"
#include "surfscout/sdk/lifecycle.hpp"
#include "surfscout/sdk/plugin_api.hpp"
#include "surfscout/sdk/sample_request.hpp"

namespace surfscout {
namespace {

class RrtSampler final : public Sampler {
 public:
  explicit RrtSampler(const ParamSet& params)
      : lifecycle_("rrt"),
        edge_length_m_(params.getDouble("edge_length_m")),
        attempts_per_node_(params.getInt("max_attempts_per_node")),
        rng_(0) {}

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
    tree.nodes.push_back(TreeNode{request.root, -1, 0.0});
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(request.budget_s);
    // Attempts are bounded so a blocked region ends in kNoSample, not a spin.
    const long long max_attempts = attempts_per_node_ * std::max(1, request.max_nodes);
    bool timed_out = false;
    for (long long attempt = 0;
         attempt < max_attempts && static_cast<int>(tree.nodes.size()) < request.max_nodes;
         ++attempt) {
      if ((attempt & 15) == 0 && std::chrono::steady_clock::now() > deadline) {
        timed_out = true;
        break;
      }
      // One draw per statement: the order of evaluation of function arguments
      // is unspecified, and the same seed must give the same tree everywhere.
      const double x = rng_.uniform(region.min.x(), region.max.x());
      const double y = rng_.uniform(region.min.y(), region.max.y());
      const double z = rng_.uniform(region.min.z(), region.max.z());
      const Vec3 p_rand(x, y, z);
      const double yaw = rng_.uniform(-std::numbers::pi, std::numbers::pi);
      std::size_t nearest = 0;
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < tree.nodes.size(); ++i) {
        const double d = (tree.nodes[i].q.p_W - p_rand).squaredNorm();
        if (d < best) {
          best = d;
          nearest = i;
        }
      }
      const Vec3 from = tree.nodes[nearest].q.p_W;
      const double distance = std::sqrt(best);
      if (distance < 1e-9) continue;
      Pose4 q_new;
      q_new.p_W = from + (p_rand - from) * std::min(1.0, edge_length_m_ / distance);
      q_new.yaw_rad = yaw;
      if (!region.contains(q_new.p_W)) continue;
      if (!checker_->isSegmentFree(tree.nodes[nearest].q, q_new, request.unknown)) continue;
      tree.nodes.push_back(TreeNode{q_new, static_cast<int>(nearest),
                                    tree.nodes[nearest].path_length_m + (q_new.p_W - from).norm()});
    }
    if (tree.nodes.size() <= 1) {
      tree.status = timed_out ? SampleStatus::kTimeout : SampleStatus::kNoSample;
      tree.message = "no free sample found around the root";
      return tree;
    }
    tree.status = timed_out ? SampleStatus::kTimeout : SampleStatus::kOk;
    tree.message = timed_out ? "wall-clock budget ran out" : "";
    return tree;
  }

 private:
  Lifecycle lifecycle_;
  double edge_length_m_;
  long long attempts_per_node_;
  const CollisionChecker* checker_ = nullptr;  // not owned; outlives the sampler
  Rng rng_;
};

}  // namespace
}  // namespace surfscout

SURFSCOUT_PLUGIN(registry) {
  using surfscout::ParamSpecs;
  ParamSpecs specs;
  specs.real("edge_length_m", 1.0, 0.05, 20.0, "m", "Longest tree edge (RRT steering step)")
      .integer("max_attempts_per_node", 30, 1, 100000, "",
               "Samples tried per requested node before giving up (bounds blocked regions)");
  registry.add<surfscout::Sampler>(
      "rrt", "4D RRT (x, y, z, yaw) grown inside a region, edges collision-checked", specs,
      [](const surfscout::ParamSet& p) { return std::make_unique<surfscout::RrtSampler>(p); });
}
