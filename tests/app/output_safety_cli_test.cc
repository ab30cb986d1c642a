// Outputs never clobber (issue 19): a device, FIFO or input is refused as --out, a symlink is
// written through, two writers to one folder cannot both win, a folder filled meanwhile is
// kept, an interrupted render leaves no staging folder, "--out run/" works, and a bad sweep
// file leaves no folder behind.
#include <gtest/gtest.h>

#include "tests/support/cli_runner.h"

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace yardstick {
namespace {

const std::string kScene = std::string(YARDSTICK_SOURCE_DIR) + "/scenes/test_estimate.yaml";

std::vector<std::string> Entries(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(folder)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Starts `yardstick ARGS...` without a shell; its output goes to `log`.
pid_t Spawn(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    // A test runner that ignores these would otherwise hand the ignoring on to the command.
    ::signal(SIGTERM, SIG_DFL);
    ::signal(SIGINT, SIG_DFL);
    FILE* out = std::freopen(log.c_str(), "w", stdout);
    if (out != nullptr) ::dup2(::fileno(out), 2);
    std::vector<char*> argv{const_cast<char*>(YARDSTICK_BINARY)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(YARDSTICK_BINARY, argv.data());
    ::_exit(127);
  }
  return pid;
}

// The staging folder of `name` in `folder` once it holds a frame, empty after `seconds`.
fs::path WaitForStagedFrame(const fs::path& folder, const std::string& name, double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(folder, ec)) {
      const std::string entry = e.path().filename().string();
      if (entry.rfind("." + name + ".partial-", 0) == 0 && fs::exists(e.path() / "frames" / "000001.png", ec)) {
        return e.path();
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return {};
}

class OutputSafetyCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("yardstick_output_safety_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    run_ = root_ / "run";
    detections_ = root_ / "detections.jsonl";
    ASSERT_EQ(
        RunYardstick("render --quiet --no-video --scene " + kScene + " --sensor off --seed 1 --out " + run_.string()),
        0);
    ASSERT_EQ(RunYardstick("estimate --quiet --run " + run_.string() + " --segmenter oracle --out " +
                           (root_ / "estimate.json").string() + " --detections-out " + detections_.string()),
              0);
    // The same scene with a long flight, for renders that must still be running when poked.
    std::ifstream in(kScene);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text.replace(text.find("frames: 12"), 10, "frames: 2000");
    long_scene_ = root_ / "long.yaml";
    std::ofstream(long_scene_) << text;
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  void SetUp() override {
    work_ = root_ / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::create_directories(work_);
  }
  static fs::path root_, run_, detections_, long_scene_;
  fs::path work_;
};
fs::path OutputSafetyCliTest::root_, OutputSafetyCliTest::run_, OutputSafetyCliTest::detections_,
    OutputSafetyCliTest::long_scene_;

TEST_F(OutputSafetyCliTest, EstimateRefusesADeviceOrFifoAndLeavesIt) {
  const std::string from = "estimate --quiet --from-detections " + detections_.string() + " --out ";
  const CliResult device = RunYardstickOutput(from + "/dev/full");
  EXPECT_EQ(device.exit_code, 2) << device.output;
  EXPECT_NE(device.output.find("/dev/full"), std::string::npos) << device.output;
  EXPECT_TRUE(fs::is_character_file(fs::symlink_status("/dev/full")));
  const fs::path fifo = work_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  EXPECT_EQ(RunYardstick(from + fifo.string()), 2);
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(fifo)));
  // A symlink to a regular file is written through, the link kept.
  std::ofstream(work_ / "real.json") << "old";
  fs::create_symlink("real.json", work_ / "link.json");
  ASSERT_EQ(RunYardstick(from + (work_ / "link.json").string()), 0);
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(work_ / "link.json")));
  EXPECT_NE(ReadText(work_ / "real.json").find("\"format\""), std::string::npos);
}

TEST_F(OutputSafetyCliTest, OutputsThatAreInputsAreRefused) {
  const std::string before = ReadText(detections_);
  const CliResult same = RunYardstickOutput("estimate --quiet --from-detections " + detections_.string() + " --out " +
                                            detections_.string());
  EXPECT_EQ(same.exit_code, 2) << same.output;
  EXPECT_NE(same.output.find("--from-detections"), std::string::npos) << same.output;
  EXPECT_EQ(ReadText(detections_), before);
  const fs::path e = work_ / "e.json";
  EXPECT_EQ(RunYardstick("estimate --quiet --run " + run_.string() + " --segmenter oracle --out " + e.string() +
                         " --detections-out " + e.string()),
            2);
  EXPECT_FALSE(fs::exists(e));
  EXPECT_EQ(RunYardstick("eval ablation --quiet --segmenter oracle --run " + run_.string() + " --out " + run_.string() +
                         "/ --overwrite"),
            2);
  EXPECT_TRUE(fs::exists(run_ / "frames" / "000000.png"));
  EXPECT_EQ(RunYardstick("eval score --run " + run_.string() + " --estimate " + (root_ / "estimate.json").string() +
                         " --out " + (root_ / "estimate.json").string()),
            2);
  // The contract's places stay allowed: detections inside the run folder.
  const fs::path inside = work_ / "run";
  fs::copy(run_, inside, fs::copy_options::recursive);
  EXPECT_EQ(
      RunYardstick("estimate --quiet --run " + inside.string() + " --segmenter oracle --out " +
                   (inside / "estimate.json").string() + " --detections-out " + (inside / "detections.jsonl").string()),
      0);
}

