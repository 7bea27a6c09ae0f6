#include "surfscout/experiments/sweep_file.hpp"
#include "surfscout/experiments/sweep_plan.hpp"
#include "surfscout/experiments/sweep_runs.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "surfscout/experiments/sweep_summary.hpp"
#include "surfscout/host/plugin_host.hpp"

namespace surfscout {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "surfscout_sweep_test_XXXXXX").string();
    path_ = ::mkdtemp(pattern.data());
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path file = path_ / name;
    fs::create_directories(file.parent_path());
    std::ofstream(file) << text;
    return file;
  }

 private:
  fs::path path_;
};

/// Config files for scenes a, b and planners p, q: their content is not read
/// unless validateSweepConfigs is called.
void writeConfigs(const TempDir& dir) {
  for (const char* name : {"a_p.yaml", "a_q.yaml", "b_p.yaml", "b_q.yaml"}) dir.write(name, "");
}

std::vector<std::string> formatted(const ConfigError& e) {
  std::vector<std::string> out;
  for (const auto& d : e.diagnostics()) out.push_back(d.format());
  return out;
}

std::vector<std::string> errorsOf(const std::string& text, const TempDir& dir) {
  try {
    loadSweepText(text, "s.yaml", dir.path());
  } catch (const ConfigError& e) {
    return formatted(e);
  }
  ADD_FAILURE() << "expected a ConfigError";
  return {};
}

TEST(Sweep, ExpandsScenesPlannersSeedsInOrder) {
  const TempDir dir;
  writeConfigs(dir);
  const Sweep sweep = loadSweepText(
      "name: t\n"
      "config: '{scene}_{planner}.yaml'\n"
      "scenes: [a, {name: b, label: Scene B}]\n"
      "planners:\n  - p\n  - q\n"
      "seeds: {from: 3, to: 5}\n",
      "s.yaml", dir.path());
  EXPECT_EQ(sweep.name, "t");
  ASSERT_EQ(sweep.runs.size(), 2u * 2u * 3u);
  EXPECT_EQ(sweep.scenes[0].label, "a");
  EXPECT_EQ(sweep.scenes[1].label, "Scene B");
  EXPECT_THAT(sweep.seeds, ElementsAre(3, 4, 5));
  const SweepRun& first = sweep.runs.front();
  EXPECT_EQ(first.index, 0u);
  EXPECT_EQ(first.dir, fs::path("runs/a/p/seed_3"));
  EXPECT_EQ(first.config, dir.path() / "a_p.yaml");
  const SweepRun& fourth = sweep.runs[3];
  EXPECT_EQ(fourth.planner, "q");
  EXPECT_EQ(fourth.seed, 3);
  const SweepRun& last = sweep.runs.back();
  EXPECT_EQ(last.index, 11u);
  EXPECT_EQ(last.dir, fs::path("runs/b/q/seed_5"));
  EXPECT_EQ(last.config, dir.path() / "b_q.yaml");
}

TEST(Sweep, SetsApplyToEveryRunAndVariantsMultiplyThem) {
  const TempDir dir;
  writeConfigs(dir);
  const Sweep sweep = loadSweepText(
      "name: t\nconfig: 'a_{planner}.yaml'\nscenes: [a]\nplanners: [p]\nseeds: [7, 2]\n"
      "set:\n  run:\n    max_time_s: 60\n  scene.start: [1, 2, 3, 0]\n"
      "overrides:\n  slow: {planner.lambda: 0.1}\n  fast: {planner.lambda: 0.9}\n",
      "s.yaml", dir.path());
  ASSERT_EQ(sweep.runs.size(), 4u);
  const SweepRun& run = sweep.runs[1];
  EXPECT_EQ(run.variant, "slow");
  EXPECT_EQ(run.seed, 2);
  EXPECT_EQ(run.dir, fs::path("runs/a/p/slow/seed_2"));
  ASSERT_EQ(run.sets.size(), 3u);
  EXPECT_EQ(run.sets[0].path, "run.max_time_s");
  EXPECT_EQ(run.sets[0].value, "60");
  EXPECT_EQ(run.sets[1].path, "scene.start");
  EXPECT_EQ(run.sets[1].value, "[1, 2, 3, 0]");
  EXPECT_EQ(run.sets[2].value, "0.1");
  EXPECT_EQ(sweep.runs[2].variant, "fast");
  EXPECT_THAT(runArguments(run, "/o"),
              ElementsAre("run", (dir.path() / "a_p.yaml").string(), "--seed", "2", "--out", "/o",
                          "--no-progress", "--set", "run.max_time_s=60", "--set",
                          "scene.start=[1, 2, 3, 0]", "--set", "planner.lambda=0.1"));
}

