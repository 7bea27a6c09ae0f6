// `ompl_rrt`: OMPL's geometric RRT or RRT* grown without a goal, so the
// exploration tree itself is the result (what the planners score).
//
// The state space is R^3 (bounds = the request region) x SO2. The yaw
// subspace has distance weight 0: OMPL's range (edge_length_m) and RRT*'s path
// cost then measure positions only, as the `rrt` sampler and TreeNode's
// path_length_m do. Steering moves the position at most one range towards the
// sample and gives the new node the sample's yaw, as RH-NBV (Bircher et al.
// 2016) draws every node's yaw uniformly: OMPL's plain interpolation turns the
// yaw only by the fraction the position moved, so a whole tree looks roughly
// the root's way (rh_nbv on the quick scene then took ~1.5x as long).
//
// Three more OMPL defaults are replaced, each for the contract:
// - States come from the injected surfscout::Rng through a custom state
//   sampler. OMPL's own RNG is seeded once per process (RNG::setSeed), which
//   cannot give each sampler instance its own seeded stream.
// - Motions are checked by the CollisionChecker's isSegmentFree, not OMPL's
//   discrete validator, so every tree edge is exactly a segment the checker
//   accepted (yaw turning the shorter way round).
// - Nearest neighbours by linear scan: exact and free of GNAT's randomised
//   pivots, and trees here hold tens to a few hundred nodes.
//
// OMPL's log level is lowered to warnings (a process-wide setting): its
// per-solve info lines would otherwise print on every plan.
#include <ompl/base/Goal.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>

#include <functional>
#include <memory>
#include <numbers>
#include <type_traits>

#include "surfscout/sdk/interfaces/collision_checker.hpp"
#include "surfscout/sdk/interfaces/sampler.hpp"
#include "surfscout/sdk/lifecycle.hpp"
#include "surfscout/sdk/plugin_api.hpp"
#include "surfscout/sdk/sample_request.hpp"

namespace surfscout {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

Pose4 toPose(const ob::State* state) {
  const auto* compound = state->as<ob::CompoundState>();
  const double* p = compound->as<ob::RealVectorStateSpace::StateType>(0)->values;
  Pose4 q;
  q.p_W = Vec3(p[0], p[1], p[2]);
  q.yaw_rad = compound->as<ob::SO2StateSpace::StateType>(1)->value;
  return q;
}

void writePose(const Pose4& q, ob::State* state) {
  auto* compound = state->as<ob::CompoundState>();
  double* p = compound->as<ob::RealVectorStateSpace::StateType>(0)->values;
  for (int i = 0; i < 3; ++i) p[i] = q.p_W[i];
  // SO2's bounds are [-pi, pi); wrapAngle gives (-pi, pi].
  const double yaw = wrapAngle(q.yaw_rad);
  compound->as<ob::SO2StateSpace::StateType>(1)->value =
      yaw >= std::numbers::pi ? yaw - 2.0 * std::numbers::pi : yaw;
}

/// R^3 x SO2 with the steering described at the top of this file.
class SteeredPoseSpace final : public ob::CompoundStateSpace {
 public:
  explicit SteeredPoseSpace(const Aabb& region) {
    auto position = std::make_shared<ob::RealVectorStateSpace>(3);
    ob::RealVectorBounds bounds(3);
    for (int i = 0; i < 3; ++i) {
      bounds.setLow(i, region.min[i]);
      bounds.setHigh(i, region.max[i]);
    }
    position->setBounds(bounds);
    addSubspace(position, 1.0);
    addSubspace(std::make_shared<ob::SO2StateSpace>(), 0.0);
    lock();
  }

  void interpolate(const ob::State* from, const ob::State* to, double t,
                   ob::State* state) const override {
    ob::CompoundStateSpace::interpolate(from, to, t, state);
    if (t > 0.0) {
      state->as<ob::CompoundState>()->as<ob::SO2StateSpace::StateType>(1)->value =
          to->as<ob::CompoundState>()->as<ob::SO2StateSpace::StateType>(1)->value;
    }
  }
  // hasSymmetricInterpolate() stays true although the yaw step is one-sided:
  // RRT* reads it only to reuse a motion's validity for the reverse motion, and
  // a segment here is free both ways or neither (false would only cost checks
  // and a warning on every tree).
};

/// Uniform configurations in the region from the plugin's Rng; counts its draws,
/// which for RRT and RRT* are their iterations (the attempt budget).
class RngStateSampler final : public ob::StateSampler {
 public:
  RngStateSampler(const ob::StateSpace* space, Rng& rng, const Aabb& region, long long& draws)
      : ob::StateSampler(space), rng_(rng), region_(region), draws_(draws) {}

