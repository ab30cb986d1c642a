add_library(yardstick_generator
  background_library.cc
  composite.cc
  dataset_writer.cc
  generator_options.cc
  hard_negatives.cc
  payload_sampler.cc
  photometric.cc
  placement.cc
  training_sample.cc
)
add_library(yardstick::generator ALIAS yardstick_generator)
target_link_libraries(yardstick_generator
  PUBLIC yardstick::core opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs OpenImageIO::OpenImageIO)