TEST(Sweep, ReportsEveryMistakeWithItsPlace) {
  const TempDir dir;
  writeConfigs(dir);
  const auto errors = errorsOf(
      "name: t\n"
      "config: '{scene}_{planner}.yaml'\n"
      "scenes: [a, b/c]\n"
      "planners: [p, p]\n"
      "seeds: [1, -2, x]\n"
      "sed: 3\n"
      "overrides: {fast: 3}\n"
      "paper:\n  values:\n    a:\n      p: {coverage_percent: 90}\n      z: {coverage_pct: 9}\n",
      dir);
  EXPECT_THAT(
      errors,
      ElementsAre(
          "s.yaml:6:1: sed: unknown key; known: name, config, scenes, planners, seeds, set, "
          "overrides, paper, notes",
          "s.yaml:3:13: scenes[1] = b/c: a name of letters, digits, '_', '-' and '.', not "
          "starting with '.'",
          "s.yaml:4:15: planners[1] = p: listed twice",
          "s.yaml:5:12: seeds[1] = -2: expected an integer seed in [0, 2^53]",
          "s.yaml:5:16: seeds[2] = x: expected an integer seed in [0, 2^53]",
          "s.yaml:7:19: overrides.fast = 3: expected a map of config keys to values",
          "s.yaml:11:11: paper.values.a.p.coverage_percent: unknown metric; known: "
          "completion_time_min, path_length_m, coverage_pct, avg_confidence",
          "s.yaml:12:7: paper.values.a.z: not a planner of this sweep; planners: p"));
}

TEST(Sweep, AKeySetTwiceInOneMapIsAnError) {
  const TempDir dir;
  writeConfigs(dir);
  EXPECT_THAT(errorsOf("name: t\nconfig: 'a_p.yaml'\nscenes: [a]\nplanners: [p]\nseeds: [1]\n"
                       "set:\n  run.max_time_s: 5\n  run: {max_time_s: 6}\n",
                       dir),
              ElementsAre("s.yaml:8:21: set.run.max_time_s = 6: 'run.max_time_s' is set twice in "
                          "this map (also at line 7)"));
}

TEST(Sweep, RequiresTheCoreKeys) {
  const TempDir dir;
  const auto errors = errorsOf("notes: [x]\n", dir);
  EXPECT_THAT(errors, ElementsAre("s.yaml:1:1: name: required key is missing",
                                  "s.yaml:1:1: scenes: expected a non-empty list of names",
                                  "s.yaml:1:1: planners: expected a non-empty list of names",
                                  "s.yaml:1:1: seeds: required key is missing",
                                  "s.yaml:1:1: config: required key is missing"));
}

TEST(Sweep, ConfigPatternMustNameEveryAxisWithSeveralValuesAndExist) {
  const TempDir dir;
  writeConfigs(dir);
  EXPECT_THAT(
      errorsOf("name: t\nconfig: 'a_p.yaml'\nscenes: [a]\nplanners: [p, q]\nseeds: [1]\n", dir),
      ElementsAre("s.yaml:2:9: config = a_p.yaml: must contain {planner}: the sweep has several "
                  "planners"));
  EXPECT_THAT(
      errorsOf("name: t\nconfig: '{scene}_{plan}.yaml'\nscenes: [a]\nplanners: [p]\nseeds: [1]\n",
               dir),
      ElementsAre("s.yaml:2:9: config = {scene}_{plan}.yaml: unknown placeholder {plan}; known: "
                  "{scene}, {planner}"));
  const auto missing = errorsOf(
      "name: t\nconfig: '{scene}_{planner}.yaml'\nscenes: [a, c]\nplanners: [p]\n"
      "seeds: [1]\n",
      dir);
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_THAT(missing[0], HasSubstr("no config file " + (dir.path() / "c_p.yaml").string() +
                                    " (scene c, planner p)"));
}

TEST(Sweep, SeedRangeMustBeOrdered) {
  const TempDir dir;
  writeConfigs(dir);
  EXPECT_THAT(
      errorsOf("name: t\nconfig: a_p.yaml\nscenes: [a]\nplanners: [p]\nseeds: {from: 5, to: 2}\n",
               dir),
      ElementsAre("s.yaml:5:22: seeds.to = 2: must be at least seeds.from and span at most 100000 "
                  "seeds"));
}