  void sampleUniform(ob::State* state) override {
    ++draws_;
    // One statement per draw: the order of the draws must not depend on the
    // compiler's argument evaluation order.
    Pose4 q;
    q.p_W.x() = rng_.uniform(region_.min.x(), region_.max.x());
    q.p_W.y() = rng_.uniform(region_.min.y(), region_.max.y());
    q.p_W.z() = rng_.uniform(region_.min.z(), region_.max.z());
    q.yaw_rad = rng_.uniform(-std::numbers::pi, std::numbers::pi);
    writePose(q, state);
  }
  // RRT and RRT* draw uniform samples only. Refusing the other kinds loudly
  // beats falling back to OMPL's unseeded global RNG.
  void sampleUniformNear(ob::State*, const ob::State*, double) override {
    throw ompl::Exception("ompl_rrt: the state sampler draws uniform samples only");
  }
  void sampleGaussian(ob::State*, const ob::State*, double) override {
    throw ompl::Exception("ompl_rrt: the state sampler draws uniform samples only");
  }

 private:
  Rng& rng_;
  Aabb region_;
  long long& draws_;
};

class FreeStateChecker final : public ob::StateValidityChecker {
 public:
  FreeStateChecker(ob::SpaceInformation* si, const CollisionChecker& checker, UnknownPolicy unknown)
      : ob::StateValidityChecker(si), checker_(checker), unknown_(unknown) {}

  bool isValid(const ob::State* state) const override {
    return checker_.isFree(toPose(state), unknown_);
  }

 private:
  const CollisionChecker& checker_;
  UnknownPolicy unknown_;
};

class FreeSegmentValidator final : public ob::MotionValidator {
 public:
  FreeSegmentValidator(ob::SpaceInformation* si, const CollisionChecker& checker,
                       UnknownPolicy unknown, const Aabb& region)
      : ob::MotionValidator(si), checker_(checker), unknown_(unknown), region_(region) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const Pose4 b = toPose(s2);
    // OMPL's own bounds test allows an epsilon outside; the contract does not.
    const bool free = region_.contains(b.p_W) && checker_.isSegmentFree(toPose(s1), b, unknown_);
    ++(free ? valid_ : invalid_);
    return free;
  }
  // The checker judges a segment as a whole, so the last valid state known on a
  // blocked one is its start.
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    if (last_valid.first != nullptr) si_->copyState(last_valid.first, s1);
    last_valid.second = 0.0;
    return false;
  }

 private:
  const CollisionChecker& checker_;
  UnknownPolicy unknown_;
  Aabb region_;
};

/// There is no goal: the tree is the product, so the planner runs until the
/// termination condition.
class NoGoal final : public ob::Goal {
 public:
  using ob::Goal::Goal;
  bool isSatisfied(const ob::State*) const override { return false; }
};

/// RRT or RRT* with its tree size visible: the node budget is checked on every
/// iteration, where building PlannerData would cost O(tree).
template <class Base>
class SizedTreePlanner final : public Base {
 public:
  using Base::Base;
  std::size_t treeSize() const { return this->nn_ ? this->nn_->size() : 0; }
};

struct TreePlanner {
  ob::PlannerPtr planner;
  std::function<std::size_t()> tree_size;
};

/// Set up and ready to solve: setNearestNeighbors() already runs setup()
/// unless the planner defers it (RRT* before its problem is known).
template <class Base>
TreePlanner makePlanner(const ob::SpaceInformationPtr& si, const ob::ProblemDefinitionPtr& problem,
                        double range_m) {
  auto planner = std::make_shared<SizedTreePlanner<Base>>(si);
  planner->setRange(range_m);
  if constexpr (std::is_same_v<Base, og::RRTstar>) {
    // Rewire within a radius capped by the range, not to the k nearest (which
    // may lie farther): every edge stays at most edge_length_m long.
    planner->setKNearest(false);
  }
  planner->setProblemDefinition(problem);
  planner->template setNearestNeighbors<ompl::NearestNeighborsLinear>();
  if (!planner->isSetup()) planner->setup();
  return TreePlanner{planner, [raw = planner.get()] { return raw->treeSize(); }};
}

