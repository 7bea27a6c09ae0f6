// `rh_nbv`: receding-horizon next-best-view planning (Bircher et al., ICRA 2016).
// Grow a tree from the current configuration; a node's gain is the unknown
// volume visible from it, discounted by exp(-lambda * edge length), plus its
// parent's gain; fly the first edge of the best branch; repeat.
#include <cmath>
#include <map>

#include "surfscout/sdk/interfaces/collision_checker.hpp"
#include "surfscout/sdk/interfaces/planner.hpp"
#include "surfscout/sdk/interfaces/sampler.hpp"
#include "surfscout/sdk/interfaces/volumetric_map.hpp"
#include "surfscout/sdk/lifecycle.hpp"
#include "surfscout/sdk/plugin_api.hpp"
#include "surfscout/sdk/sample_request.hpp"
#include "surfscout/sdk/timing.hpp"

namespace surfscout {
namespace {

class RhNbvPlanner final : public Planner {
 public:
  explicit RhNbvPlanner(const ParamSet& params)
      : lifecycle_("rh_nbv"),
        sampler_choice_(params.getPlugin("sampler")),
        lambda_(params.getDouble("lambda")),
        tree_nodes_(static_cast<int>(params.getInt("tree_nodes"))),
        max_tree_nodes_(static_cast<int>(params.getInt("max_tree_nodes"))),
        min_gain_m3_(params.getDouble("min_gain_m3")),
        done_after_(params.getInt("done_after_empty_plans")),
        sampler_budget_s_(params.getDouble("sampler_budget_s")) {}

  void setup(const PlannerContext& context) override {
    lifecycle_.requireNotSetUp("setup");
    if (!context.registry || !context.map || !context.checker) {
      throw LifecycleError("rh_nbv::setup(): the context needs a registry, a map and a checker");
    }
    context_ = context;
    sampler_ = context.registry->create<Sampler>(sampler_choice_);
    sampler_->setup(*context.checker, context.rng.derive("rh_nbv.sampler"));
    lifecycle_.markSetUp();
  }

  PlanResult plan(const Pose4& q_curr) override {
    lifecycle_.requireSetUp("plan");
    const auto start = LatencyRecorder::Clock::now();
    PlanResult result = planOnce(q_curr);
    latency_.addSince(start);
    return result;
  }

  std::map<std::string, double> moduleCpuTimes() const override { return cpu_s_; }
  std::map<std::string, double> statistics() const override {
    return latency_.summary("plan_latency");
  }

 private:
  PlanResult planOnce(const Pose4& q_curr) {
    PlanResult result;
    // Bircher's rule: keep growing while the best gain is still below the
    // threshold, up to the larger node budget.
    int nodes = tree_nodes_;
    SampleTree tree;
    std::vector<double> gains;
    std::size_t best = 0;
    while (true) {
      {
        ScopedCpuTimer timer(cpu_s_, "sampling");
        SampleRequest request{q_curr, context_.box_W, nodes, sampler_budget_s_,
                              UnknownPolicy::kBlocked};
        tree = sampler_->grow(request);
        checkSampleTree(tree, sampler_choice_.type);
      }
      if (tree.status == SampleStatus::kNoSample) {
        result.status = PlanStatus::kFailed;
        result.message = "sampler: " + tree.message;
        return result;
      }
      ScopedCpuTimer timer(cpu_s_, "gain");
      gains.assign(tree.nodes.size(), 0.0);
      best = 0;
      for (std::size_t i = 1; i < tree.nodes.size(); ++i) {
        const TreeNode& node = tree.nodes[i];
        const TreeNode& parent = tree.nodes[node.parent];
        const double edge = node.path_length_m - parent.path_length_m;
        const double visible =
            context_.map->visibleUnknownVolume(node.q, context_.sensor, context_.box_W);
        gains[i] = gains[node.parent] + visible * std::exp(-lambda_ * edge);
        if (gains[i] > gains[best]) best = i;
      }
      if (gains[best] >= min_gain_m3_ || nodes >= max_tree_nodes_) break;
      nodes = std::min(max_tree_nodes_, 2 * nodes);
    }
    if (gains[best] < min_gain_m3_) {
      if (++empty_plans_ >= done_after_) {
        result.status = PlanStatus::kDone;
        result.message =
            "no configuration with visible unknown volume >= " + std::to_string(min_gain_m3_) +
            " m^3 in " + std::to_string(empty_plans_) + " plans in a row";
        return result;
      }
    } else {
      empty_plans_ = 0;
    }
    if (best == 0) {
      result.status = PlanStatus::kFailed;
      result.message = "no branch with positive gain";
      return result;
    }
    // Receding horizon: only the first edge of the best branch is executed.
    std::size_t first = best;
    while (tree.nodes[first].parent != 0)
      first = static_cast<std::size_t>(tree.nodes[first].parent);
    result.status = PlanStatus::kPath;
    result.waypoints = {tree.nodes[first].q};
    result.mode = "best_branch_edge";
    result.message = "best branch gain " + std::to_string(gains[best]) + " m^3";
    return result;
  }

  Lifecycle lifecycle_;
  PluginChoice sampler_choice_;
  double lambda_;
  int tree_nodes_;
  int max_tree_nodes_;
  double min_gain_m3_;
  long long done_after_;
  double sampler_budget_s_;
  PlannerContext context_;
  std::unique_ptr<Sampler> sampler_;
  long long empty_plans_ = 0;
  std::map<std::string, double> cpu_s_;
  LatencyRecorder latency_;
};

}  // namespace
}  // namespace surfscout

SURFSCOUT_PLUGIN(registry) {
  using surfscout::ParamSpecs;
  ParamSpecs specs;
  specs.plugin("sampler", "sampler", "rrt", "Tree sampler (e.g. rrt, ompl_rrt)")
      .real("lambda", 0.5, 0.0, 100.0, "1/m", "Distance penalty of the gain, exp(-lambda * d)")
      .integer("tree_nodes", 30, 2, 100000, "", "Nodes grown per plan")
      .integer("max_tree_nodes", 120, 2, 100000, "",
               "Nodes grown at most when the best gain stays below min_gain_m3")
      .real("min_gain_m3", 0.5, 0.0, 1e6, "m^3",
            "Best-branch gain below which a plan counts as empty (Bircher's g_zero)")
      .integer("done_after_empty_plans", 3, 1, 1000, "",
               "Report done after this many empty plans in a row")
      .real("sampler_budget_s", 5.0, 0.01, 3600, "s",
            "Wall-clock safety limit of one tree (node counts, not time, bound it normally)");
  registry.add<surfscout::Planner>(
      "rh_nbv", "Receding-horizon next-best-view (Bircher et al. 2016)", specs,
      [](const surfscout::ParamSet& p) { return std::make_unique<surfscout::RhNbvPlanner>(p); });
}
