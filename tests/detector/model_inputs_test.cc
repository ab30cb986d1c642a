// What the front half reads beside frames: a model whose ONNX file is not the one its sidecar
// hashed, and a run folder's frames with a forged header or a gap.
#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <functional>

#include <opencv2/core.hpp>

#include "core/camera.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/json_io.h"
#include "detector/frame_sources.h"
#include "detector/onnx_segmenter.h"
#include "tests/support/input_error_message.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

const fs::path kShippedModel = fs::path(YARDSTICK_SOURCE_DIR) / "models" / "qr_unet_w8d5.json";

class ModelInputsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("yardstick_model_inputs_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(ModelInputsTest, TheShippedSidecarCarriesTheHashOfItsOnnxFile) {
  const OnnxSegmenterOptions options = ReadModelSidecar(kShippedModel);
  EXPECT_EQ(options.onnx_sha256, "84b7d7f75074f98bda4dbe64213211277e5c4e28a383494c93225f0b74df8a50");
  EXPECT_NO_THROW(MakeOnnxSegmenter(options));
}

TEST_F(ModelInputsTest, AWrongOnnxSha256IsRefusedNamingBothHashes) {
  Json sidecar = ReadJsonFile(kShippedModel);
  fs::copy_file(kShippedModel.parent_path() / sidecar["onnx"].get<std::string>(), root_ / "model.onnx");
  sidecar["onnx"] = "model.onnx";
  const std::string wrong(64, 'a');
  sidecar["onnx_sha256"] = wrong;
  WriteJsonAtomic(root_ / "model.json", sidecar);
  const std::string message =
      InputErrorMessage([&] { MakeLearnedSegmenter("model:" + (root_ / "model.json").string()); });
  EXPECT_NE(message.find("has SHA-256 84b7d7f75074f98bda4dbe64213211277e5c4e28a383494c93225f0b74df8a50"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("onnx_sha256 is " + wrong), std::string::npos) << message;

  // One byte changed in the network: the same refusal.
  sidecar["onnx_sha256"] = ReadJsonFile(kShippedModel)["onnx_sha256"];
  WriteJsonAtomic(root_ / "model.json", sidecar);
  {
    std::fstream onnx(root_ / "model.onnx", std::ios::in | std::ios::out | std::ios::binary);
    onnx.seekp(1000);
    onnx.put('\x5a');
  }
  EXPECT_NE(
      InputErrorMessage([&] { MakeLearnedSegmenter("model:" + (root_ / "model.json").string()); }).find("SHA-256"),
      std::string::npos);

  sidecar["onnx_sha256"] = "84B7";
  WriteJsonAtomic(root_ / "model.json", sidecar);
  EXPECT_NE(
      InputErrorMessage([&] { ReadModelSidecar(root_ / "model.json"); }).find("expected 64 lower-case hex digits"),
      std::string::npos);
}

class RunFramesTest : public ModelInputsTest {
 protected:
  void MakeRun(int frames) {
    fs::create_directories(root_ / "frames");
    WriteCameraYaml(root_ / "camera.yaml", CameraModel::FromFieldOfView(8, 6, 60.0));
    for (int i = 0; i < frames; ++i) {
      WriteImageAtomic(root_ / "frames" / (std::string(5, '0') + std::to_string(i) + ".png"),
                       cv::Mat(6, 8, CV_8UC3, cv::Scalar(i, i, i)));
    }
  }
};

TEST_F(RunFramesTest, AGapIsRefusedBeforeAnyFrameIsRead) {
  MakeRun(4);
  fs::remove(root_ / "frames" / "000001.png");
  const std::string message = InputErrorMessage([&] { OpenRunFolderFrames(root_); });
  EXPECT_NE(message.find("000001.png' is missing"), std::string::npos) << message;
}

TEST_F(RunFramesTest, AForgedPngHeaderIsAnInputErrorNamingTheFrame) {
  MakeRun(2);
  const fs::path forged = root_ / "frames" / "000001.png";
  std::string bytes;
  {
    std::ifstream in(forged, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  for (int i = 0; i < 4; ++i) bytes[16 + i] = bytes[20 + i] = static_cast<char>(100000u >> (24 - 8 * i));
  std::ofstream(forged, std::ios::binary) << bytes;
  std::unique_ptr<FrameSource> source = OpenRunFolderFrames(root_);
  Frame frame;
  ASSERT_TRUE(source->Next(&frame));
  EXPECT_EQ(frame.index, 0);
  const std::string message = InputErrorMessage([&] { source->Next(&frame); });
  EXPECT_NE(message.find(forged.string() + "' claims 100000 x 100000 pixels"), std::string::npos) << message;
}

}  // namespace
}  // namespace yardstick
