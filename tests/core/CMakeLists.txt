# Ceres only for its Jet type: the distortion polynomial's derivative path (distortion_test).
find_package(Ceres REQUIRED)
yardstick_add_test(core_test
  SOURCES atomic_write_test.cc camera_test.cc coco_test.cc image_io_test.cc marker_geometry_test.cc payload_test.cc pose_test.cc qr_decode_test.cc qr_rectify_test.cc qr_symbol_test.cc rng_test.cc run_folder_test.cc statistics_test.cc
    distortion_test.cc geometry_test.cc image_list_test.cc yaml_reader_test.cc parallel_for_test.cc
  LIBS yardstick::core opencv_core opencv_imgproc opencv_imgcodecs Ceres::ceres)