TEST(Sweep, BadSetValuesPointAtTheSweepFile) {
  const TempDir dir;
  const std::string config = std::string(SURFSCOUT_SOURCE_DIR) + "/configs/quick_rh_nbv.yaml";
  const Sweep sweep = loadSweepText("name: t\nconfig: " + config +
                                        "\nscenes: [quick]\nplanners: [rh_nbv]\nseeds: [1]\n"
                                        "set:\n  planner.lambda: -1\n",
                                    "s.yaml", dir.path());
  PluginHost host;
  host.loadDirectory(SURFSCOUT_PLUGIN_DIR);
  try {
    validateSweepConfigs(sweep, host);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u) << e.what();
    EXPECT_THAT(e.diagnostics()[0].format(),
                HasSubstr("s.yaml:7:19: set.planner.lambda = -1: out of range"));
    EXPECT_THAT(e.diagnostics()[0].format(), HasSubstr("(with config " + config + ")"));
  }
}

TEST(Sweep, PlanRoundTrips) {
  const TempDir dir;
  writeConfigs(dir);
  const Sweep sweep = loadSweepText(
      "name: t\nconfig: '{scene}_p.yaml'\nscenes: [a, {name: b, label: B}]\nplanners: [p]\n"
      "seeds: [1, 2]\nset: {run.max_time_s: 9}\noverrides: {v: {planner.lambda: 0.2}}\n"
      "paper: {source: Table, values: {a: {p: {coverage_pct: 90.5}}}}\nnotes: [a note]\n",
      "s.yaml", dir.path());
  dir.write("out/sweep.json", sweepPlanJson(sweep));
  const Sweep back = readSweepPlan(dir.path() / "out");
  EXPECT_EQ(back.name, sweep.name);
  EXPECT_EQ(back.base_dir, sweep.base_dir);
  EXPECT_EQ(back.scenes[1].label, "B");
  EXPECT_EQ(back.variants[0].sets[0].value, "0.2");
  EXPECT_EQ(back.paper_source, "Table");
  EXPECT_EQ(back.paper.at("a").at("p").at("coverage_pct"), 90.5);
  EXPECT_THAT(back.notes, ElementsAre("a note"));
  ASSERT_EQ(back.runs.size(), sweep.runs.size());
  for (std::size_t i = 0; i < back.runs.size(); ++i) {
    EXPECT_EQ(runArguments(back.runs[i], "/o"), runArguments(sweep.runs[i], "/o"));
    EXPECT_EQ(back.runs[i].dir, sweep.runs[i].dir);
  }
  dir.write("bad/sweep.json", "{\"format\": \"other\"}");
  EXPECT_THROW(readSweepPlan(dir.path() / "bad"), SweepError);
  EXPECT_THROW(readSweepPlan(dir.path() / "none"), SweepError);
}

