// The sbe / online_insp planners' parameters as users meet them in YAML, and
// the latency summary their statistics use.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/interfaces/planner.hpp"
#include "surfscout/sdk/random.hpp"
#include "surfscout/sdk/timing.hpp"
#include "surfscout/sim/mission.hpp"
#include "surfscout/testing/checker_double.hpp"
#include "surfscout/testing/grid_map_double.hpp"
#include "surfscout/testing/sensor_model_double.hpp"

namespace surfscout {
namespace {

using testing::HasSubstr;

TEST(LatencyRecorder, NearestRankQuantiles) {
  LatencyRecorder latency;
  EXPECT_EQ(latency.summary("x"), (std::map<std::string, double>{{"x_count", 0}}));
  for (int i = 20; i >= 1; --i) latency.add(i);
  const auto s = latency.summary("replan");
  EXPECT_EQ(s.at("replan_count"), 20);
  EXPECT_EQ(s.at("replan_median_s"), 10);
  EXPECT_EQ(s.at("replan_p95_s"), 19);
  EXPECT_EQ(s.at("replan_max_s"), 20);
}

class ExplorerConfig : public testing::Test {
 protected:
  void SetUp() override { host_.loadDefaultPaths(); }

  LoadedConfig load(const std::string& planner_yaml) {
    return loadConfigText("scene:\n  mesh: builtin:quick\nplanner:\n" + planner_yaml, "test.yaml",
                          {}, experimentSchema(), host_);
  }

  std::string firstError(const std::string& planner_yaml) {
    try {
      load(planner_yaml);
    } catch (const ConfigError& e) {
      return e.diagnostics().front().format();
    }
    return "";
  }

  PluginHost host_;
};

TEST_F(ExplorerConfig, TableOneDefaults) {
  const LoadedConfig config = load("  type: sbe\n");
  const ParamSet& p = *config.root.getPlugin("planner").params;
  EXPECT_EQ(p.getList("sector_size_m"), (std::vector<double>{10, 10, 5}));
  EXPECT_EQ(p.getDouble("lambda"), 0.5);
  EXPECT_EQ(p.getDouble("d_sample_m"), 1.5);
  EXPECT_EQ(p.getInt("front_threshold"), 100);
  EXPECT_EQ(p.getDouble("adjacency_resolution_m"), 2.4);
  EXPECT_EQ(p.getDouble("min_incidence_deg"), 60);
  EXPECT_EQ(p.getDouble("cluster_distance_m"), 1.0);
  EXPECT_EQ(p.getDouble("cluster_angle_deg"), 30);
  EXPECT_EQ(p.getPlugin("analysis").params->getDouble("low_conf_threshold"), 0.4);
  EXPECT_EQ(p.getPlugin("sampler").params->getDouble("edge_length_m"), 1.0);
  EXPECT_EQ(p.getPlugin("gtsp_solver").type, "gtsp_two_opt");
}

TEST_F(ExplorerConfig, OnlineInspHasNoSectorOrSurfaceKeys) {
  EXPECT_THAT(firstError("  type: online_insp\n  sector_size_m: [5, 5, 5]\n"),
              HasSubstr("planner.sector_size_m"));
  EXPECT_THAT(firstError("  type: online_insp\n  use_surface_part: true\n"),
              HasSubstr("planner.use_surface_part"));
}

TEST_F(ExplorerConfig, OutOfRangeAndCrossParameterErrorsNameTheKey) {
  EXPECT_THAT(firstError("  type: sbe\n  min_incidence_deg: 120\n"),
              HasSubstr("planner.min_incidence_deg"));
  const LoadedConfig config =
      load("  type: sbe\n  goal_tree_nodes: 50\n  max_goal_tree_nodes: 20\n");
  try {
    host_.registry().create<Planner>(config.root.getPlugin("planner"));
    FAIL() << "expected a ParamError";
  } catch (const ParamError& e) {
    EXPECT_THAT(e.what(), HasSubstr("max_goal_tree_nodes = 20"));
    EXPECT_THAT(e.what(), HasSubstr("goal_tree_nodes (50)"));
  }
}

/// Two sectors side by side (x 0-10 and 10-20 m) on a GridMap; the robot is a
/// 0.35 m sphere that must lie in known-free cells.
class ExplorerBehaviour : public testing::Test {
 protected:
  const Aabb kBox{Vec3(0, 0, 0), Vec3(20, 10, 5)};

