// The results folder on its own: claimed before a run (checked, created,
// locked), written whole when it ends, and never holding less than a whole
// result where one was: not after a failure, a second run, a planted link or
// a kill at any moment.
#include "surfscout/sim/results_folder.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "surfscout/sdk/ply.hpp"

namespace surfscout {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

class ResultsFolderTest : public ::testing::Test {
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

  /// A whole result whose files all name `version`, so that a mix is seen.
  RunResults full(int version = 1) {
    RunResults results;
    results.metrics_json = "{\"seed\": " + std::to_string(version) + "}\n";
    results.trajectory_csv =
        "t_s,x_m,y_m,z_m,yaw_rad\n0.000,1,2,3," + std::to_string(version) + "\n";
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
      saw_metrics_while_writing_ = fs::exists(file.parent_path() / "metrics.json");
      std::ofstream(file) << "octomap";
    };
    return results;
  }

  static void write(const fs::path& dir, const RunResults& results) {
    ResultsFolder(dir).write(results);
  }

  /// The version every file of a complete result names; -1 when there is no
  /// complete result, -2 when its files name different versions.
  int versionIn(const fs::path& dir) const {
    if (!fs::exists(dir / "metrics.json")) return -1;
    const std::string metrics = read(dir / "metrics.json");
    const int version = std::stoi(metrics.substr(metrics.find(':') + 1));
    const std::string trajectory = read(dir / "trajectory.csv");
    const int in_trajectory = std::stoi(trajectory.substr(trajectory.rfind(',') + 1));
    return version == in_trajectory ? version : -2;
  }

  fs::path dir_;
  TriangleMesh mesh_;
  std::vector<SurfacePoint> surface_{SurfacePoint{Vec3(1, 2, 3), Vec3::UnitZ(), 0.5}};
  bool saw_metrics_while_writing_ = true;
};

TEST_F(ResultsFolderTest, WritesEveryFileWithMetricsLast) {
  write(dir_, full());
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
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name.front() != '.' || name == ".surfscout-run") << "left over: " << entry.path();
  }
  EXPECT_TRUE(isRunFolder(dir_));
}

TEST_F(ResultsFolderTest, ARerunLeavesNothingOfTheEarlierRun) {
  write(dir_, full());
  RunResults second = full(2);
  second.config_text.clear();
  second.low_confidence.reset();
  second.save_octomap = nullptr;
  write(dir_, second);
  EXPECT_EQ(versionIn(dir_), 2);
  EXPECT_FALSE(fs::exists(dir_ / "config.yaml"));
  EXPECT_FALSE(fs::exists(dir_ / "octomap.bt"));
  EXPECT_FALSE(fs::exists(dir_ / "low_confidence.ply"));
  EXPECT_TRUE(isRunFolder(dir_));
  for (const auto& entry : fs::directory_iterator(dir_.parent_path())) {
    EXPECT_FALSE(entry.path().filename().string().starts_with("." + dir_.filename().string()))
        << "left over: " << entry.path();
  }
}

TEST_F(ResultsFolderTest, AFailureWhileWritingKeepsTheEarlierResult) {
  write(dir_, full());
  RunResults failing = full(2);
  failing.save_octomap = [](const fs::path&) { throw std::runtime_error("disk full"); };
  EXPECT_THROW(write(dir_, failing), std::runtime_error);
  EXPECT_EQ(versionIn(dir_), 1);
  EXPECT_EQ(read(dir_ / "octomap.bt"), "octomap");
}

TEST_F(ResultsFolderTest, BadFoldersAreRefusedBeforeARun) {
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

TEST_F(ResultsFolderTest, SomeoneElsesFilesAreNeverWrittenInto) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "metrics.json") << "my own numbers\n";
  std::ofstream(dir_ / "log.txt") << "my diary\n";
  try {
    write(dir_, full());
    FAIL() << "a folder of someone else's files was written into";
  } catch (const ResultsFolderError& e) {
    EXPECT_THAT(e.what(), HasSubstr("not a surfscout results folder"));
  }
  EXPECT_EQ(read(dir_ / "metrics.json"), "my own numbers\n");
  EXPECT_EQ(read(dir_ / "log.txt"), "my diary\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 2);
}

