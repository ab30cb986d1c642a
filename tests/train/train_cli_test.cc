// `yardstick train` end to end on a few freshly generated images: a few steps lower the Dice
// loss, the export writes MODEL.onnx + MODEL.json, cv::dnn runs it through `model:`, and
// --resume continues from the checkpoint. CI never trains more than this.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "core/json_io.h"
#include "detector/onnx_segmenter.h"
#include "detector/segmenter.h"
#include "tests/support/cli_runner.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

// Exit code of `yardstick ARGS` with stdout and stderr into `log`.
int RunYardstickLogged(const std::string& args, const fs::path& log) {
  const std::string command = std::string(YARDSTICK_BINARY) + " " + args + " >" + log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The losses of the "step N loss X" lines, in order.
std::vector<double> Losses(const std::string& log) {
  static const std::regex kLine(R"(^step (\d+) loss ([0-9.]+))");
  std::vector<double> losses;
  std::istringstream in(log);
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, kLine)) losses.push_back(std::stod(m[2]));
  }
  return losses;
}

class TrainCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("yardstick_train_cli_" + std::to_string(::getpid()));
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(TrainCliTest, FewStepsLowerTheLossAndExportRunsInCvDnn) {
  const fs::path ds = root_ / "ds";
  ASSERT_EQ(RunYardstick("generate --quiet --split 3,1,0 --seed 31 --size 256 --codes-per-image 1-2 --jobs 2 --out " +
                         ds.string()),
            0);
  const fs::path model = root_ / "m";
  const std::string common = "train --dataset " + ds.string() + " --out " + model.string() +
                             " --arch unet --width 4 --depth 2 --seed 3 --threads 2 --crop 128 --batch 4 --lr 0.01"
                             " --lr-final 0.01 --log-every 1 --val-images 1 --steps-per-epoch 15";
  const fs::path log = root_ / "train.log";
  ASSERT_EQ(RunYardstickLogged(common + " --steps 30", log), 0) << ReadText(log);
  const std::vector<double> losses = Losses(ReadText(log));
  ASSERT_EQ(losses.size(), 30u) << ReadText(log);
  const double first = (losses[0] + losses[1] + losses[2]) / 3;
  const double last = (losses[27] + losses[28] + losses[29]) / 3;
  EXPECT_LT(last, first - 0.02) << ReadText(log);

  // The sidecar records how it was made; cv::dnn runs the export through `model:`.
  const Json sidecar = ReadJsonFile(model.string() + ".json");
  EXPECT_EQ(sidecar["format"], "yardstick-segmenter");
  EXPECT_EQ(sidecar["arch"], "unet");
  EXPECT_EQ(sidecar["seed"], 3);
  EXPECT_EQ(sidecar["training"]["steps"], 30);
  EXPECT_EQ(sidecar["training"]["history"].size(), 2u);
  EXPECT_TRUE(sidecar["dataset"]["manifest"].contains("sha256"));
  const auto segmenter = MakeSegmenter("model:" + model.string() + ".json", {});
  Frame frame;
  frame.image = cv::imread((ds / "train" / "images" / "000000.png").string(), cv::IMREAD_COLOR);
  const cv::Mat mask = segmenter->Segment(frame);
  EXPECT_EQ(mask.size(), frame.image.size());
  EXPECT_EQ(mask.type(), CV_8UC1);
  EXPECT_EQ(sidecar["test_time_views"], 1);

  // --export-only rewrites the inference settings of the sidecar, leaving the weights alone;
  // the C++ segmenter reads them back.
  ASSERT_EQ(RunYardstick("train --export-only --out " + model.string() +
                         " --test-time-views 4 --min-component-px 10 --small-image-px 300"),
            0);
  const Json exported = ReadJsonFile(model.string() + ".json");
  EXPECT_EQ(exported["test_time_views"], 4);
  EXPECT_EQ(exported["min_component_px"], 10);
  EXPECT_EQ(exported["small_image_px"], 300);
  EXPECT_EQ(ReadModelSidecar(model.string() + ".json").small_image_px, 300);
  EXPECT_EQ(RunYardstick("train --export-only --out " + model.string() + " --small-image-px -5"), 2);
  EXPECT_EQ(exported["onnx_sha256"], sidecar["onnx_sha256"]);
  EXPECT_EQ(ReadModelSidecar(model.string() + ".json").test_time_views, 4);
  EXPECT_EQ(RunYardstick("train --export-only --out " + model.string() + " --test-time-views 9"), 2);

  // --resume continues at the checkpoint's step.
  ASSERT_EQ(RunYardstickLogged(common + " --steps 32 --resume", log), 0) << ReadText(log);
  EXPECT_NE(ReadText(log).find("resumed from"), std::string::npos);
  EXPECT_EQ(Losses(ReadText(log)).size(), 2u) << ReadText(log);

  // --init into a deeper net keeps the shared tensors and starts only the new level fresh;
  // another width shares nothing and is refused.
  const fs::path deeper = root_ / "deeper";
  const std::string init = "train --dataset " + ds.string() +
                           " --arch unet --seed 4 --threads 2 --crop 128"
                           " --batch 4 --log-every 1 --val-images 1 --steps 2 --init " +
                           model.string() + ".ckpt --out ";
  ASSERT_EQ(RunYardstickLogged(init + deeper.string() + " --width 4 --depth 3", log), 0) << ReadText(log);
  const Json deeper_sidecar = ReadJsonFile(deeper.string() + ".json");
  const Json& from = deeper_sidecar["initialised_from"];
  EXPECT_EQ(from["depth"], 2);
  EXPECT_GT(from["tensors_loaded"].get<int>(), 0);
  EXPECT_LT(from["tensors_loaded"].get<int>(), from["tensors_total"].get<int>());
  EXPECT_EQ(deeper_sidecar["depth"], 3);
  EXPECT_EQ(RunYardstick(init + (root_ / "wider").string() + " --width 6 --depth 2"), 2);

  // Bad input exits 2: a dataset without train/, an unknown architecture.
  EXPECT_EQ(RunYardstick("train --dataset " + (root_ / "none").string() + " --out " + model.string()), 2);
  EXPECT_EQ(RunYardstick("train --dataset " + ds.string() + " --arch resnet --out " + model.string()), 2);
}

}  // namespace
}  // namespace yardstick