  void SetUp() override {
    host_.loadDefaultPaths();
    map_.setup(kBox);
    checker_ = std::make_unique<conformance::PredicateChecker>(kBox, [this](const Vec3& p) {
      for (const Vec3& d : {Vec3(0, 0, 0), Vec3(0.35, 0, 0), Vec3(-0.35, 0, 0), Vec3(0, 0.35, 0),
                            Vec3(0, -0.35, 0), Vec3(0, 0, 0.35), Vec3(0, 0, -0.35)}) {
        if (map_.state(p + d) != CellState::kFree) return false;
      }
      return true;
    });
  }

  /// The planner with its defaults; tree_nodes > 0 caps its goal tree.
  std::unique_ptr<Planner> make(const std::string& name, long long tree_nodes = 0) {
    std::map<std::string, ParamValue> changes;
    if (tree_nodes > 0) {
      changes["goal_tree_nodes"] = tree_nodes;
      changes["max_goal_tree_nodes"] = tree_nodes;
    }
    return make(name, changes);
  }

  std::unique_ptr<Planner> make(const std::string& name,
                                const std::map<std::string, ParamValue>& changes) {
    PluginChoice choice = defaultChoice(host_.registry(), "planner", name);
    auto params = std::make_shared<ParamSet>(*choice.params);
    for (const auto& [key, value] : changes) params->values[key] = value;
    choice.params = params;
    auto planner = host_.registry().create<Planner>(choice);
    PlannerContext context;
    context.registry = &host_.registry();
    context.map = &map_;
    context.checker = checker_.get();
    context.sensor = conformance::forwardDepthCamera();
    context.box_W = kBox;
    context.rng = Rng(3);
    planner->setup(context);
    return planner;
  }

  /// A large unknown block at the far end (x 17-20 m), hidden from poses near
  /// the start by a wall that leaves a way round at its end (y > 8.5 m).
  void hideUnknownBlockBehindAWall() {
    map_.fill(Aabb{Vec3(17, 0, 0), Vec3(20, 10, 5)}, CellState::kUnknown);
    map_.fill(Aabb{Vec3(15.5, 0, 0), Vec3(16.1, 8.5, 5)}, CellState::kOccupied);
  }

  /// plan() from the start until it gives a path, three calls at most (a
  /// goal search that finds nothing answers kFailed and may be asked again).
  PlanResult firstPath(Planner& planner) {
    PlanResult plan;
    for (int i = 0; i < 3 && plan.status != PlanStatus::kPath; ++i) plan = planner.plan(start_);
    return plan;
  }