TEST_F(ResultsFolderTest, AResultFromBeforeTheMarkerIsStillOurs) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "config.resolved.yaml") << "# resolved config: every key\nseed: 1\n";
  std::ofstream(dir_ / "metrics.json") << "{\"seed\": 1}\n";
  write(dir_, full(3));
  EXPECT_EQ(versionIn(dir_), 3);
}

TEST_F(ResultsFolderTest, OneRunAtATime) {
  ResultsFolder first(dir_);
  try {
    ResultsFolder second(dir_);
    FAIL() << "two runs claimed one folder";
  } catch (const ResultsFolderError& e) {
    EXPECT_THAT(e.what(), HasSubstr("another `surfscout run` is writing into this folder"));
  }
  first.write(full(1));
  EXPECT_THROW(first.write(full(2)), MisuseError);
  EXPECT_EQ(versionIn(dir_), 1);
}

TEST_F(ResultsFolderTest, AFolderClaimedAndNeverWrittenIsRemovedAgain) {
  { ResultsFolder claimed(dir_ / "new"); }
  EXPECT_FALSE(fs::exists(dir_ / "new"));
  fs::create_directories(dir_);
  { ResultsFolder claimed(dir_); }
  EXPECT_TRUE(fs::is_directory(dir_));  // not this claim's to remove
}

TEST_F(ResultsFolderTest, ASweepsFilesBesideTheResultAreKept) {
  fs::create_directories(dir_);
  markRunFolder(dir_);
  std::ofstream(dir_ / "run.json") << "{}\n";
  std::ofstream(dir_ / "console.txt") << "output\n";
  write(dir_, full());
  EXPECT_EQ(versionIn(dir_), 1);
  EXPECT_EQ(read(dir_ / "run.json"), "{}\n");
  EXPECT_EQ(read(dir_ / "console.txt"), "output\n");
}

TEST_F(ResultsFolderTest, PlantedLinksAreReplacedNeverWrittenThrough) {
  const fs::path target = dir_.string() + ".target";
  std::ofstream(target) << "keep me\n";
  for (int round = 1; round <= 2; ++round) {  // into a new folder, then over a result
    fs::create_directories(dir_);
    markRunFolder(dir_);
    for (const char* name : {".metrics.json.tmp", "metrics.json.tmp", "log.txt", ".log.txt.tmp",
                             ".octomap.bt.tmp", "trajectory.csv"}) {
      fs::remove(dir_ / name);
      fs::create_symlink(target, dir_ / name);
    }
    write(dir_, full(round));
    EXPECT_EQ(versionIn(dir_), round);
    EXPECT_FALSE(fs::is_symlink(dir_ / "metrics.json"));
    EXPECT_FALSE(fs::is_symlink(dir_ / "log.txt"));
    EXPECT_EQ(read(target), "keep me\n");
  }
  fs::remove(target);
}

TEST_F(ResultsFolderTest, NamesTooLongForTheFileSystemAreRefusedBeforeARun) {
  for (const std::size_t length : {245u, 300u}) {
    try {
      checkResultsFolder(dir_ / std::string(length, 'a'), isRunFolder, 16);
      FAIL() << "a name of " << length << " characters passed";
    } catch (const ResultsFolderError& e) {
      EXPECT_THAT(e.what(), HasSubstr("characters"));
    }
  }
  EXPECT_NO_THROW(checkResultsFolder(dir_ / std::string(200, 'a'), isRunFolder, 16));
  EXPECT_THROW(ResultsFolder(dir_ / std::string(245, 'a')), ResultsFolderError);
}

