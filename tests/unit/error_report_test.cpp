// One error hierarchy: the base class of an error, not the order of catch
// clauses, decides the message `surfscout` prints and its exit code, and
// which errors a plugin call lets through unchanged.
#include "surfscout/host/error_report.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "surfscout/eval/ground_truth.hpp"
#include "surfscout/experiments/sweep.hpp"
#include "surfscout/host/config.hpp"
#include "surfscout/host/plugin_failure.hpp"
#include "surfscout/sdk/lifecycle.hpp"
#include "surfscout/sdk/ply.hpp"
#include "surfscout/sdk/registry.hpp"
#include "surfscout/sim/results_folder.hpp"
#include "surfscout/sim/robot.hpp"

namespace surfscout {
namespace {

template <class E>
ErrorReport reportOf(const E& error) {
  return describeError(std::make_exception_ptr(error));
}

TEST(ErrorReport, EveryBadInputExitsTwoWithItsKind) {
  EXPECT_EQ(reportOf(SceneError("m")).message(), "scene error: m");
  EXPECT_EQ(reportOf(GroundTruthError("m")).message(), "scene error: m");
  EXPECT_EQ(reportOf(RobotError("m")).message(), "robot error: m");
  EXPECT_EQ(reportOf(RegistryError("m")).message(), "plugin error: m");
  EXPECT_EQ(reportOf(ParamError("m")).message(), "config error: m");
  EXPECT_EQ(reportOf(ResultsFolderError("m")).message(), "--out: m");
  EXPECT_EQ(reportOf(PlyError("m")).message(), "PLY error: m");
  EXPECT_EQ(reportOf(SweepError("m")).message(), "m");
  const ConfigError config({Diagnostic{"c.yaml", 3, 5, "planner.lambda", "-1", "number >= 0"}});
  EXPECT_EQ(reportOf(config).message(), config.what());
  for (const auto& report :
       {reportOf(SceneError("m")), reportOf(RobotError("m")), reportOf(RegistryError("m")),
        reportOf(ParamError("m")), reportOf(ResultsFolderError("m")), reportOf(PlyError("m")),
        reportOf(SweepError("m")), reportOf(config)}) {
    EXPECT_EQ(report.exit_code, kExitBadInput) << report.message();
  }
}

TEST(ErrorReport, MisuseAndPluginFailuresExitThree) {
  const ErrorReport access = reportOf(ParamAccessError("planner: reads 'x'"));
  EXPECT_EQ(access.message(), "plugin failure: planner: reads 'x'");
  EXPECT_EQ(access.exit_code, kExitRunFailed);
  EXPECT_EQ(reportOf(LifecycleError("plan() before setup()")).exit_code, kExitRunFailed);
  const ErrorReport failure = reportOf(PluginFailure("planner 'x': plan() threw: boom"));
  EXPECT_EQ(failure.message(), "plugin failure: planner 'x': plan() threw: boom");
  EXPECT_EQ(failure.exit_code, kExitRunFailed);
  const ErrorReport other = reportOf(std::runtime_error("disk full"));
  EXPECT_EQ(other.message(), "error: disk full");
  EXPECT_EQ(other.exit_code, kExitRunFailed);
  const ErrorReport odd = describeError(std::make_exception_ptr(42));
  EXPECT_EQ(odd.exit_code, kExitRunFailed);
  EXPECT_NE(odd.message().find("not a std::exception"), std::string::npos);
}

TEST(CallPlugin, BadInputAndMisusePassThroughEverythingElseIsNamed) {
  const auto name = [] { return std::string("planner 'p': plan()"); };
  EXPECT_THROW(callPlugin(name, [] { throw ParamError("rule"); }), ParamError);
  EXPECT_THROW(callPlugin(name, [] { throw ParamAccessError("undeclared"); }), ParamAccessError);
  EXPECT_THROW(callPlugin(name, [] { throw LifecycleError("order"); }), LifecycleError);
  try {
    callPlugin(name, [] { throw std::out_of_range("index 7"); });
    FAIL() << "no exception";
  } catch (const PluginFailure& e) {
    EXPECT_STREQ(e.what(), "planner 'p': plan() threw: index 7");
  }
  try {
    callPlugin(name, [] { throw 7; });
    FAIL() << "no exception";
  } catch (const PluginFailure& e) {
    EXPECT_STREQ(e.what(), "planner 'p': plan() threw an exception that is not a std::exception");
  }
  EXPECT_EQ(callPlugin(name, [] { return 5; }), 5);
}

}  // namespace
}  // namespace surfscout
