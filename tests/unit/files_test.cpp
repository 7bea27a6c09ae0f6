// Reading with a bound and writing without a trace of a half-written file
// or a followed link (sdk/files.hpp), and the memory budget every estimate
// is held to (sdk/memory_budget.hpp).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "surfscout/sdk/files.hpp"
#include "surfscout/sdk/memory_budget.hpp"

namespace surfscout {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class Files : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("surfscout_files_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string readError(const fs::path& file, std::size_t limit) {
    try {
      readFileLimited(file, limit, "test file");
    } catch (const FileReadError& e) {
      return e.what();
    }
    return "no error";
  }

  static std::string read(const fs::path& file) {
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  fs::path dir_;
};

TEST_F(Files, ReadsAFileWithinItsLimit) {
  std::ofstream(dir_ / "a.txt") << "hello\n";
  EXPECT_EQ(readFileLimited(dir_ / "a.txt", 6, "test file"), "hello\n");
}

TEST_F(Files, RefusesWhatCannotBeReadWithinTheLimit) {
  std::ofstream(dir_ / "big.txt") << std::string(100, 'x');
  EXPECT_THAT(readError(dir_ / "big.txt", 99),
              HasSubstr("big.txt: has 1 MiB; the limit is 1 MiB (read as a test file)"));
  EXPECT_THAT(readError("/dev/zero", 1 << 20),
              HasSubstr("/dev/zero: goes on past the limit of 1 MiB (a device or a pipe)"));
  EXPECT_THAT(readError(dir_, 10), HasSubstr("is a folder, not a file"));
  EXPECT_THAT(readError(dir_ / "none", 10), HasSubstr("none: file does not exist"));
}

TEST_F(Files, AFifoWithoutAWriterDoesNotHang) {
  ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0600), 0);
  EXPECT_EQ(readFileLimited(dir_ / "fifo", 10, "test file"), "");
}

TEST_F(Files, WritingReplacesAPlantedLinkAndLeavesNoTemporaryFile) {
  std::ofstream(dir_ / "target") << "keep me\n";
  fs::create_symlink(dir_ / "target", dir_ / "out.txt");
  writeFileAtomically(dir_ / "out.txt", "new\n");
  EXPECT_FALSE(fs::is_symlink(dir_ / "out.txt"));
  EXPECT_EQ(read(dir_ / "out.txt"), "new\n");
  EXPECT_EQ(read(dir_ / "target"), "keep me\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 2);
}

TEST_F(Files, AFailedWriteNamesTheFileAndLeavesItAsItWas) {
  try {
    writeFileAtomically(dir_ / "missing" / "out.txt", "x");
    FAIL() << "no error";
  } catch (const FileWriteError& e) {
    EXPECT_THAT(e.what(), HasSubstr("missing/out.txt: cannot create a temporary file"));
  }
  const fs::path tmp = createTemporaryBeside(dir_ / "octomap.bt");
  EXPECT_TRUE(fs::is_regular_file(tmp));
  EXPECT_TRUE(tmp.filename().string().starts_with(".octomap.bt."));
}

TEST(MemoryBudget, IsHalfTheMachineOrTheVariable) {
  ::unsetenv(kMemoryBudgetVariable);
  EXPECT_GT(memoryBudget().bytes, 0);
  EXPECT_THAT(memoryBudget().source, HasSubstr("half of this machine's"));
  ::setenv(kMemoryBudgetVariable, "512", 1);
  EXPECT_EQ(memoryBudget().bytes, 512.0 * 1024 * 1024);
  EXPECT_NO_THROW(requireWithinMemoryBudget(511.0 * 1024 * 1024, "a", "b", "c"));
  try {
    requireWithinMemoryBudget(3.0 * 1024 * 1024 * 1024, "the grid", "1e9 voxels", "coarsen it");
    ADD_FAILURE() << "no error";
  } catch (const MemoryBudgetError& e) {
    EXPECT_STREQ(e.what(),
                 "the grid would need about 3 GiB (1e9 voxels), more than the memory budget of "
                 "512 MiB (SURFSCOUT_MEMORY_BUDGET_MB=512); coarsen it");
  }
  for (const char* bad : {"0", "-5", "1.5", "lots"}) {
    ::setenv(kMemoryBudgetVariable, bad, 1);
    EXPECT_THROW(memoryBudget(), MemoryBudgetError) << bad;
  }
  ::unsetenv(kMemoryBudgetVariable);
}

}  // namespace
}  // namespace surfscout
