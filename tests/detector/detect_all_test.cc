// DetectAll (detector/front_half.h): one detection pass over a source, its header from the
// source and segmenter, its frames in source order, its wall time.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/qr_raster.h"
#include "core/qr_symbol.h"
#include "detector/front_half.h"
#include "detector/segmenter.h"
#include "renderer/memory_frame_source.h"

namespace yardstick {
namespace {

constexpr int kFrames = 7;
constexpr int kCodeFrame = 4;
const std::string kPayload = "YS1:G:0:+0:+0:+0:0:200";

CameraModel OddCamera() {
  CameraModel camera;
  camera.width = 640;
  camera.height = 480;
  camera.fx = 512.5;
  camera.fy = 498.25;
  camera.cx = 321.0;
  camera.cy = 238.5;
  camera.distortion = {0.01, -0.002, 0.0, 0.0, 0.0};
  return camera;
}

// Blank grey frames with indices from 10 and one upright code in frame kCodeFrame.
std::vector<Frame> Frames() {
  std::vector<Frame> frames;
  for (int i = 0; i < kFrames; ++i) {
    Frame frame;
    frame.index = 10 + i;
    frame.timestamp_s = 0.25 * i;
    frame.image = cv::Mat(480, 640, CV_8UC3, cv::Scalar(128, 128, 128));
    if (i == kCodeFrame) {
      const cv::Mat raster = RasterizeQrSymbol(EncodeQrSymbol(kPayload), 8, 4);
      cv::Mat bgr;
      cv::cvtColor(raster, bgr, cv::COLOR_GRAY2BGR);
      bgr.copyTo(frame.image(cv::Rect(150, 80, bgr.cols, bgr.rows)));
    }
    frames.push_back(frame);
  }
  return frames;
}

TEST(DetectAllTest, HeaderFromTheSourceAndSegmenter) {
  MemoryFrameSource source(OddCamera(), Frames(), "memory:detect-all-test");
  const std::unique_ptr<Segmenter> segmenter = MakeSegmenter("classical", {});
  FrontHalfOptions options;
  options.jobs = 2;
  options.quiet = true;
  const DetectionPass pass = DetectAll(source, *segmenter, options);
  EXPECT_EQ(pass.header.source, "memory:detect-all-test");
  EXPECT_EQ(pass.header.segmenter, segmenter->name());
  EXPECT_EQ(pass.header.segmenter, "classical");
  const CameraModel expected = OddCamera();
  EXPECT_EQ(pass.header.camera.width, expected.width);
  EXPECT_EQ(pass.header.camera.height, expected.height);
  EXPECT_EQ(pass.header.camera.fx, expected.fx);
  EXPECT_EQ(pass.header.camera.fy, expected.fy);
  EXPECT_EQ(pass.header.camera.cx, expected.cx);
  EXPECT_EQ(pass.header.camera.cy, expected.cy);
  EXPECT_EQ(pass.header.camera.distortion, expected.distortion);
  EXPECT_GE(pass.seconds, 0.0);
}

TEST(DetectAllTest, FramesInSourceOrderWithTheirDetections) {
  MemoryFrameSource source(OddCamera(), Frames(), "memory");
  const std::unique_ptr<Segmenter> segmenter = MakeSegmenter("classical", {});
  FrontHalfOptions options;
  options.jobs = 3;  // batches of several frames on several threads: order must still hold
  options.quiet = true;
  const DetectionPass pass = DetectAll(source, *segmenter, options);
  ASSERT_EQ(pass.frames.size(), static_cast<size_t>(kFrames));
  for (int i = 0; i < kFrames; ++i) {
    EXPECT_EQ(pass.frames[i].frame_index, 10 + i);
    EXPECT_EQ(pass.frames[i].timestamp_s, 0.25 * i);
    if (i == kCodeFrame) {
      ASSERT_EQ(pass.frames[i].codes.size(), 1u);
      EXPECT_EQ(pass.frames[i].codes[0].payload, kPayload);
    } else {
      EXPECT_TRUE(pass.frames[i].codes.empty()) << "frame " << i;
    }
  }
}

TEST(DetectAllTest, AnEmptySourceGivesNoFrames) {
  MemoryFrameSource source(OddCamera(), {}, "memory:empty");
  const std::unique_ptr<Segmenter> segmenter = MakeSegmenter("classical", {});
  FrontHalfOptions options;
  options.quiet = true;
  const DetectionPass pass = DetectAll(source, *segmenter, options);
  EXPECT_TRUE(pass.frames.empty());
  EXPECT_EQ(pass.header.source, "memory:empty");
  EXPECT_GE(pass.seconds, 0.0);
}

TEST(DetectAllTest, BadOptionsAreRefused) {
  MemoryFrameSource source(OddCamera(), Frames(), "memory");
  const std::unique_ptr<Segmenter> segmenter = MakeSegmenter("classical", {});
  FrontHalfOptions options;
  options.jobs = -1;
  EXPECT_THROW(DetectAll(source, *segmenter, options), InputError);
}

}  // namespace
}  // namespace yardstick
