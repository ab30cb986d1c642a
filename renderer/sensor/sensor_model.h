#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera.h"
#include "renderer/scene.h"

namespace yardstick {

// Turns ideal pinhole renders into what the scene's camera delivers: sensor effects of
// SensorSpec (seeded per frame) and the camera's lens distortion. Deterministic: the same
// (spec, camera, seed, frame index, input) gives the same bytes.
class SensorModel {
 public:
  SensorModel(const SensorSpec& spec, const CameraModel& camera, uint64_t seed);

  // Times (seconds) of the sub-frames whose average makes frame `frame_time_s`'s motion blur:
  // spread evenly over the exposure window centred on the frame time (mid-exposure).
  std::vector<double> SubframeTimes(double frame_time_s) const;

  // Averages sub-frame renders (8UC3) into one exposure.
  static cv::Mat AverageSubframes(const std::vector<cv::Mat>& subframes);

  // Gain, exposure jitter, vignetting, defocus, lens distortion, noise, compression
  // (whichever the spec enables; only distortion when spec.enabled is false).
  cv::Mat ApplyToImage(const cv::Mat& ideal_bgr, int frame_index) const;

  // Lens distortion alone, nearest-neighbour, for instance masks (16UC1) and depth (32FC1).
  cv::Mat DistortLabels(const cv::Mat& ideal_labels) const;

 private:
  SensorSpec spec_;
  CameraModel camera_;
  uint64_t seed_;
  cv::Mat map_x_, map_y_;  // distorted pixel -> ideal pixel, empty without distortion
};

}  // namespace yardstick
