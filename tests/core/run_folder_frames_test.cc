// A run folder's frames are 000000..N-1 and groundtruth.txt holds a pose for each: a gap used to
// renumber the later frames against the wrong poses, a short trajectory went unnoticed.
#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <functional>

#include "core/error.h"
#include "core/pose.h"
#include "core/run_folder.h"
#include "tests/support/input_error_message.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

class RunFolderFramesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("yardstick_run_frames_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "frames");
  }
  void TearDown() override { fs::remove_all(root_); }
  void Frame(const std::string& name) { std::ofstream(root_ / "frames" / name) << "x"; }
  void Truth(int poses) {
    std::ofstream out(root_ / "groundtruth.txt");
    for (int i = 0; i < poses; ++i) out << i / 30.0 << " 0 0 1 0 0 0 1\n";
  }
  fs::path root_;
};

TEST_F(RunFolderFramesTest, ConsecutiveFramesListInOrder) {
  for (const char* name : {"000002.jpg", "000000.png", "000001.png"}) Frame(name);
  const std::vector<fs::path> frames = RunFolder(root_).FrameImages();
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[2].filename(), "000002.jpg");
  Truth(3);
  EXPECT_EQ(RunFolder(root_).ReadTruthTrajectory().size(), 3u);
}

TEST_F(RunFolderFramesTest, AGapIsRefusedNamingTheMissingFrame) {
  for (const char* name : {"000000.png", "000001.png", "000003.png", "000004.png"}) Frame(name);
  const std::string message = InputErrorMessage([&] { RunFolder(root_).FrameImages(); });
  EXPECT_NE(message.find("frame '" + (root_ / "frames" / "000002.png").string() + "' is missing"), std::string::npos)
      << message;
}

TEST_F(RunFolderFramesTest, AFrameTwiceOrAStrayImageIsRefused) {
  for (const char* name : {"000000.png", "000001.png", "000001.jpg"}) Frame(name);
  EXPECT_NE(InputErrorMessage([&] { RunFolder(root_).FrameImages(); }).find("holds frame 000001 twice"),
            std::string::npos);
  fs::remove(root_ / "frames" / "000001.jpg");
  Frame("thumbnail.png");
  EXPECT_NE(InputErrorMessage([&] { RunFolder(root_).FrameImages(); }).find("'thumbnail.png'"), std::string::npos);
}

TEST_F(RunFolderFramesTest, AShortTrajectoryIsRefusedNamingBothCounts) {
  for (const char* name : {"000000.png", "000001.png", "000002.png"}) Frame(name);
  Truth(2);
  for (const auto& read : {std::function<void()>([&] { RunFolder(root_).ReadTruthTrajectory(); }),
                           std::function<void()>([&] { RunFolder(root_).ReadTruthTrajectoryIfAny(); })}) {
    const std::string message = InputErrorMessage(read);
    EXPECT_NE(message.find("holds 2 poses but"), std::string::npos) << message;
    EXPECT_NE(message.find("holds 3 frames"), std::string::npos) << message;
  }
  Truth(4);  // more poses than frames: a run cut short by --frames keeps its full flight
  EXPECT_EQ(RunFolder(root_).ReadTruthTrajectory().size(), 4u);
}

TEST_F(RunFolderFramesTest, FramesJsonlAndTruthMustBeRegularFiles) {
  fs::create_symlink("/dev/zero", root_ / "frames.jsonl");
  EXPECT_NE(InputErrorMessage([&] { RunFolder(root_).ReadFrameRecords(); }).find("character device"),
            std::string::npos);
  fs::create_symlink("/dev/zero", root_ / "groundtruth.txt");
  EXPECT_NE(InputErrorMessage([&] { RunFolder(root_).ReadTruthTrajectoryIfAny(); }).find("character device"),
            std::string::npos);
}

}  // namespace
}  // namespace yardstick
