yardstick_add_test(detector_test
  SOURCES coarse_regions_test.cc dihedral_views_test.cc front_half_test.cc quad_fit_test.cc
  LIBS yardstick::detector yardstick::core opencv_core opencv_imgproc)

yardstick_add_test(pattern_points_test
  SOURCES pattern_points_test.cc
  LIBS yardstick::testing yardstick::detector yardstick::core opencv_core opencv_imgproc)

# The learned segmenter (cv::dnn) with the shipped model under models/; generates its images
# with `yardstick generate`.
yardstick_add_test(onnx_segmenter_test
  SOURCES onnx_segmenter_test.cc
  LIBS yardstick::detector yardstick::eval yardstick::core opencv_core opencv_imgproc opencv_imgcodecs)
add_dependencies(onnx_segmenter_test yardstick)

# OpenFrames: exactly one source, a camera for video and images.
yardstick_add_test(frame_sources_test SOURCES frame_sources_test.cc LIBS yardstick::detector yardstick::core)
# DetectAll on in-memory frames: header, frame order, a code in the right frame.
yardstick_add_test(detect_all_test
  SOURCES detect_all_test.cc
  LIBS yardstick::detector yardstick::renderer yardstick::core opencv_core opencv_imgproc)
# A model's onnx_sha256 checked against its ONNX file; run frames with a gap or a forged header.
yardstick_add_test(model_inputs_test SOURCES model_inputs_test.cc LIBS yardstick::detector yardstick::core opencv_core)
# Versions 1-10 and every EC level through the classical front half (issue 17).
yardstick_add_test(any_version_test
  SOURCES any_version_test.cc
  LIBS yardstick::detector yardstick::core opencv_core opencv_imgproc PkgConfig::QRENCODE)