// sweep.json is a file anyone can edit: its mistakes name the field.
TEST(Sweep, AMalformedPlanNamesTheField) {
  const TempDir dir;
  writeConfigs(dir);
  const Sweep sweep = loadSweepText(
      "name: t\nconfig: 'a_p.yaml'\nscenes: [a]\nplanners: [p]\nseeds: [1, 2]\n"
      "set: {run.max_time_s: 9}\n",
      "s.yaml", dir.path());
  const auto errorOf = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json plan = nlohmann::json::parse(sweepPlanJson(sweep));
    edit(plan);
    dir.write("edited/sweep.json", plan.dump());
    try {
      readSweepPlan(dir.path() / "edited");
    } catch (const SweepError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(errorOf([](auto& plan) { plan["runs"][1]["seed"] = "x"; }),
              AllOf(HasSubstr("sweep.json: runs[1].seed = \"x\": "),
                    HasSubstr("type must be number, but is string")));
  EXPECT_THAT(errorOf([](auto& plan) { plan["runs"][0].erase("dir"); }),
              HasSubstr("sweep.json: runs[0].dir: missing"));
  EXPECT_THAT(errorOf([](auto& plan) { plan["runs"][0]["sets"][0] = "nokey"; }),
              AllOf(HasSubstr("runs[0].sets[0] = \"nokey\""), HasSubstr("key.path=value")));
  EXPECT_THAT(errorOf([](auto& plan) { plan["runs"] = 3; }),
              HasSubstr("sweep.json: runs = 3: expected a list"));
  EXPECT_THAT(errorOf([](auto& plan) { plan["scenes"][0] = "a"; }),
              HasSubstr("sweep.json: scenes[0] = \"a\": expected an object"));
  EXPECT_THAT(errorOf([](auto& plan) { plan["runs"][1]["index"] = 0; }),
              HasSubstr("sweep.json: runs[1].index = 0: runs out of order"));
}

class SweepRuns : public ::testing::Test {
 protected:
  SweepRuns() {
    writeConfigs(dir_);
    sweep_ = loadSweepText(
        "name: t\nconfig: '{scene}_{planner}.yaml'\nscenes: [a]\nplanners: [p, q]\n"
        "seeds: [1, 2]\n"
        "paper:\n  source: the paper\n  values: {a: {p: {completion_time_min: 12.5}}}\n",
        "s.yaml", dir_.path());
    out_ = dir_.path() / "out";
  }

  /// A run as `surfscout run` would leave it.
  void finish(const SweepRun& run, const std::string& metrics) {
    const fs::path partial = prepareRun(out_, run, {"surfscout", "run"});
    std::ofstream(partial / "metrics.json") << metrics;
    ASSERT_TRUE(completeRun(out_, run, true));
  }

  TempDir dir_;
  Sweep sweep_;
  fs::path out_;
};

TEST_F(SweepRuns, ResumeRedoesInterruptedAndFailedRunsOnly) {
  const SweepRun& run = sweep_.runs[0];
  EXPECT_EQ(inspectRun(out_, run), RunState::kNotStarted);

  const fs::path partial = prepareRun(out_, run, {"surfscout", "run"});
  EXPECT_EQ(partial, out_ / "runs/a/p/.seed_1.partial");
  EXPECT_TRUE(fs::exists(partial / "run.json"));
  EXPECT_EQ(inspectRun(out_, run), RunState::kInterrupted);

  // Killed after writing some files but before metrics: nothing finished.
  std::ofstream(partial / "trajectory.csv") << "t_s\n";
  EXPECT_FALSE(completeRun(out_, run, true));
  EXPECT_FALSE(fs::exists(finalRunDir(out_, run)));
  EXPECT_TRUE(fs::exists(failedRunDir(out_, run) / "trajectory.csv"));
  EXPECT_EQ(inspectRun(out_, run), RunState::kFailed);

  // The retry starts clean.
  const fs::path again = prepareRun(out_, run, {"surfscout", "run"});
  EXPECT_FALSE(fs::exists(failedRunDir(out_, run)));
  EXPECT_FALSE(fs::exists(again / "trajectory.csv"));

  // Metrics from a child that did not exit by itself do not count.
  std::ofstream(again / "metrics.json") << R"({"completion_time_s": 5})";
  EXPECT_FALSE(completeRun(out_, run, false));
  EXPECT_EQ(inspectRun(out_, run), RunState::kFailed);

  finish(run, R"({"completion_time_s": 5})");
  EXPECT_EQ(inspectRun(out_, run), RunState::kFinished);
  EXPECT_FALSE(fs::exists(partialRunDir(out_, run)));
  EXPECT_THROW(prepareRun(out_, run, {}), SweepError);

  // Unparseable metrics in a final folder (edited by hand): redone.
  std::ofstream(finalRunDir(out_, run) / "metrics.json") << "{\"completion_time_s\": ";
  EXPECT_EQ(inspectRun(out_, run), RunState::kInterrupted);
}

TEST_F(SweepRuns, AFinishedRunOfAnotherDefinitionIsForeign) {
  finish(sweep_.runs[0], R"({"completion_time_s": 5})");
  SweepRun changed = sweep_.runs[0];
  changed.sets.push_back({"run.max_time_s", "10"});
  EXPECT_EQ(inspectRun(out_, changed), RunState::kForeign);
  EXPECT_THROW(prepareRun(out_, changed, {}), SweepError);
  changed = sweep_.runs[0];
  changed.config = "/elsewhere/a_p.yaml";  // the same config in a moved checkout
  EXPECT_EQ(inspectRun(out_, changed), RunState::kFinished);
}

TEST(SweepSummary, MeanAndSampleStandardDeviation) {
  const MeanStd m = meanStd({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  EXPECT_NEAR(m.std, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_EQ(m.n, 4u);
  const MeanStd one = meanStd({7});
  EXPECT_DOUBLE_EQ(one.mean, 7);
  EXPECT_TRUE(std::isnan(one.std));
  EXPECT_TRUE(std::isnan(meanStd({}).mean));
}

TEST_F(SweepRuns, AggregatesFinishedRunsPerCell) {
  finish(sweep_.runs[0],
         R"({"completion_time_s": 600, "path_length_m": 10, "surface_coverage": 0.5,
             "avg_confidence": 0.6, "collisions": 0, "terminated_by": "time_limit",
             "termination_message": "limit, reached", "cpu_time_s": {"planning": 1.5},
             "confidence_histogram": [3, 4], "coverage_curve": [{"t_s": 1}]})");
  finish(sweep_.runs[1],
         R"({"completion_time_s": 1200, "path_length_m": 30, "surface_coverage": 0.7,
             "avg_confidence": 0.8, "collisions": 2, "terminated_by": "explored_fraction",
             "cpu_time_s": {"planning": 2}})");
  finish(sweep_.runs[2], R"({"completion_time_s": 60, "path_length_m": 1,
                             "surface_coverage": 0.1, "avg_confidence": 0.2, "collisions": 0})");
  prepareRun(out_, sweep_.runs[3], {});  // still running

  const auto records = collectRunRecords(sweep_, out_);
  ASSERT_EQ(records.size(), 4u);
  EXPECT_EQ(records[3].state, RunState::kInterrupted);
  EXPECT_EQ(records[0].numbers.at("cpu_time_s.planning"), 1.5);
  EXPECT_EQ(records[0].numbers.at("confidence_histogram.1"), 4);
  EXPECT_EQ(records[0].numbers.count("coverage_curve.0.t_s"), 0u);

  const auto cells = summarizeRuns(records);
  ASSERT_EQ(cells.size(), 2u);
  const CellSummary& p = cells[0];
  EXPECT_EQ(p.planner, "p");
  EXPECT_EQ(p.finished, 2u);
  EXPECT_DOUBLE_EQ(p.metrics.at("completion_time_min").mean, 15);
  EXPECT_NEAR(p.metrics.at("completion_time_min").std, std::sqrt(50.0), 1e-12);
  EXPECT_DOUBLE_EQ(p.metrics.at("coverage_pct").mean, 60);
  EXPECT_DOUBLE_EQ(p.metrics.at("path_length_m").mean, 20);
  EXPECT_DOUBLE_EQ(p.collisions_total, 2);
  EXPECT_EQ(p.terminated_by.at("time_limit"), 1u);
  EXPECT_EQ(cells[1].runs, 2u);
  EXPECT_EQ(cells[1].finished, 1u);

  const std::string csv = resultsCsv(records);
  EXPECT_THAT(csv, HasSubstr("sweep.index,sweep.scene,sweep.planner,sweep.variant,sweep.seed,"
                             "sweep.dir,status,completion_time_s,path_length_m,surface_coverage,"
                             "avg_confidence,collisions,terminated_by,confidence_histogram.0,"
                             "confidence_histogram.1,cpu_time_s.planning,termination_message\n"));
  EXPECT_THAT(csv, HasSubstr("0,a,p,,1,runs/a/p/seed_1,finished,600,10,0.5,0.6,0,time_limit,3,4,"
                             "1.5,\"limit, reached\"\n"));
  EXPECT_THAT(csv, HasSubstr("3,a,q,,2,runs/a/q/seed_2,interrupted,,,,,,,,,,\n"));

  const std::string markdown = summaryMarkdown(sweep_, cells);
  EXPECT_THAT(markdown, HasSubstr("3 of 4 runs finished"));
  EXPECT_THAT(markdown, HasSubstr("the paper's value (the paper)"));
  EXPECT_THAT(markdown, HasSubstr("| | a p | a q |\n|---|---|---|\n"));
  EXPECT_THAT(markdown, HasSubstr("| completion time (min) | 15.00 ± 7.07 (12.5) | 1.00 |\n"));
  EXPECT_THAT(markdown, HasSubstr("| coverage (%) | 60.00 ± 14.14 | 10.00 |\n"));
  EXPECT_THAT(markdown, HasSubstr("| runs finished | 2/2 | 1/2 |\n"));
  EXPECT_THAT(markdown, HasSubstr("| stopped by | explored_fraction 1, time_limit 1 | – |\n"));

  const std::string summary = summaryCsv(sweep_, cells);
  EXPECT_THAT(summary, HasSubstr("scene,planner,variant,runs,finished,completion_time_min_mean,"));
  EXPECT_THAT(summary, HasSubstr("a,p,,2,2,15,7.0710678118654755,20,14.142135623730951,60,"));
  EXPECT_THAT(summary, HasSubstr(",12.5,,,\n"));

  writeSweepSummary(sweep_, out_);
  for (const char* f : {"results.csv", "summary.md", "summary.csv"}) {
    EXPECT_TRUE(fs::exists(out_ / f)) << f;
  }
}

}  // namespace
}  // namespace surfscout
