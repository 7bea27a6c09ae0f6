// The results folder on its own: checked before a run, written whole when it
// ends, metrics.json last, and nothing of an earlier run left mixed in.
#include "surfscout/sim/results_folder.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "surfscout/sdk/ply.hpp"

namespace surfscout {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class ResultsFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("surfscout_results_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string read(const fs::path& file) {
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  RunResults full() {
    RunResults results;
    results.metrics_json = "{\"seed\": 1}\n";
    results.trajectory_csv = "t_s,x_m,y_m,z_m,yaw_rad\n0.000,1,2,3,0\n";
    results.resolved_yaml = "seed: 1\n";
    results.config_text = "scene: {mesh: builtin:quick}\n";
    results.overlays_json = "{}\n";
    results.log_text = "a log\n";
    results.surface = &surface_;
    results.low_confidence = std::vector<SurfacePoint>{};
    mesh_.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    mesh_.triangles = {{0, 1, 2}};
    results.scene_mesh_W = &mesh_;
    results.save_octomap = [this](const fs::path& file) {
      // metrics.json, the mark of a complete result, is not there while the rest is written.
      saw_metrics_while_writing_ = fs::exists(dir_ / "metrics.json");
      std::ofstream(file) << "octomap";
    };
    return results;
  }

  fs::path dir_;
  TriangleMesh mesh_;
  std::vector<SurfacePoint> surface_{SurfacePoint{Vec3(1, 2, 3), Vec3::UnitZ(), 0.5}};
  bool saw_metrics_while_writing_ = true;
};

TEST_F(ResultsFolder, WritesEveryFileWithMetricsLast) {
  writeRunResults(dir_, full());
  EXPECT_FALSE(saw_metrics_while_writing_);
  for (const char* name : {"metrics.json", "trajectory.csv", "config.resolved.yaml", "config.yaml",
                           "planner_overlays.json", "octomap.bt", "surface.ply", "scene_mesh.ply",
                           "low_confidence.ply", "log.txt"}) {
    EXPECT_TRUE(fs::is_regular_file(dir_ / name)) << name;
  }
  EXPECT_EQ(read(dir_ / "metrics.json"), "{\"seed\": 1}\n");
  EXPECT_EQ(read(dir_ / "octomap.bt"), "octomap");
  EXPECT_EQ(readSurfacePly(dir_ / "surface.ply").size(), 1u);
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_NE(entry.path().filename().string().front(), '.') << "left over: " << entry.path();
  }
}

TEST_F(ResultsFolder, ARerunLeavesNothingOfTheEarlierRun) {
  writeRunResults(dir_, full());
  RunResults second = full();
  second.metrics_json = "{\"seed\": 2}\n";
  second.config_text.clear();
  second.low_confidence.reset();
  second.save_octomap = nullptr;
  writeRunResults(dir_, second);
  EXPECT_EQ(read(dir_ / "metrics.json"), "{\"seed\": 2}\n");
  EXPECT_FALSE(fs::exists(dir_ / "config.yaml"));
  EXPECT_FALSE(fs::exists(dir_ / "octomap.bt"));
  EXPECT_FALSE(fs::exists(dir_ / "low_confidence.ply"));
}

TEST_F(ResultsFolder, AFailureWhileWritingLeavesNoCompleteResult) {
  writeRunResults(dir_, full());
  RunResults failing = full();
  failing.save_octomap = [](const fs::path&) { throw std::runtime_error("disk full"); };
  EXPECT_THROW(writeRunResults(dir_, failing), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir_ / "metrics.json"));
}

TEST_F(ResultsFolder, BadFoldersAreRefusedBeforeARun) {
  EXPECT_THROW(checkResultsFolder(""), ResultsFolderError);
  std::ofstream(dir_.string() + ".file") << "x";
  const fs::path file = dir_.string() + ".file";
  try {
    checkResultsFolder(file);
    FAIL() << "a file passed as a results folder";
  } catch (const ResultsFolderError& e) {
    EXPECT_THAT(e.what(), HasSubstr("exists and is not a folder"));
    EXPECT_EQ(e.kind(), "--out");
  }
  try {
    checkResultsFolder(file / "below");
    FAIL() << "a folder below a file passed";
  } catch (const ResultsFolderError& e) {
    EXPECT_THAT(e.what(), HasSubstr("is not a folder"));
  }
  fs::remove(file);
  EXPECT_NO_THROW(checkResultsFolder(dir_ / "new" / "nested"));
  EXPECT_FALSE(fs::exists(dir_));  // checked, not created
}

}  // namespace
}  // namespace surfscout