// A run killed at any moment while it writes leaves the earlier result or
// the new one, each whole: twenty kills at seeded random moments.
TEST_F(ResultsFolderTest, AKillAtAnyMomentLeavesTheOldOrTheNewResultWhole) {
  write(dir_, full(1));
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> delay_us(0, 3000);
  for (int kill = 0; kill < 20; ++kill) {
    const int before = versionIn(dir_);
    ASSERT_GT(before, 0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      for (int version = before + 1;; ++version) {
        try {
          write(dir_, full(version));
        } catch (...) {
          ::_exit(1);
        }
      }
    }
    ::usleep(static_cast<useconds_t>(delay_us(rng)));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    const int after = versionIn(dir_);
    EXPECT_GE(after, before) << "kill " << kill << ": the result was lost or mixed";
  }
}

// Where RENAME_EXCHANGE is missing (NFS) the swap is two renames; a failure
// or a kill between them must not cost the earlier result.
TEST_F(ResultsFolderTest, WithoutTheExchangeTwoRenamesKeepAWholeResult) {
  write(dir_, full(1));
  const fs::path staging = dir_.string() + "_new";
  fs::create_directory(staging);
  markRunFolder(staging);
  writeRunFiles(staging, full(2));
  replaceByRenames(staging, dir_);
  EXPECT_EQ(versionIn(dir_), 2);
  EXPECT_FALSE(fs::exists(staging));
  const auto beside = [&] {
    int count = 0;
    for (const auto& entry : fs::directory_iterator(dir_.parent_path())) {
      count += entry.path().filename().string().starts_with("." + dir_.filename().string());
    }
    return count;
  };
  EXPECT_EQ(beside(), 0);

  EXPECT_THROW(replaceByRenames(staging, dir_), FileWriteError);  // no staging: the 2nd fails
  EXPECT_EQ(versionIn(dir_), 2);
  EXPECT_EQ(beside(), 0);

  // Killed between the renames: the earlier result waits beside the name.
  const fs::path aside = dir_.parent_path() / ("." + dir_.filename().string() + ".earlier-abc123");
  fs::rename(dir_, aside);
  ResultsFolder claim(dir_);
  EXPECT_EQ(versionIn(dir_), 2);
  claim.write(full(3));
  EXPECT_EQ(versionIn(dir_), 3);
  EXPECT_EQ(beside(), 0);
}

// A run between the two renames holds the result it moved aside: a second run
// must wait, and nothing it would clean up is that run's.
TEST_F(ResultsFolderTest, ARunBetweenTheTwoRenamesKeepsTheFolderBusy) {
  write(dir_, full(1));
  const std::string name = "." + dir_.filename().string();
  const fs::path aside = dir_.parent_path() / (name + ".earlier-abc123");
  fs::rename(dir_, aside);
  {
    const FolderLock mid_swap(aside, "held");
    EXPECT_THAT([&] { ResultsFolder claim(dir_); },
                ThrowsMessage<ResultsFolderError>(HasSubstr("is replacing the result")));
    EXPECT_FALSE(fs::exists(dir_));
    fs::create_directory(dir_);  // a claim between the check and the first rename
    EXPECT_THAT([&] { ResultsFolder claim(dir_); },
                ThrowsMessage<ResultsFolderError>(HasSubstr("is replacing the result")));
    EXPECT_EQ(versionIn(aside), 1);
  }

  // A staging folder a live run holds is not a killed run's leftover.
  fs::remove_all(dir_);
  fs::rename(aside, dir_);
  const fs::path staging = dir_.parent_path() / (name + ".staging-def456");
  fs::create_directory(staging);
  {
    const FolderLock writing(staging, "held");
    ResultsFolder claim(dir_);
    EXPECT_TRUE(fs::exists(staging));
  }
  ResultsFolder{dir_};
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_EQ(versionIn(dir_), 1);
}

}  // namespace
}  // namespace surfscout
