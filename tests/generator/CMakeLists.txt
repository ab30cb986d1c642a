yardstick_add_test(generator_test
  SOURCES background_cache_test.cc background_library_test.cc generator_options_test.cc payload_sampler_test.cc placement_test.cc training_sample_test.cc
  LIBS yardstick::generator yardstick::core opencv_core opencv_imgproc opencv_imgcodecs)

# --codes-per-image and --split parsing, malformed and beyond int range.
yardstick_add_test(generator_flags_test SOURCES generator_flags_test.cc LIBS yardstick::generator yardstick::core)
