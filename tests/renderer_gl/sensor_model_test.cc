#include "renderer/sensor/sensor_model.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace yardstick {
namespace {

CameraModel SmallCamera() {
  CameraModel camera;
  camera.width = 320;
  camera.height = 240;
  camera.fx = 300;
  camera.fy = 290;
  camera.cx = 161.2;
  camera.cy = 118.9;
  return camera;
}

cv::Mat TestImage(cv::Size size) {
  cv::Mat image(size, CV_8UC3);
  for (int v = 0; v < size.height; ++v)
    for (int u = 0; u < size.width; ++u) image.at<cv::Vec3b>(v, u) = cv::Vec3b(u % 256, v % 256, (u * v) % 200 + 20);
  return image;
}

SensorSpec EverythingOn() {
  SensorSpec spec;
  spec.noise_sigma = 3.0;
  spec.shot_noise = 0.5;
  spec.gain = 1.1;
  spec.exposure_jitter = 0.1;
  spec.vignetting = 0.3;
  spec.defocus_sigma_px = 0.8;
  spec.jpeg_quality = 85;
  return spec;
}

bool Same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

TEST(SensorModelTest, SameSeedSameBytesOtherFrameOtherNoise) {
  CameraModel camera = SmallCamera();
  camera.distortion = {-0.12, 0.03, 0.001, -0.0005, 0.0};
  const cv::Mat ideal = TestImage({camera.width, camera.height});
  const SensorModel a(EverythingOn(), camera, 42), b(EverythingOn(), camera, 42), c(EverythingOn(), camera, 43);
  const cv::Mat frame3 = a.ApplyToImage(ideal, 3);
  EXPECT_TRUE(Same(frame3, b.ApplyToImage(ideal, 3)));
  EXPECT_TRUE(Same(frame3, a.ApplyToImage(ideal, 3))) << "no hidden state between calls";
  EXPECT_FALSE(Same(frame3, a.ApplyToImage(ideal, 4)));
  EXPECT_FALSE(Same(frame3, c.ApplyToImage(ideal, 3)));
  EXPECT_EQ(frame3.type(), CV_8UC3);
}

TEST(SensorModelTest, NoiseHasTheRequestedSpread) {
  SensorSpec spec;
  spec.noise_sigma = 4.0;
  const CameraModel camera = SmallCamera();
  const cv::Mat grey(camera.height, camera.width, CV_8UC3, cv::Scalar::all(128));
  const cv::Mat noisy = SensorModel(spec, camera, 1).ApplyToImage(grey, 0);
  cv::Scalar mean, sd;
  cv::meanStdDev(noisy.reshape(1), mean, sd);
  EXPECT_NEAR(mean[0], 128.0, 0.2);
  EXPECT_NEAR(sd[0], 4.0, 0.2);
}

TEST(SensorModelTest, OffIsIdentityWithoutDistortion) {
  SensorSpec spec = EverythingOn();
  spec.enabled = false;
  const CameraModel camera = SmallCamera();
  const cv::Mat ideal = TestImage({camera.width, camera.height});
  const SensorModel model(spec, camera, 7);
  EXPECT_TRUE(Same(model.ApplyToImage(ideal, 0), ideal));
  EXPECT_EQ(model.SubframeTimes(1.0).size(), 1u);
}

TEST(SensorModelTest, SubframesSpanTheExposureAroundMidExposure) {
  SensorSpec spec;
  spec.exposure_s = 0.01;
  spec.motion_blur_subframes = 4;
  const SensorModel model(spec, SmallCamera(), 0);
  const std::vector<double> times = model.SubframeTimes(2.0);
  ASSERT_EQ(times.size(), 4u);
  EXPECT_NEAR(times[0], 2.0 - 0.00375, 1e-12);
  EXPECT_NEAR(times[3], 2.0 + 0.00375, 1e-12);
  EXPECT_NEAR((times[0] + times[3]) / 2, 2.0, 1e-12);

  const cv::Mat black(4, 4, CV_8UC3, cv::Scalar::all(0)), white(4, 4, CV_8UC3, cv::Scalar::all(255));
  const cv::Mat average = SensorModel::AverageSubframes({black, white, white, white});
  EXPECT_EQ(average.at<cv::Vec3b>(0, 0), cv::Vec3b(191, 191, 191));  // 191.25 rounds down
}

// Lens distortion: the distorted pixel where CameraModel::Project (with distortion) puts a point
// must show the ideal pixel where the pinhole projection puts it.
TEST(SensorModelTest, DistortionRemapAgreesWithProject) {
  CameraModel camera = SmallCamera();
  camera.distortion = {-0.25, 0.08, 0.002, -0.001, -0.01};
  CameraModel pinhole = camera;
  pinhole.distortion = {0, 0, 0, 0, 0};
  // Each ideal pixel labelled with its index (exact in float up to 2^24).
  cv::Mat labels(camera.height, camera.width, CV_32FC1);
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) labels.at<float>(v, u) = static_cast<float>(v * camera.width + u);
  const cv::Mat distorted = SensorModel(SensorSpec(), camera, 0).DistortLabels(labels);
  ASSERT_EQ(distorted.type(), CV_32FC1);
  int checked = 0;
  double worst = 0;
  for (double x = -0.45; x <= 0.45; x += 0.05) {
    for (double y = -0.35; y <= 0.35; y += 0.05) {
      const Eigen::Vector3d point(x, y, 1.0);
      const Eigen::Vector2d p = camera.Project(point);
      const Eigen::Vector2d q = pinhole.Project(point);
      const int pu = static_cast<int>(std::lround(p.x())), pv = static_cast<int>(std::lround(p.y()));
      if (pu < 0 || pv < 0 || pu >= camera.width || pv >= camera.height) continue;
      const float label = distorted.at<float>(pv, pu);
      ASSERT_TRUE(std::isfinite(label));
      const Eigen::Vector2d source(static_cast<int>(label) % camera.width, static_cast<int>(label) / camera.width);
      // Rounding p to a pixel moves the source by up to half a pixel times the local scale,
      // and the nearest-neighbour lookup by another half pixel.
      worst = std::max(worst, (source - q).norm());
      ++checked;
    }
  }
  EXPECT_GT(checked, 150);
  EXPECT_LT(worst, 1.5);

