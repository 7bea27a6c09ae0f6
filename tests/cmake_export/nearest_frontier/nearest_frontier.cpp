// `nearest_frontier`: frontier-based exploration (Yamauchi 1997) as an
// out-of-tree planner. Each plan grows a tree of free paths with the
// configured sampler and flies the shortest branch that ends within
// `view_distance_m` of a frontier cluster, facing it; when no branch gets
// that close, the branch ending nearest to a frontier. Done when no frontier
// is left, or when the known free volume stopped growing.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include <surfscout/sdk/interfaces/collision_checker.hpp>
#include <surfscout/sdk/interfaces/planner.hpp>
#include <surfscout/sdk/interfaces/sampler.hpp>
#include <surfscout/sdk/interfaces/volumetric_map.hpp>
#include <surfscout/sdk/lifecycle.hpp>
#include <surfscout/sdk/plugin_api.hpp>
#include <surfscout/sdk/registry.hpp>
#include <surfscout/sdk/sample_request.hpp>
#include <surfscout/sdk/timing.hpp>

namespace {

using namespace surfscout;

class NearestFrontierPlanner final : public Planner {
 public:
  explicit NearestFrontierPlanner(const ParamSet& params)
      : sampler_choice_(params.getPlugin("sampler")),
        tree_nodes_(static_cast<int>(params.getInt("tree_nodes"))),
        view_distance_m_(params.getDouble("view_distance_m")),
        min_progress_m3_(params.getDouble("min_progress_m3")),
        patience_(params.getInt("patience_plans")),
        sampler_budget_s_(params.getDouble("sampler_budget_s")) {}

  void setup(const PlannerContext& context) override {
    lifecycle_.requireNotSetUp("setup");
    if (!context.registry || !context.map || !context.checker) {
      throw LifecycleError(
          "nearest_frontier::setup(): the context needs a registry, a map and a checker");
    }
    context_ = context;
    sampler_ = context.registry->create<Sampler>(sampler_choice_);
    sampler_->setup(*context.checker, context.rng.derive("nearest_frontier.sampler"));
    lifecycle_.markSetUp();
  }

  PlanResult plan(const Pose4& q_curr) override {
    lifecycle_.requireSetUp("plan");
    ++plans_;
    std::vector<FrontierCluster> clusters;
    {
      ScopedCpuTimer timer(cpu_s_, "frontiers");
      clusters = context_.map->frontierClusters(context_.box_W);
    }
    if (clusters.empty()) return {PlanStatus::kDone, {}, "no frontier left in the box"};
    if (const double free_m3 = knownFreeVolume(); free_m3 >= best_free_m3_ + min_progress_m3_) {
      best_free_m3_ = free_m3;
      stalled_plans_ = 0;
    } else if (++stalled_plans_ >= patience_) {
      return {PlanStatus::kDone,
              {},
              "known free volume grew by less than " + std::to_string(min_progress_m3_) +
                  " m^3 in " + std::to_string(stalled_plans_) + " plans; " +
                  std::to_string(clusters.size()) + " frontier clusters left unreachable"};
    }

    SampleTree tree;
    {
      ScopedCpuTimer timer(cpu_s_, "sampling");
      tree = sampler_->grow(SampleRequest{q_curr, context_.box_W, tree_nodes_, sampler_budget_s_,
                                          UnknownPolicy::kBlocked});
    }
    checkSampleTree(tree, sampler_choice_.type);
    if (tree.status == SampleStatus::kNoSample || tree.nodes.size() < 2) {
      return {PlanStatus::kFailed, {}, "sampler: " + tree.message};
    }
    return {PlanStatus::kPath, branchTo(tree, pickNode(tree, clusters)),
            std::to_string(clusters.size()) + " frontier clusters"};
  }

  std::map<std::string, double> moduleCpuTimes() const override { return cpu_s_; }
  std::map<std::string, double> statistics() const override {
    return {{"plans", static_cast<double>(plans_)}, {"known_free_m3", best_free_m3_}};
  }