class OmplSampler final : public Sampler {
 public:
  explicit OmplSampler(const ParamSet& params)
      : lifecycle_("ompl_rrt"),
        edge_length_m_(params.getDouble("edge_length_m")),
        rrt_star_(params.getString("algorithm") == "rrtstar"),
        attempts_per_node_(params.getInt("max_attempts_per_node")),
        rng_(0) {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  }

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

    auto space = std::make_shared<SteeredPoseSpace>(region);
    long long draws = 0;
    space->setStateSamplerAllocator([this, region, &draws](const ob::StateSpace* s) {
      return std::make_shared<RngStateSampler>(s, rng_, region, draws);
    });

    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker(
        std::make_shared<FreeStateChecker>(si.get(), *checker_, request.unknown));
    si->setMotionValidator(
        std::make_shared<FreeSegmentValidator>(si.get(), *checker_, request.unknown, region));
    si->setup();

    auto problem = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(space);
    writePose(request.root, start.get());
    problem->addStartState(start);
    problem->setGoal(std::make_shared<NoGoal>(si));
    if (rrt_star_) {
      // Set explicitly: RRT* would otherwise pick path length itself, and say so.
      problem->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
    }

    TreePlanner tree_planner = rrt_star_ ? makePlanner<og::RRTstar>(si, problem, edge_length_m_)
                                         : makePlanner<og::RRT>(si, problem, edge_length_m_);

    const auto max_nodes = static_cast<std::size_t>(std::max(1, request.max_nodes));
    // Attempts are bounded so a blocked region ends in kNoSample, not a spin.
    const long long max_attempts = attempts_per_node_ * std::max(1, request.max_nodes);
    const auto tree_full = [&] { return tree_planner.tree_size() >= max_nodes; };
    const auto attempts_spent = [&] { return draws >= max_attempts; };
    tree_planner.planner->solve(ob::plannerOrTerminationCondition(
        ob::PlannerTerminationCondition([&] { return tree_full() || attempts_spent(); }),
        ob::timedPlannerTerminationCondition(request.budget_s)));
    const bool timed_out = !tree_full() && !attempts_spent();

    readTree(*tree_planner.planner, si, request.root, tree);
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
  /// Breadth-first from the start vertex, so parents precede children even
  /// after RRT* rewired the tree. The root keeps the request's pose exactly.
  static void readTree(const ob::Planner& planner, const ob::SpaceInformationPtr& si,
                       const Pose4& root, SampleTree& tree) {
    ob::PlannerData data(si);
    planner.getPlannerData(data);
    std::vector<unsigned int> vertex_of_node{data.getStartIndex(0)};
    tree.nodes.push_back(TreeNode{root, -1, 0.0});
    std::vector<unsigned int> children;
    for (std::size_t node = 0; node < vertex_of_node.size(); ++node) {
      data.getEdges(vertex_of_node[node], children);
      for (const unsigned int child : children) {
        const TreeNode& parent = tree.nodes[node];
        const Pose4 q = toPose(data.getVertex(child).getState());
        tree.nodes.push_back(TreeNode{q, static_cast<int>(node),
                                      parent.path_length_m + (q.p_W - parent.q.p_W).norm()});
        vertex_of_node.push_back(child);
      }
    }
  }

  Lifecycle lifecycle_;
  double edge_length_m_;
  bool rrt_star_;
  long long attempts_per_node_;
  const CollisionChecker* checker_ = nullptr;  // not owned; outlives the sampler
  Rng rng_;
};

}  // namespace
}  // namespace surfscout

SURFSCOUT_PLUGIN(registry) {
  using surfscout::ParamSpecs;
  ParamSpecs specs;
  specs.real("edge_length_m", 1.0, 0.05, 20.0, "m", "Longest tree edge, in position (OMPL's range)")
      .text("algorithm", "rrt", {"rrt", "rrtstar"},
            "OMPL geometric planner growing the tree: RRT, or RRT* (rewired to shorten branches)")
      .integer("max_attempts_per_node", 30, 1, 100000, "",
               "Samples tried per requested node before giving up (bounds blocked regions)");
  registry.add<surfscout::Sampler>(
      "ompl_rrt", "OMPL's RRT or RRT* over (x, y, z, yaw) inside a region, edges collision-checked",
      specs,
      [](const surfscout::ParamSet& p) { return std::make_unique<surfscout::OmplSampler>(p); });
}