  // And no distortion leaves labels untouched.
  EXPECT_TRUE(Same(SensorModel(SensorSpec(), pinhole, 0).DistortLabels(labels), labels));
}

// With barrel distortion the image corners see beyond the camera's own pinhole frame: the ideal
// canvas is larger, and every camera pixel then finds its source inside it.
TEST(SensorModelTest, IdealCanvasHoldsEverySource) {
  CameraModel camera = SmallCamera();
  camera.distortion = {-0.3, 0.09, 0.0, 0.0, 0.0};
  const CameraModel canvas = IdealCanvas(camera);
  EXPECT_GT(canvas.width, camera.width);
  EXPECT_GT(canvas.height, camera.height);
  EXPECT_EQ(canvas.fx, camera.fx);
  EXPECT_FALSE(canvas.HasDistortion());
  cv::Mat labels(canvas.height, canvas.width, CV_32FC1);
  for (int v = 0; v < canvas.height; ++v)
    for (int u = 0; u < canvas.width; ++u) labels.at<float>(v, u) = static_cast<float>(v * canvas.width + u);
  const SensorModel model(SensorSpec(), camera, 0);
  const cv::Mat distorted = model.DistortLabels(labels);
  ASSERT_EQ(distorted.size(), cv::Size(camera.width, camera.height));
  EXPECT_EQ(cv::countNonZero(distorted == std::numeric_limits<float>::infinity()), 0);
  for (const Eigen::Vector3d& point : {Eigen::Vector3d(-0.52, -0.38, 1.0), Eigen::Vector3d(0.2, 0.1, 1.0)}) {
    const Eigen::Vector2d p = camera.Project(point);
    const Eigen::Vector2d q = canvas.Project(point);
    const float label = distorted.at<float>(static_cast<int>(std::lround(p.y())), static_cast<int>(std::lround(p.x())));
    const Eigen::Vector2d source(static_cast<int>(label) % canvas.width, static_cast<int>(label) / canvas.width);
    EXPECT_LT((source - q).norm(), 1.5);
  }
  // The camera-sized ideal is still accepted (sources beyond it repeat the border).
  EXPECT_EQ(model.ApplyToImage(TestImage({camera.width, camera.height}), 0).size(), distorted.size());
  EXPECT_EQ(model.ApplyToImage(TestImage({canvas.width, canvas.height}), 0).size(), distorted.size());
  EXPECT_THROW(model.ApplyToImage(TestImage({17, 9}), 0), std::invalid_argument);
  // No distortion: the canvas is the camera.
  CameraModel pinhole = camera;
  pinhole.distortion = {0, 0, 0, 0, 0};
  EXPECT_EQ(IdealCanvas(pinhole).width, pinhole.width);
  EXPECT_EQ(IdealCanvas(pinhole).cx, pinhole.cx);
}

}  // namespace
}  // namespace yardstick
