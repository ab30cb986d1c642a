// Output folders written whole (core/atomic_write.h): WriteFolderAtomic builds the folder under a
// temporary sibling and renames it into place, refuses an existing non-empty folder unless told
// to overwrite, and leaves nothing behind when it refuses.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "core/atomic_write.h"
#include "core/error.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

class OutputFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("yardstick_output_folder_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  static std::string Read(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  // Every entry directly under `folder`, hidden ones included.
  static std::set<std::string> Entries(const fs::path& folder) {
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder)) names.insert(entry.path().filename().string());
    return names;
  }
  fs::path root_;
};

const std::vector<OutputFile> kFiles = {
    {"a.txt", "first\n"}, {"b.json", "{\"k\": 1}\n"}, {"c.bin", std::string("\0\x01\xff", 3)}};

TEST_F(OutputFolderTest, WriteFolderAtomicWritesEveryFileAndNothingElse) {
  const fs::path out = root_ / "nested" / "report";
  WriteFolderAtomic(out, /*overwrite=*/false, kFiles);
  ASSERT_TRUE(fs::is_directory(out));
  EXPECT_EQ(Entries(out), (std::set<std::string>{"a.txt", "b.json", "c.bin"}));
  for (const OutputFile& file : kFiles) EXPECT_EQ(Read(out / file.name), file.bytes) << file.name;
  // No staging or temporary sibling is left beside the folder.
  EXPECT_EQ(Entries(out.parent_path()), std::set<std::string>{"report"});
}

TEST_F(OutputFolderTest, AnEmptyExistingFolderIsNotRefused) {
  const fs::path out = root_ / "empty";
  fs::create_directories(out);
  WriteFolderAtomic(out, /*overwrite=*/false, kFiles);
  EXPECT_EQ(Read(out / "a.txt"), "first\n");
}

TEST_F(OutputFolderTest, AnExistingNonEmptyFolderIsRefusedAndLeftAlone) {
  const fs::path out = root_ / "report";
  fs::create_directories(out);
  std::ofstream(out / "old.txt") << "old";
  try {
    WriteFolderAtomic(out, /*overwrite=*/false, kFiles);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(out.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--overwrite"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Entries(out), std::set<std::string>{"old.txt"});
  EXPECT_EQ(Read(out / "old.txt"), "old");
  EXPECT_EQ(Entries(root_), std::set<std::string>{"report"});  // no staging folder left behind
}

TEST_F(OutputFolderTest, OverwriteReplacesTheOldFolderWhole) {
  const fs::path out = root_ / "report";
  fs::create_directories(out);
  std::ofstream(out / "old.txt") << "old";
  std::ofstream(out / "a.txt") << "stale";
  WriteFolderAtomic(out, /*overwrite=*/true, kFiles);
  // The old folder's files are gone, not merged with the new ones.
  EXPECT_EQ(Entries(out), (std::set<std::string>{"a.txt", "b.json", "c.bin"}));
  EXPECT_EQ(Read(out / "a.txt"), "first\n");
  EXPECT_EQ(Entries(root_), std::set<std::string>{"report"});
}

TEST_F(OutputFolderTest, AFileAtThePathIsRefusedEvenWithOverwrite) {
  const fs::path out = root_ / "report";
  std::ofstream(out) << "a file";
  EXPECT_THROW(WriteFolderAtomic(out, /*overwrite=*/true, kFiles), InputError);
  EXPECT_EQ(Read(out), "a file");
  EXPECT_EQ(Entries(root_), std::set<std::string>{"report"});
}

TEST_F(OutputFolderTest, WriteFilesAtomicAddsToAnExistingFolder) {
  const fs::path folder = root_ / "run";
  fs::create_directories(folder);
  std::ofstream(folder / "keep.txt") << "keep";
  std::ofstream(folder / "a.txt") << "stale";
  WriteFilesAtomic(folder, kFiles);
  EXPECT_EQ(Entries(folder), (std::set<std::string>{"a.txt", "b.json", "c.bin", "keep.txt"}));
  EXPECT_EQ(Read(folder / "a.txt"), "first\n");  // replaced
  EXPECT_EQ(Read(folder / "c.bin"), std::string("\0\x01\xff", 3));
  EXPECT_EQ(Read(folder / "keep.txt"), "keep");
}

TEST_F(OutputFolderTest, WriteFilesAtomicIntoAMissingFolderIsAnInputError) {
  EXPECT_THROW(WriteFilesAtomic(root_ / "missing", kFiles), InputError);
  EXPECT_FALSE(fs::exists(root_ / "missing"));
}

TEST(FileNamesTest, JoinsTheNamesInOrder) {
  EXPECT_EQ(FileNames(kFiles), "a.txt, b.json, c.bin");
  EXPECT_EQ(FileNames({{"only.md", "x"}}), "only.md");
  EXPECT_EQ(FileNames({}), "");
}

}  // namespace
}  // namespace yardstick