  PluginHost host_;
  conformance::GridMap map_{0.3};
  std::unique_ptr<conformance::PredicateChecker> checker_;
  const Pose4 start_{Vec3(2.25, 5.25, 2.25), 0.0};
};

TEST_F(ExplorerBehaviour, GoalLeadsTowardsTheNextSector) {
  map_.fill(Aabb{Vec3(0, 0, 0), Vec3(10, 10, 5)}, CellState::kFree);  // east sector unknown
  auto planner = make("sbe");
  const PlanResult plan = planner->plan(start_);
  ASSERT_EQ(plan.status, PlanStatus::kPath) << plan.message;
  EXPECT_THAT(plan.message, HasSubstr("sector 1 via 0"));
  ASSERT_EQ(plan.waypoints.size(), 1u);
  EXPECT_TRUE(checker_->isSegmentFree(start_, plan.waypoints[0], UnknownPolicy::kBlocked));
  const auto stats = planner->statistics();
  EXPECT_EQ(stats.at("goals"), 1);
  EXPECT_EQ(stats.at("sectors_visited"), 1);
  EXPECT_EQ(stats.at("replan_latency_count"), 1);
  EXPECT_EQ(stats.at("surface_part_active"), 0);  // no surface model in the context
}

/// The legs of the plan() calls from the start while the map stays as it is
/// (the robot teleported to each waypoint), with their modes.
std::vector<std::pair<Pose4, std::string>> flyPlan(Planner& planner, Pose4 q, int calls) {
  std::vector<std::pair<Pose4, std::string>> legs;
  for (int i = 0; i < calls; ++i) {
    const PlanResult plan = planner.plan(q);
    if (plan.status != PlanStatus::kPath) break;
    for (const Pose4& w : plan.waypoints) legs.emplace_back(w, plan.mode);
    q = plan.waypoints.back();
  }
  return legs;
}

TEST_F(ExplorerBehaviour, LegsAreLabelledAndHeadedForTheUnknownWithinTheYawRate) {
  // The relocation of RelocatesToAFrontierOutOfTheTreesReach: a long flight
  // round a wall to the unknown behind it.
  map_.fill(kBox, CellState::kFree);
  hideUnknownBlockBehindAWall();
  const auto fly = [&](bool headings) {
    auto planner =
        make("online_insp",
             {{"plan_headings", headings}, {"goal_tree_nodes", 4LL}, {"max_goal_tree_nodes", 4LL}});
    return flyPlan(*planner, start_, 40);
  };
  const auto with = fly(true);
  const auto without = fly(false);
  ASSERT_GT(with.size(), 2u);
  ASSERT_GT(without.size(), 2u);
  EXPECT_TRUE(std::any_of(with.begin(), with.end(), [](const auto& leg) {
    return leg.second == "relocation";
  })) << "the last legs lead to the relocation goal";
  const SensorModel sensor = conformance::forwardDepthCamera();
  double longest_with = 0, longest_without = 0, seen_with = 0, seen_without = 0;
  Pose4 from = start_;
  for (const auto& [q, mode] : with) {
    EXPECT_THAT((std::vector<std::string>{"goal_flight", "frontier_views", "relocation"}),
                testing::Contains(mode));
    longest_with = std::max(longest_with, (q.p_W - from.p_W).norm());
    seen_with += map_.visibleUnknownVolume(q, sensor, kBox);
    from = q;
  }
  from = start_;
  for (const auto& [q, mode] : without) {
    longest_without = std::max(longest_without, (q.p_W - from.p_W).norm());
    seen_without += map_.visibleUnknownVolume(q, sensor, kBox);
    from = q;
  }
  // Legs are split every heading_spacing_m (1.5 m), so none reaches 3 m.
  EXPECT_LT(longest_with, 3.0);
  EXPECT_GT(longest_without, 3.0) << "the scene must have a long leg for the split to show";
  EXPECT_GT(seen_with / static_cast<double>(with.size()),
            seen_without / static_cast<double>(without.size()))
      << "waypoints facing the unknown see more of it on average";
}

TEST_F(ExplorerBehaviour, ATrappedRobotRetriesWithoutGivingUpSectors) {
  // Only a pocket around the start is known free: no tree edge can leave it.
  map_.fill(Aabb{start_.p_W - Vec3::Constant(0.5), start_.p_W + Vec3::Constant(0.5)},
            CellState::kFree);
  auto planner = make("sbe");
  for (int i = 0; i < 2; ++i) {
    const PlanResult plan = planner->plan(start_);
    EXPECT_EQ(plan.status, PlanStatus::kFailed);
    EXPECT_THAT(plan.message, HasSubstr("goal search"));
  }
  const auto stats = planner->statistics();
  EXPECT_EQ(stats.at("sectors_visited"), 1);  // only the one it is in
  EXPECT_EQ(stats.count("sectors_skipped"), 0u);
}

TEST_F(ExplorerBehaviour, RelocatesToAFrontierOutOfTheTreesReach) {
  // All known free but a far pocket of unknown behind a wall that hides it
  // from every pose near the start: a small tree sees nothing, the frontier
  // is reachable round the wall's end.
  map_.fill(kBox, CellState::kFree);
  hideUnknownBlockBehindAWall();
  auto planner = make("online_insp", 4);
  const PlanResult plan = firstPath(*planner);
  ASSERT_EQ(plan.status, PlanStatus::kPath) << plan.message;
  const auto stats = planner->statistics();
  ASSERT_EQ(stats.count("relocations"), 1u) << plan.message;
  EXPECT_EQ(stats.at("relocations"), 1);
  EXPECT_THAT(plan.message, HasSubstr("relocation to a frontier"));
}

TEST_F(ExplorerBehaviour, GlobalPhaseSkipsLeftoversForALargeFrontier) {
  // One sector, the one the robot is in, so the goal search is global at
  // once. Near the start a 3.4 m^3 leftover of unknown space is in plain view;
  // behind a wall far away lies a large unknown region.
  map_.fill(kBox, CellState::kFree);
  map_.fill(Aabb{Vec3(3.5, 4.5, 1.5), Vec3(5, 6, 3)}, CellState::kUnknown);
  hideUnknownBlockBehindAWall();
  const std::map<std::string, ParamValue> one_sector{
      {"sector_size_m", std::vector<double>{20, 10, 5}},
      {"goal_tree_nodes", 4LL},
      {"max_goal_tree_nodes", 4LL}};
  std::map<std::string, ParamValue> paper = one_sector;
  paper["global_min_gain_m3"] = 0.5;  // the paper's single threshold
  const PlanResult hop = make("sbe", paper)->plan(start_);
  ASSERT_EQ(hop.status, PlanStatus::kPath) << hop.message;
  EXPECT_THAT(hop.message, HasSubstr("global goal"));

  const PlanResult relocation = make("sbe", one_sector)->plan(start_);
  ASSERT_EQ(relocation.status, PlanStatus::kPath) << relocation.message;
  EXPECT_THAT(relocation.message, HasSubstr("relocation to a frontier"));
}

TEST_F(ExplorerBehaviour, RelocationSkipsTheNearFrontierThatShowsTooLittle) {
  // Two reachable unknown regions no small tree sees: a 0.36 m^3 corner
  // pocket near the start (less than min_gain_m3 to see from anywhere) and a
  // large block behind a wall at the far end.
  map_.fill(kBox, CellState::kFree);
  map_.fill(Aabb{Vec3(0, 9.4, 0), Vec3(0.6, 10, 1)}, CellState::kUnknown);
  hideUnknownBlockBehindAWall();
  auto planner = make("online_insp", 4);
  const PlanResult plan = firstPath(*planner);
  ASSERT_EQ(plan.status, PlanStatus::kPath) << plan.message;
  // The message gives the goal's distance: the pocket is about 5 m away, the
  // block's frontier more than 10 m.
  const std::string prefix = "relocation to a frontier ";
  const auto at = plan.message.find(prefix);
  ASSERT_NE(at, std::string::npos) << plan.message;
  EXPECT_GT(std::stod(plan.message.substr(at + prefix.size())), 10.0) << plan.message;
}

TEST_F(ExplorerBehaviour, SectorsHoldingStructureLeadTheOrder) {
  // Four 5 m sectors in a row, all known free but for the hidden block behind
  // the wall in the last: only that one holds structure. The shortest tour
  // tries sectors 1 and 2 first and gives them up (nothing to see there).
  map_.fill(kBox, CellState::kFree);
  hideUnknownBlockBehindAWall();
  std::map<std::string, ParamValue> sectors{{"sector_size_m", std::vector<double>{5, 10, 5}}};
  auto structure_first = make("sbe", sectors);
  const PlanResult plan = firstPath(*structure_first);
  ASSERT_EQ(plan.status, PlanStatus::kPath) << plan.message;
  EXPECT_THAT(plan.message, HasSubstr("sector 3 via 0"));
  EXPECT_EQ(structure_first->statistics().count("sectors_skipped"), 0u);

  sectors["structure_first"] = false;
  auto paper = make("sbe", sectors);
  firstPath(*paper);
  EXPECT_EQ(paper->statistics().at("sectors_skipped"), 2);
}

TEST_F(ExplorerBehaviour, PassedSectorsCountAsVisitedWhenAsked) {
  // Four 5 m sectors in a row; the second plan() finds the robot in sector 2
  // (as after a path through it), which only visit_passed_sectors records.
  map_.fill(kBox, CellState::kFree);
  hideUnknownBlockBehindAWall();
  std::map<std::string, ParamValue> sectors{{"sector_size_m", std::vector<double>{5, 10, 5}}};
  const Pose4 in_sector_2{Vec3(12.25, 5.25, 2.25), 0.0};
  for (const bool passed : {false, true}) {
    sectors["visit_passed_sectors"] = passed;
    auto planner = make("sbe", sectors);
    ASSERT_EQ(firstPath(*planner).status, PlanStatus::kPath);
    EXPECT_EQ(planner->statistics().at("sectors_visited"), 1);
    planner->plan(in_sector_2);
    EXPECT_EQ(planner->statistics().at("sectors_visited"), passed ? 2 : 1) << passed;
  }
}

}  // namespace
}  // namespace surfscout
