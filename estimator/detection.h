#pragma once

// What the estimator's front half (frames -> detections) hands the back half (detections ->
// positions), and what `--detections-out` / `--from-detections` store as JSON lines.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"

namespace yardstick {

// A point of the symbol's function patterns: `module` in module coordinates (module (c, r) has
// its centre at (c, r); its corners lie at half-integers), `pixel` where it was found (raw image
// pixels). Its marker-frame position is ((c + 0.5 - n/2) s, (n/2 - r - 0.5) s, 0), s = side / n for
// the code's n = 17 + 4 version modules; version 3: ((c - 14) s, (14 - r) s, 0) (docs/design/contract.md §3).
struct PatternPoint {
  Eigen::Vector2d module = Eigen::Vector2d::Zero();
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
};

// One decoded code in one frame. All points are raw image pixels (distorted, as detected),
// OpenCV convention.
struct CodeDetection {
  std::string payload;  // decoded text, untrusted (may be outside the schema)
  // QR version (1-40, modules per side 17 + 4 version) and error-correction level ("L", "M",
  // "Q", "H") of the decoded symbol; the paper's markers are 3 / H.
  int version = 3;
  std::string ec_level = "H";
  // Read mirrored: seen in a mirror, through a window from behind, or in a flipped image. Its
  // payload is reported, but what the camera sees is the code's mirror image, not the code: the
  // back half places nothing with it (ClassifyCodes counts it apart).
  bool mirrored = false;
  // approxPolyDP quad as the paper fits it: TL, TR, BR, BL.
  std::array<Eigen::Vector2d, 4> quad = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                                         Eigen::Vector2d::Zero()};
  // TL finder, TR finder, BL finder, alignment centres.
  std::array<Eigen::Vector2d, 4> datazone = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                                             Eigen::Vector2d::Zero()};
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // symbol centre through the homography
  // Further points of the function patterns (finders, timing, alignment) located in the image,
  // for PnP with more than four correspondences. Empty when the reader did not locate them.
  std::vector<PatternPoint> pattern_points;
};

struct FrameDetections {
  int frame_index = 0;
  double timestamp_s = 0.0;
  std::vector<CodeDetection> codes;
  int candidates = 0;  // QR areas the segmenter found (decoded or not), for the report
};

// Line 1 of a detections file.
struct DetectionsHeader {
  CameraModel camera;
  std::string source;     // "run:<dir>", "video:<file>", "images:<dir>", "memory"
  std::string segmenter;  // "classical", "oracle", "onnx:<file>", ...
};

}  // namespace yardstick