 private:
  struct Target {
    std::size_t node = 0;
    Vec3 frontier_W = Vec3::Zero();
  };

  double knownFreeVolume() const {
    double volume = 0;
    for (const MapCell& cell : context_.map->cells(context_.box_W)) {
      if (cell.state == CellState::kFree) volume += std::pow(cell.size_m, 3);
    }
    return volume;
  }

  // The shortest branch ending within view distance of a frontier; failing
  // that, the branch ending nearest to one.
  Target pickNode(const SampleTree& tree, const std::vector<FrontierCluster>& clusters) const {
    Target in_view, nearest;
    double in_view_length = std::numeric_limits<double>::infinity();
    double nearest_distance = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < tree.nodes.size(); ++i) {
      const Vec3& p_W = tree.nodes[i].q.p_W;
      for (const FrontierCluster& cluster : clusters) {
        const double distance = (cluster.center_W - p_W).norm();
        if (distance <= view_distance_m_ && tree.nodes[i].path_length_m < in_view_length) {
          in_view_length = tree.nodes[i].path_length_m;
          in_view = {i, cluster.center_W};
        }
        if (distance < nearest_distance) {
          nearest_distance = distance;
          nearest = {i, cluster.center_W};
        }
      }
    }
    return std::isfinite(in_view_length) ? in_view : nearest;
  }

  // Root-to-node waypoints; the last one turns to face the frontier when that
  // keeps its segment free.
  std::vector<Pose4> branchTo(const SampleTree& tree, const Target& target) const {
    std::vector<Pose4> waypoints;
    for (int i = static_cast<int>(target.node); i > 0; i = tree.nodes[i].parent) {
      waypoints.push_back(tree.nodes[i].q);
    }
    std::reverse(waypoints.begin(), waypoints.end());
    const Vec3 to_frontier = target.frontier_W - waypoints.back().p_W;
    Pose4 facing = waypoints.back();
    facing.yaw_rad = std::atan2(to_frontier.y(), to_frontier.x());
    const Pose4& before = waypoints.size() > 1 ? waypoints[waypoints.size() - 2] : tree.nodes[0].q;
    if (context_.checker->isSegmentFree(before, facing, UnknownPolicy::kBlocked)) {
      waypoints.back() = facing;
    }
    return waypoints;
  }

  Lifecycle lifecycle_{"nearest_frontier"};
  PluginChoice sampler_choice_;
  int tree_nodes_;
  double view_distance_m_;
  double min_progress_m3_;
  long long patience_;
  double sampler_budget_s_;
  PlannerContext context_;
  std::unique_ptr<Sampler> sampler_;
  std::map<std::string, double> cpu_s_;
  long long plans_ = 0;
  double best_free_m3_ = -std::numeric_limits<double>::infinity();
  long long stalled_plans_ = 0;
};

}  // namespace

SURFSCOUT_PLUGIN(registry) {
  ParamSpecs specs;
  specs.plugin("sampler", "sampler", "rrt", "Tree of free paths to choose the branch from")
      .integer("tree_nodes", 60, 2, 100000, "", "Nodes grown per plan")
      .real("view_distance_m", 2.0, 0.0, 100.0, "m",
            "A branch ending this close to a frontier cluster's centre reaches it")
      .real("min_progress_m3", 1.0, 0.0, 1e9, "m^3",
            "Known free volume a plan must add to count as progress")
      .integer("patience_plans", 10, 1, 100000, "",
               "Report done after this many plans in a row without progress")
      .real("sampler_budget_s", 5.0, 0.01, 3600, "s", "Wall-clock safety limit of one tree");
  registry.add<Planner>(
      "nearest_frontier", "Frontier-based exploration (Yamauchi 1997), an out-of-tree example",
      specs, [](const ParamSet& p) { return std::make_unique<NearestFrontierPlanner>(p); });
}