TEST_F(OutputSafetyCliTest, RenderAcceptsATrailingSlash) {
  const CliResult result = RunYardstickOutput("render --quiet --no-video --frames 2 --scene " + kScene +
                                              " --sensor off --out " + (work_ / "run").string() + "/");
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(Entries(work_), std::vector<std::string>{"run"});
  EXPECT_TRUE(fs::exists(work_ / "run" / "manifest.json"));
}

TEST_F(OutputSafetyCliTest, SigtermRemovesTheStagingFolderAndEndsWithTheSignal) {
  const pid_t pid = Spawn({"render", "--quiet", "--no-video", "--sensor", "off", "--jobs", "1", "--scene",
                           long_scene_.string(), "--out", (work_ / "run").string()},
                          root_ / "sigterm.log");
  ASSERT_GT(pid, 0);
  const fs::path staged = WaitForStagedFrame(work_, "run", 60);
  EXPECT_FALSE(staged.empty()) << ReadText(root_ / "sigterm.log");
  ::kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << status << " " << ReadText(root_ / "sigterm.log");
  EXPECT_EQ(Entries(work_), std::vector<std::string>{}) << "staging or lock left behind";
}

TEST_F(OutputSafetyCliTest, TwoRendersToOneFolderCannotBothWin) {
  const fs::path out = work_ / "run";
  const pid_t first = Spawn({"render", "--quiet", "--no-video", "--sensor", "off", "--jobs", "1", "--frames", "40",
                             "--scene", long_scene_.string(), "--out", out.string()},
                            root_ / "first.log");
  ASSERT_FALSE(WaitForStagedFrame(work_, "run", 60).empty()) << ReadText(root_ / "first.log");
  const CliResult second = RunYardstickOutput("render --quiet --no-video --frames 2 --sensor off --scene " + kScene +
                                              " --out " + out.string());
  EXPECT_EQ(second.exit_code, 2) << second.output;
  int status = 0;
  ASSERT_EQ(::waitpid(first, &status, 0), first);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << ReadText(root_ / "first.log");
  EXPECT_EQ(Entries(work_), std::vector<std::string>{"run"});
  EXPECT_TRUE(fs::exists(out / "frames" / "000039.png"));  // the first render's, whole
}

TEST_F(OutputSafetyCliTest, AFolderFilledWhileRenderingIsKept) {
  const fs::path out = work_ / "run";
  const pid_t pid = Spawn({"render", "--quiet", "--no-video", "--sensor", "off", "--jobs", "1", "--frames", "40",
                           "--scene", long_scene_.string(), "--out", out.string()},
                          root_ / "meanwhile.log");
  ASSERT_FALSE(WaitForStagedFrame(work_, "run", 60).empty()) << ReadText(root_ / "meanwhile.log");
  fs::create_directories(out);
  std::ofstream(out / "theirs.txt") << "keep me";
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << ReadText(root_ / "meanwhile.log");
  EXPECT_EQ(Entries(out), std::vector<std::string>{"theirs.txt"});
  EXPECT_EQ(Entries(work_), std::vector<std::string>{"run"});
}

TEST_F(OutputSafetyCliTest, ABadSweepFileLeavesNoFolder) {
  const fs::path bad_scene = work_ / "bad_scene.yaml", bad_grid = work_ / "bad_grid.yaml";
  std::ofstream(bad_scene) << "name: s\nseed: 1\nscene: " << (work_ / "missing.yaml").string()
                           << "\ntrials_per_cell: 1\ngrid:\n  sensor.noise_sigma: [1]\n";
  std::ofstream(bad_grid) << "name: s\nseed: 1\nscene: " << kScene
                          << "\ntrials_per_cell: 1\ngrid:\n  no.such_parameter: [1]\n";
  for (const fs::path& config : {bad_scene, bad_grid}) {
    const fs::path out = work_ / ("out_" + config.stem().string());
    const CliResult result = RunYardstickOutput("sweep --quiet --config " + config.string() + " --out " + out.string());
    EXPECT_EQ(result.exit_code, 2) << config << ": " << result.output;
    EXPECT_FALSE(fs::exists(out)) << config;
  }
}

}  // namespace
}  // namespace yardstick
