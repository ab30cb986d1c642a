# The front half (frames -> detections): segmenters, quad fit, decoding, keypoints, frame
# sources. Apart from the back half (estimator/), which runs on a detections file alone; the
# two meet only in estimator/detection.h, a header-only data contract.
add_library(yardstick_detector
  classical_segmenter.cc
  code_reader.cc
  coarse_regions.cc
  dihedral_views.cc
  finder_patterns.cc
  frame_sources.cc
  front_half.cc
  onnx_segmenter.cc
  oracle_segmenter.cc
  pattern_points.cc
  quad_fit.cc
  symbol_layout.cc
)
add_library(yardstick::detector ALIAS yardstick_detector)
# OpenSSL's libcrypto: the SHA-256 of a model's ONNX file against its sidecar (onnx_segmenter).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
target_link_libraries(yardstick_detector
  PUBLIC yardstick::core opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_calib3d opencv_videoio opencv_dnn OpenSSL::Crypto)
