add_library(yardstick_core
  atomic_write.cc
  signal_cleanup.cc
  output_guard.cc
  camera.cc
  coco.cc
  data_dir.cc
  flag_text.cc
  geometry.cc
  image_io.cc
  image_list.cc
  json_fields.cc
  input_file.cc
  json_io.cc
  marker_geometry.cc
  parallel_for.cc
  payload.cc
  pose.cc
  process_settings.cc
  progress.cc
  qr_decode.cc
  qr_raster.cc
  qr_rectify.cc
  qr_symbol.cc
  rng.cc
  run_folder.cc
  statistics.cc
  subprocess.cc
  world.cc
  yaml_reader.cc
)
add_library(yardstick::core ALIAS yardstick_core)
target_include_directories(yardstick_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
target_compile_definitions(yardstick_core PRIVATE ZX_USE_UTF8)
target_link_libraries(yardstick_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json opencv_core yaml-cpp
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_calib3d PkgConfig::QRENCODE PkgConfig::LIBDEFLATE ZXing::ZXing OpenImageIO::OpenImageIO TBB::tbb)
