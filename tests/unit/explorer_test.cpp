// The sbe / online_insp planners' parameters as users meet them in YAML, and
// the latency summary their statistics use.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "surfscout/config.hpp"
#include "surfscout/experiment.hpp"
#include "surfscout/interfaces/planner.hpp"
#include "surfscout/plugin_host.hpp"
#include "surfscout/timing.hpp"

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

}  // namespace
}  // namespace surfscout
