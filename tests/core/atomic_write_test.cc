#include "core/atomic_write.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

class AtomicWriteTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("yardstick_atomic_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(AtomicWriteTest, WritesWholeFileAndLeavesNoTemporary) {
  WriteFileAtomic(root_ / "a.txt", "hello");
  std::ifstream in(root_ / "a.txt");
  std::string text;
  std::getline(in, text);
  EXPECT_EQ(text, "hello");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(root_)) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST_F(AtomicWriteTest, UncommittedStagingLeavesNothing) {
  {
    StagedDirectory staged(root_ / "out", false);
    WriteFileAtomic(staged.staging() / "x", "1");
  }
  EXPECT_FALSE(fs::exists(root_ / "out"));
  EXPECT_TRUE(fs::is_empty(root_));
}

TEST_F(AtomicWriteTest, CommitMovesIntoPlaceAndOverwriteReplaces) {
  {
    StagedDirectory staged(root_ / "out", false);
    WriteFileAtomic(staged.staging() / "first", "1");
    staged.Commit();
  }
  EXPECT_TRUE(fs::exists(root_ / "out" / "first"));
  EXPECT_THROW(StagedDirectory(root_ / "out", false), InputError);
  {
    StagedDirectory staged(root_ / "out", true);
    WriteFileAtomic(staged.staging() / "second", "2");
    EXPECT_TRUE(fs::exists(root_ / "out" / "first"));  // old copy kept until commit
    staged.Commit();
  }
  EXPECT_FALSE(fs::exists(root_ / "out" / "first"));
  EXPECT_TRUE(fs::exists(root_ / "out" / "second"));
}

TEST_F(AtomicWriteTest, RefusesAFileAsOutputFolder) {
  WriteFileAtomic(root_ / "file", "x");
  EXPECT_THROW(CheckOutputDirectory(root_ / "file", true, "--out"), InputError);
  fs::create_directories(root_ / "empty");
  EXPECT_NO_THROW(CheckOutputDirectory(root_ / "empty", false, "--out"));
}

}  // namespace
}  // namespace yardstick
