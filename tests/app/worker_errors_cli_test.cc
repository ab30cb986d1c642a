// An exception thrown inside a parallel loop reaches the CLI with its type kept: bad input read
// by a worker (a corrupt frame or mask) exits 2 naming the file, any other failure in a worker
// exits 3 with its message, and nothing is written. (`estimate` decodes frames on the reading
// thread and runs the front half on the workers; the oracle's masks and `eval segmentation`'s
// frames are read on the workers.)
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/cli_runner.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

constexpr char kBadFrame[] = "000004.png";

class WorkerErrorsCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("yardstick_worker_errors_cli_" + std::to_string(::getpid()));
    fs::create_directories(root_);
    run_ = root_ / "run";
    ASSERT_EQ(RunYardstick("render --quiet --scene " + std::string(YARDSTICK_SOURCE_DIR) +
                           "/scenes/test_estimate.yaml --sensor off --seed 1 --out " + run_.string()),
              0);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  // A copy of the run with `file` (relative to the run) cut to its first half: a PNG whose
  // signature and header are fine and whose image data ends early.
  static fs::path RunWithTruncated(const std::string& name, const fs::path& file) {
    const fs::path copy = root_ / name;
    fs::copy(run_, copy, fs::copy_options::recursive);
    const std::string bytes = ReadText(copy / file);
    std::ofstream(copy / file, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
    return copy;
  }

  static fs::path root_, run_;
};
fs::path WorkerErrorsCliTest::root_, WorkerErrorsCliTest::run_;

TEST_F(WorkerErrorsCliTest, TruncatedFrameExitsTwoNamingTheFile) {
  const fs::path run = RunWithTruncated("truncated_frame", fs::path("frames") / kBadFrame);
  const fs::path out = root_ / "truncated_frame.json";
  const CliResult result =
      RunYardstickOutput("estimate --quiet --jobs 2 --run " + run.string() + " --out " + out.string());
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find(kBadFrame), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(WorkerErrorsCliTest, GarbageImageInAnImagesFolderExitsTwoNamingTheFile) {
  const fs::path images = root_ / "garbage_images";
  fs::copy(run_ / "frames", images, fs::copy_options::recursive);
  std::ofstream(images / kBadFrame, std::ios::binary | std::ios::trunc) << "not a PNG at all";
  const fs::path out = root_ / "garbage_images.json";
  const CliResult result = RunYardstickOutput("estimate --quiet --jobs 2 --images " + images.string() + " --camera " +
                                              (run_ / "camera.yaml").string() + " --out " + out.string());
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find(kBadFrame), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(out));
}

// The oracle segmenter reads each frame's mask inside the front half's parallel loop.
TEST_F(WorkerErrorsCliTest, TruncatedMaskReadByAWorkerExitsTwoNamingTheFile) {
  const fs::path run = RunWithTruncated("truncated_mask", fs::path("masks") / kBadFrame);
  const fs::path out = root_ / "truncated_mask.json";
  const CliResult result = RunYardstickOutput("estimate --quiet --jobs 2 --segmenter oracle --run " + run.string() +
                                              " --out " + out.string());
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find(std::string("masks/") + kBadFrame), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(out));
}

// `eval segmentation` decodes each frame inside its parallel loop.
TEST_F(WorkerErrorsCliTest, TruncatedFrameReadByASegmentationWorkerExitsTwo) {
  const fs::path run = RunWithTruncated("truncated_frame_segmentation", fs::path("frames") / kBadFrame);
  const fs::path out = root_ / "segmentation_report";
  const CliResult result =
      RunYardstickOutput("eval segmentation --quiet --jobs 2 --run " + run.string() + " --out " + out.string());
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find(kBadFrame), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(out));
}

// With --jobs 2 each render worker builds its own OSMesa backend inside the parallel loop. A GL
// driver capped below 4.5 (what MESA_GL_VERSION_OVERRIDE makes of llvmpipe) is no fault of the
// input: the runtime_error from the worker is an internal error.
TEST_F(WorkerErrorsCliTest, BackendFailureInARenderWorkerExitsThreeWithItsMessage) {
  const fs::path out = root_ / "no_gl45";
  ASSERT_EQ(::setenv("MESA_GL_VERSION_OVERRIDE", "3.3", 1), 0);
  const CliResult result = RunYardstickOutput("render --quiet --jobs 2 --scene " + std::string(YARDSTICK_SOURCE_DIR) +
                                              "/scenes/test_estimate.yaml --sensor off --seed 1 --out " + out.string());
  ::unsetenv("MESA_GL_VERSION_OVERRIDE");
  EXPECT_EQ(result.exit_code, 3) << result.output;
  EXPECT_NE(result.output.find("internal error: OSMesa: cannot create an OpenGL 4.5 core context"), std::string::npos)
      << result.output;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace yardstick
