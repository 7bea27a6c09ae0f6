// The mission's wiring on its own: the config's slots built and set up in
// order on the built-in plugins, the camera mounted where the URDF puts it,
// and every call into a plugin named by its slot when it fails.
#include "surfscout/sim/mission_plugins.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sim/experiment_schema.hpp"
#include "surfscout/sim/robot.hpp"

namespace surfscout {
namespace {

using ::testing::HasSubstr;

class MissionPluginsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    host_.loadDirectory(SURFSCOUT_PLUGIN_DIR);
    ASSERT_TRUE(host_.errors().empty()) << host_.errors().front().reason;
    config_ = loadConfigText("scene: {mesh: builtin:quick}\nplanner: {type: rh_nbv}\n", "t.yaml",
                             {}, experimentSchema(), host_);
    scene_ = buildScene(config_.root.getSection("scene"));
    robot_ = loadRobot(config_.root.getSection("robot"));
  }

  PluginHost host_;
  LoadedConfig config_;
  Scene scene_;
  RobotModel robot_;
};

TEST_F(MissionPluginsTest, SetsUpTheWorldAndMountsTheCameraWhereTheUrdfPutsIt) {
  MissionPlugins plugins(config_.root, host_.registry());
  plugins.setUpWorld(scene_, robot_, Rng(1));
  EXPECT_TRUE(plugins.sensorModel().T_B_C.isApprox(robot_.T_B_C));
  EXPECT_GT(plugins.sensorModel().max_range_m, 0.0);
  EXPECT_DOUBLE_EQ(plugins.framePeriodS(), 1.0 / plugins.sensor().rateHz());
  EXPECT_GT(plugins.map().resolution(), 0.0);
  EXPECT_TRUE(plugins.checker().isFree(scene_.start, UnknownPolicy::kFree));
  plugins.setUpPlanner(scene_, robot_, Rng(1));
  EXPECT_TRUE(plugins.planner().statistics().count("plan_latency_count") == 0 ||
              plugins.planner().statistics().at("plan_latency_count") == 0.0);
}

TEST_F(MissionPluginsTest, ACallThatFailsIsNamedBySlotPluginAndCall) {
  const MissionPlugins plugins(config_.root, host_.registry());
  try {
    plugins.call("planner", "plan()", []() -> int { throw std::out_of_range("index 9"); });
    FAIL() << "no exception";
  } catch (const PluginFailure& e) {
    EXPECT_STREQ(e.what(), "planner 'rh_nbv': plan() threw: index 9");
  }
  // Bad input passes through as itself: the user's to fix, not the plugin's.
  EXPECT_THROW(plugins.call("map", "setup()", [] { throw ParamError("map.resolution_m"); }),
               ParamError);
}

TEST_F(MissionPluginsTest, ConstructsEveryChosenPluginNestedOnesIncluded) {
  EXPECT_NO_THROW(constructPlugins(config_, host_.registry()));
  const std::string library =
      std::string(SURFSCOUT_TEST_PLUGIN_DIR) + "/libtest_throwing_sampler.so";
  PluginHost host;
  host.loadDirectory(SURFSCOUT_PLUGIN_DIR);
  const LoadedConfig nested = loadConfigText(
      "plugin_paths: [" + library +
          "]\nplanner: {type: rh_nbv, sampler: {type: test_constructor_throwing_sampler}}\n",
      "nested.yaml", {}, experimentSchema(), host);
  try {
    constructPlugins(nested, host.registry());
    FAIL() << "the nested sampler's constructor did not run";
  } catch (const PluginFailure& e) {
    EXPECT_THAT(e.what(), HasSubstr("planner.sampler 'test_constructor_throwing_sampler': "
                                    "construction threw: probe constructor failure"));
  }
}

}  // namespace
}  // namespace surfscout
